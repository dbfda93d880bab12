// lio_node: clouds and IMU readings in; odometry, tf, path, the de-skewed cloud and the map out.
#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <memory>

#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include "lidar_active_slam/lio/lio_estimator.hpp"
#include "lidar_active_slam/lio/trajectory.hpp"
#include "lidar_active_slam/lio/voxel_map.hpp"
#include "lidar_active_slam/ros/lio_params.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"
#include "lidar_active_slam/ros/respawn.hpp"

namespace lidar_active_slam {

namespace {
geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose msg;
  const Eigen::Quaterniond q(pose.linear());
  msg.position.x = pose.translation().x();
  msg.position.y = pose.translation().y();
  msg.position.z = pose.translation().z();
  msg.orientation.x = q.x();
  msg.orientation.y = q.y();
  msg.orientation.z = q.z();
  msg.orientation.w = q.w();
  return msg;
}
}  // namespace

/// Buffers sweeps until the IMU has caught up with their end (or imu_wait passed), runs the
/// estimator and publishes what it found. Bad input is counted and logged (throttled); only finite
/// poses of tracked sweeps are ever published. The latest pose is kept in the private parameter
/// `resume_pose` ([x, y, z, yaw] of base_link in odom): an instance restarted by roslaunch
/// (respawn) starts its estimator there, so odom stays where the maps downstream have it.
class LioOdometryServer {
 public:
  LioOdometryServer(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                    const ros_conversions::LioNodeConfig& config)
      : config_(config), private_nh_(private_nh), estimator_(config.lio) {
    if (ros_conversions::restartedByRoslaunch(private_nh_)) resumePose();
    odometry_pub_ = nh.advertise<nav_msgs::Odometry>("/lio/odometry", 20);
    path_pub_ = nh.advertise<nav_msgs::Path>("/lio/path", 2);
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("/lio/cloud_registered", 5);
    deskewed_pub_ = nh.advertise<sensor_msgs::PointCloud2>("/lio/cloud_deskewed", 5);
    map_pub_ = nh.advertise<sensor_msgs::PointCloud2>("/lio/map", 1);
    // A short cloud queue: a sweep that waited long is stale (skip_when_behind drops it anyway).
    cloud_sub_ = nh.subscribe(config_.cloud_topic, config_.skip_when_behind ? 2 : 50,
                              &LioOdometryServer::onCloud, this);
    if (config_.lio.use_imu) {
      imu_sub_ = nh.subscribe(config_.imu_topic, 2000, &LioOdometryServer::onImu, this);
    }
    reset_sub_ = nh.subscribe(config_.reset_topic, 5, &LioOdometryServer::onReset, this);
    save_srv_ = private_nh.advertiseService("save_map", &LioOdometryServer::onSaveMap, this);
    path_.header.frame_id = config_.odom_frame;
    ROS_INFO("lio_node: clouds on %s, IMU %s%s", config_.cloud_topic.c_str(),
             config_.lio.use_imu ? "on " : "off (LiDAR-only)",
             config_.lio.use_imu ? config_.imu_topic.c_str() : "");
  }

  ~LioOdometryServer() {
    if (!config_.trajectory_path.empty()) {
      if (lio::writeTum(config_.trajectory_path, trajectory_)) {
        ROS_INFO("lio_node: wrote %zu poses to %s", trajectory_.size(),
                 config_.trajectory_path.c_str());
      } else {
        ROS_ERROR("lio_node: cannot write %s", config_.trajectory_path.c_str());
      }
    }
  }

 private:
  // The clock itself went back (a simulator restarted without an episode reset, a bag played in
  // a loop): what the estimator holds belongs to another timeline, so it starts afresh. A single
  // message with an old stamp on a steady clock is refused as out of order instead.
  void checkClock() {
    const double now = ros::Time::now().toSec();
    if (now < last_clock_ - 0.5) {
      ++time_jumps_;
      ROS_WARN("lio_node: time went back %.2f s (jump %zu): restarting the estimator",
               last_clock_ - now, time_jumps_);
      restart();
    }
    last_clock_ = now;
  }

  void onImu(const sensor_msgs::Imu::ConstPtr& msg) {
    checkClock();
    const lio::ImuInput input = estimator_.addImu(ros_conversions::fromImuMessage(*msg));
    if (input == lio::ImuInput::kStampNotIncreasing) {
      ROS_WARN_THROTTLE(5.0, "lio_node: IMU stamps repeat or go back (%zu dropped)",
                        estimator_.counters().imu_not_increasing);
      return;
    }
    if (input == lio::ImuInput::kNotFinite) {
      ROS_WARN_THROTTLE(5.0, "lio_node: IMU reading not finite (%zu dropped)",
                        estimator_.counters().imu_not_finite);
      return;
    }
    latest_imu_ = msg->header.stamp.toSec();
    processPending(false);
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    checkClock();
    common::LidarScan scan;
    const ros_conversions::CloudConversionResult converted =
        ros_conversions::fromPointCloud2(*msg, config_.cloud, &scan);
    if (!converted.ok) {
      ++bad_clouds_;
      ROS_WARN_THROTTLE(5.0, "lio_node: cloud refused (%zu so far): %s", bad_clouds_,
                        converted.error.c_str());
      return;
    }
    if (scan.points.empty()) {
      ++bad_clouds_;
      ROS_WARN_THROTTLE(5.0, "lio_node: empty cloud skipped (%zu so far)", bad_clouds_);
      return;
    }
    if (!scan.has_time) {
      ROS_WARN_ONCE("lio_node: clouds carry no point time: times from the azimuth");
    }
    pending_.push_back(std::move(scan));
    processPending(false);
    // A sweep that waited longer than imu_wait goes on without the missing readings.
    processPending(true);
  }

  static double sweepEnd(const common::LidarScan& scan) {
    double end = scan.stamp;
    for (const auto& p : scan.points) end = std::max(end, scan.stamp + double(p.time));
    return end;
  }

  void processPending(bool timed_out) {
    if (config_.skip_when_behind) {
      // Behind: a newer sweep is complete already; registering the older one first would only
      // add latency. The IMU bridges the skipped sweep.
      while (pending_.size() > 1 &&
             (!config_.lio.use_imu || latest_imu_ >= sweepEnd(pending_[1]))) {
        pending_.pop_front();
        ++skipped_sweeps_;
        ROS_WARN_THROTTLE(10.0, "lio_node: behind the input, skipped %zu sweeps so far",
                          skipped_sweeps_);
      }
    }
    while (!pending_.empty()) {
      const common::LidarScan& scan = pending_.front();
      const double end = sweepEnd(scan);
      const bool imu_ready = !config_.lio.use_imu || latest_imu_ >= end;
      const double newest_cloud = pending_.back().stamp;
      const bool waited = timed_out && newest_cloud - scan.stamp >= config_.imu_wait - 1e-3;
      if (!imu_ready && !waited) return;
      process(scan);
      pending_.pop_front();
    }
  }

  void process(const common::LidarScan& scan) {
    // The sensor-frame copy of the sweep only while /lio/cloud_deskewed has a subscriber.
    estimator_.setKeepSensorFrameSweep(deskewed_pub_.getNumSubscribers() > 0);
    const lio::ScanResult result = estimator_.processScan(scan);
    if (result.status == lio::ScanStatus::kInitialising) {
      ROS_INFO_THROTTLE(2.0, "lio_node: %s", result.message.c_str());
      return;
    }
    if (result.status == lio::ScanStatus::kRejected) {
      ROS_WARN_THROTTLE(5.0, "lio_node: %s", result.message.c_str());
      return;
    }
    if (result.status == lio::ScanStatus::kRecovered) {
      ROS_WARN_THROTTLE(1.0, "lio_node: %s (%zu recoveries)", result.message.c_str(),
                        estimator_.counters().recoveries);
    }
    if (result.degenerate) {
      ROS_WARN_THROTTLE(5.0, "lio_node: degenerate scan (smallest eigenvalue %.1f; %zu so far)",
                        result.eigenvalues(0), estimator_.counters().degenerate_scans);
    }
    if (!result.base_pose.matrix().allFinite() || !result.velocity.allFinite()) {
      ROS_ERROR_THROTTLE(1.0, "lio_node: non-finite pose withheld");
      return;
    }
    publish(result, scan.frame_id);
  }

  // The pose the instance before this one published last. The robot stopped when the odometry
  // went stale (the planners' watchdogs), so it is about there; the local map starts empty.
  void resumePose() {
    std::vector<double> saved;
    if (!private_nh_.getParam("resume_pose", saved) || saved.size() != 4 ||
        !std::all_of(saved.begin(), saved.end(), [](double v) { return std::isfinite(v); })) {
      ROS_WARN("lio_node: restarted by roslaunch without a usable ~resume_pose: odom starts here");
      return;
    }
    estimator_.startAt(lio::isometryFromXyzRpy(Eigen::Vector3d(saved[0], saved[1], saved[2]),
                                               Eigen::Vector3d(0.0, 0.0, saved[3])));
    ROS_WARN(
        "lio_node: restarted by roslaunch: the estimator starts at its last pose (%.2f, %.2f, "
        "%.2f), yaw %.3f, with an empty local map",
        saved[0], saved[1], saved[2], saved[3]);
  }

  void publish(const lio::ScanResult& result, const std::string& sensor_frame) {
    ros::Time stamp;
    stamp.fromSec(result.stamp);
    nav_msgs::Odometry odom;
    odom.header.stamp = stamp;
    odom.header.frame_id = config_.odom_frame;
    odom.child_frame_id = config_.base_frame;
    odom.pose.pose = toPoseMsg(result.base_pose);
    const Eigen::Vector3d v_base = result.base_pose.linear().transpose() * result.velocity;
    odom.twist.twist.linear.x = v_base.x();
    odom.twist.twist.linear.y = v_base.y();
    odom.twist.twist.linear.z = v_base.z();
    odometry_pub_.publish(odom);
    trajectory_.push_back({result.stamp, result.base_pose});

    if (config_.publish_tf) {
      geometry_msgs::TransformStamped tf;
      tf.header = odom.header;
      tf.child_frame_id = config_.base_frame;
      tf.transform.translation.x = odom.pose.pose.position.x;
      tf.transform.translation.y = odom.pose.pose.position.y;
      tf.transform.translation.z = odom.pose.pose.position.z;
      tf.transform.rotation = odom.pose.pose.orientation;
      broadcaster_.sendTransform(tf);
    }
    geometry_msgs::PoseStamped pose;
    pose.header = odom.header;
    pose.pose = odom.pose.pose;
    path_.header.stamp = stamp;
    path_.poses.push_back(pose);
    if (static_cast<int>(path_.poses.size()) > config_.path_max_poses) {
      path_.poses.erase(path_.poses.begin());
    }
    path_pub_.publish(path_);

    common::LidarScan registered;
    registered.stamp = result.stamp;
    registered.frame_id = config_.odom_frame;
    registered.has_ring = true;
    registered.has_time = true;
    registered.points = result.registered;
    cloud_pub_.publish(ros_conversions::toPointCloud2(registered));

    // The sweep in the LiDAR's frame at its end time (the stamp), motion removed: every point's
    // time is 0, so a consumer that de-skews does nothing more.
    if (!result.deskewed.empty()) {
      common::LidarScan deskewed;
      deskewed.stamp = result.stamp;
      deskewed.frame_id = sensor_frame;
      deskewed.has_ring = true;
      deskewed.has_time = true;
      deskewed.points = result.deskewed;
      deskewed_pub_.publish(ros_conversions::toPointCloud2(deskewed));
    }

    if (map_pub_.getNumSubscribers() > 0 &&
        result.stamp - last_map_publish_ > config_.map_publish_period) {
      last_map_publish_ = result.stamp;
      common::LidarScan map;
      map.stamp = result.stamp;
      map.frame_id = config_.odom_frame;
      for (const Eigen::Vector3d& p : estimator_.localMaps().planes.points()) {
        common::LidarPoint q;
        q.x = static_cast<float>(p.x());
        q.y = static_cast<float>(p.y());
        q.z = static_cast<float>(p.z());
        map.points.push_back(q);
      }
      map_pub_.publish(ros_conversions::toPointCloud2(map));
    }
    // Last: a parameter set is a call to the master, which nothing downstream should wait for.
    const Eigen::Matrix3d r = result.base_pose.linear();
    private_nh_.setParam(
        "resume_pose",
        std::vector<double>{odom.pose.pose.position.x, odom.pose.pose.position.y,
                            odom.pose.pose.position.z, std::atan2(r(1, 0), r(0, 0))});
  }

  void onReset(const std_msgs::Header::ConstPtr& msg) {
    ROS_INFO("lio_node: episode %u reset at %.3f s: restarting the estimator", msg->seq,
             msg->stamp.toSec());
    restart();
  }

  void restart() {
    estimator_.reset();
    private_nh_.deleteParam("resume_pose");  // odom starts on the robot again
    pending_.clear();
    path_.poses.clear();
    latest_imu_ = -1.0;
    last_map_publish_ = -1e9;
  }

  bool onSaveMap(std_srvs::Trigger::Request& /*request*/, std_srvs::Trigger::Response& response) {
    const auto points = estimator_.globalMap();
    response.success = lio::writePcd(config_.map_save_path, points);
    response.message = (response.success ? "wrote " : "cannot write ") +
                       std::to_string(points.size()) + " points to " + config_.map_save_path;
    return true;
  }

  ros_conversions::LioNodeConfig config_;
  ros::NodeHandle private_nh_;
  lio::LioEstimator estimator_;
  std::deque<common::LidarScan> pending_;
  double latest_imu_ = -1.0;
  double last_map_publish_ = -1e9;
  double last_clock_ = 0.0;
  std::size_t time_jumps_ = 0;
  std::size_t bad_clouds_ = 0;
  std::size_t skipped_sweeps_ = 0;
  nav_msgs::Path path_;
  lio::Trajectory trajectory_;
  ros::Publisher odometry_pub_, path_pub_, cloud_pub_, deskewed_pub_, map_pub_;
  ros::Subscriber cloud_sub_, imu_sub_, reset_sub_;
  ros::ServiceServer save_srv_;
  tf2_ros::TransformBroadcaster broadcaster_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "lio_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::LioOdometryServer> node;
  try {
    const auto config = lidar_active_slam::ros_conversions::loadLioNodeConfig(
        lidar_active_slam::ros_conversions::RosParamReader(private_nh));
    node = std::make_unique<lidar_active_slam::LioOdometryServer>(nh, private_nh, config);
  } catch (const std::exception& error) {
    ROS_FATAL("lio_node: %s", error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
