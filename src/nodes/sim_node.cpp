// sim_node: the Bullet/Embree simulator of the Scout-mini with its VLP-16 and IMU, on ROS.
#include <cmath>
#include <exception>
#include <memory>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>

#include "lidar_active_slam/ResetEpisode.h"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"
#include "lidar_active_slam/ros/sim_conversions.hpp"
#include "lidar_active_slam/ros/sim_params.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"

namespace lidar_active_slam {

/// Steps the simulator one physics step at a time, paced to the real-time factor, and publishes
/// what each step produced. Sim time stays monotonic across resets (episodes follow each other on
/// /clock), so the rest of the system never sees time go backwards.
class SimPublisher {
 public:
  SimPublisher(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
               const ros_conversions::SimNodeConfig& config)
      : config_(config), env_(config.sim) {
    clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    cloud_ = nh.advertise<sensor_msgs::PointCloud2>("/velodyne_points", 2);
    imu_ = nh.advertise<sensor_msgs::Imu>("/imu/data", 50);
    odom_ = nh.advertise<nav_msgs::Odometry>("/ground_truth/odom", 10);
    // The name of what was hit, once per collision step; nothing while the robot is free.
    collision_ = nh.advertise<std_msgs::String>("/sim/collision", 10);
    // After every successful reset: stamp = sim time at which the episode starts, seq = episode
    // number, frame_id "world". lio_node and occupancy_node restart on it.
    episode_reset_ = nh.advertise<std_msgs::Header>("/sim/episode_reset", 5);
    command_ = nh.subscribe("/cmd_vel", 5, &SimPublisher::onCommand, this);
    if (config_.publish_tf) tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    reset_ = private_nh.advertiseService("reset", &SimPublisher::onReset, this);
    std::string why;
    if (!startEpisode(config_.world, config_.use_world_start, config_.start, config_.seed, &why)) {
      throw std::invalid_argument(why);
    }
    ticks_per_odom_ = static_cast<int>(std::lround(config.sim.physics_rate / config.odom_rate));
  }

  void run() {
    ros::WallTime wall_start = ros::WallTime::now();
    double sim_start = now();
    double paced_rtf = config_.real_time_factor;
    while (ros::ok()) {
      const sim::TickResult tick = env_.tick();
      publish(tick);
      ros::spinOnce();
      if (episode_restarted_) {
        // A reset moves the pacing origin with the episode.
        episode_restarted_ = false;
        wall_start = ros::WallTime::now();
        sim_start = now();
      }
      if (paced_rtf > 0.0) {
        const ros::WallTime due = wall_start + ros::WallDuration((now() - sim_start) / paced_rtf);
        const ros::WallTime wall_now = ros::WallTime::now();
        if (due > wall_now) {
          (due - wall_now).sleep();
        } else if ((wall_now - due).toSec() > 1.0) {
          ROS_WARN_THROTTLE(10.0, "sim_node: %.1f s behind real time x %.2f",
                            (wall_now - due).toSec(), paced_rtf);
        }
      }
    }
  }

 private:
  double now() const { return time_offset_ + env_.time(); }

  void publish(const sim::TickResult& tick) {
    const double stamp = time_offset_ + tick.time;
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(stamp);
    clock_.publish(clock);
    if (tick.imu) {
      imu_.publish(ros_conversions::toImuMsg(*tick.imu, time_offset_ + tick.imu->stamp,
                                             config_.sim.imu, config_.imu_frame));
    }
    if (++ticks_since_odom_ >= ticks_per_odom_) {
      ticks_since_odom_ = 0;
      const nav_msgs::Odometry odom =
          config_.sim.chassis.enabled
              ? ros_conversions::toOdometryMsg(env_.pose3(), env_.twist(), stamp,
                                               config_.world_frame, config_.base_frame)
              : ros_conversions::toOdometryMsg(env_.pose(), env_.twist(), stamp,
                                               config_.world_frame, config_.base_frame);
      odom_.publish(odom);
      if (tf_) tf_->sendTransform(ros_conversions::toTransformMsg(odom));
    }
    if (tick.collision) {
      std_msgs::String msg;
      msg.data = tick.collided_with;
      collision_.publish(msg);
    }
    if (tick.scan) {
      // Stamp and frame go straight into the message: no copy of the scan's points.
      sensor_msgs::PointCloud2 cloud = ros_conversions::toPointCloud2(*tick.scan);
      cloud.header.stamp.fromSec(tick.scan->stamp + time_offset_);
      cloud.header.frame_id = config_.lidar_frame;
      cloud_.publish(cloud);
    }
  }

  void onCommand(const geometry_msgs::Twist::ConstPtr& msg) {
    // The drive treats a non-finite component as zero (a stop); say so, since it is a sender's bug.
    if (!std::isfinite(msg->linear.x) || !std::isfinite(msg->angular.z)) {
      ROS_WARN_THROTTLE(5.0, "sim_node: non-finite /cmd_vel (%f, %f) taken as zero", msg->linear.x,
                        msg->angular.z);
    }
    env_.setCommand(sim::Twist2{msg->linear.x, msg->angular.z});
  }

  /// Loads the world when the source changed and restarts the episode; a refused reset (a world
  /// that does not load, a bad start) leaves the running episode, its world and its clock alone.
  bool startEpisode(const sim::WorldSource& source, bool use_world_start, const sim::Pose2& start,
                    std::uint64_t seed, std::string* why) {
    try {
      std::shared_ptr<const sim::World> world = world_;
      const bool new_source = !world_ || source.type != source_.type ||
                              source.file != source_.file ||
                              source.procedural.seed != source_.procedural.seed;
      if (new_source) world = sim::loadWorld(source);
      const sim::Pose2 pose = use_world_start && world->start ? *world->start : start;
      const double episode_time = env_.time();
      env_.reset(world, pose, seed);
      time_offset_ += episode_time;
      if (new_source) {
        world_ = world;
        source_ = source;
        for (const std::string& item : world_->skipped) {
          ROS_WARN("sim_node: skipped %s", item.c_str());
        }
      }
      if (!config_.ground_truth_stem.empty()) writeGroundTruth(pose);
      std_msgs::Header announcement;
      announcement.seq = episode_++;
      announcement.stamp = ros::Time(time_offset_ + env_.time());
      announcement.frame_id = "world";
      episode_reset_.publish(announcement);
      ROS_INFO("sim_node: episode in %s (%zu shapes, %zu people) from (%.2f, %.2f, %.2f), seed %lu",
               world_->name.c_str(), world_->shapes.size(), world_->pedestrians.size(), pose.x,
               pose.y, pose.yaw, static_cast<unsigned long>(seed));
      return true;
    } catch (const std::exception& error) {
      *why = error.what();
      ROS_WARN("sim_node: episode refused: %s", why->c_str());
      return false;
    }
  }

  /// The episode has started by now, so a map that cannot be written is an error, not a refusal.
  void writeGroundTruth(const sim::Pose2& pose) const {
    try {
      sim::GroundTruthMapConfig map_config;
      map_config.sensor_range = config_.sim.lidar.max_range;
      const sim::GroundTruthMap truth = sim::computeGroundTruthMap(*world_, pose, map_config);
      sim::writeGroundTruthMaps(truth, config_.ground_truth_stem);
      // occupancy_node reads this global parameter as the denominator of rho (eq. 13).
      ros::param::set("/sim/explorable_area", truth.explorableArea());
      ROS_INFO("sim_node: explorable area %.1f m^2 (/sim/explorable_area), maps %s_*.yaml",
               truth.explorableArea(), config_.ground_truth_stem.c_str());
    } catch (const std::exception& error) {
      ROS_ERROR("sim_node: ground-truth maps not written: %s", error.what());
    }
  }

  bool onReset(ResetEpisode::Request& request, ResetEpisode::Response& response) {
    sim::WorldSource source = source_;
    if (request.world_type.empty() && !request.world_file.empty()) {
      response.success = false;
      response.message = "world_file '" + request.world_file + "' needs a world_type";
      return true;
    }
    if (!request.world_type.empty()) {
      source.type = request.world_type;
      source.file = request.world_file;
    }
    if (request.procedural_seed != 0) source.procedural.seed = request.procedural_seed;
    std::string why;
    response.success =
        startEpisode(source, request.use_world_start, sim::Pose2{request.x, request.y, request.yaw},
                     request.seed, &why);
    response.message = response.success ? world_->name : why;
    if (response.success) {
      response.obstacles = static_cast<std::uint32_t>(world_->shapes.size());
      response.skipped = world_->skipped;
      episode_restarted_ = true;
    }
    return true;
  }

  ros_conversions::SimNodeConfig config_;
  sim::SimEnvironment env_;
  sim::WorldSource source_;
  std::shared_ptr<const sim::World> world_;
  double time_offset_ = 0.0;
  bool episode_restarted_ = false;
  int ticks_per_odom_ = 1;
  int ticks_since_odom_ = 0;
  ros::Publisher clock_, cloud_, imu_, odom_, collision_, episode_reset_;
  std::uint32_t episode_ = 0;
  ros::Subscriber command_;
  ros::ServiceServer reset_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;  ///< only with publish_tf
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::SimPublisher> node;
  try {
    const auto config = lidar_active_slam::ros_conversions::loadSimNodeConfig(
        lidar_active_slam::ros_conversions::RosParamReader(private_nh));
    node = std::make_unique<lidar_active_slam::SimPublisher>(nh, private_nh, config);
  } catch (const std::exception& error) {
    ROS_FATAL("sim_node: %s", error.what());
    return 1;
  }
  node->run();
  return 0;
}
