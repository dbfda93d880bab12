// occupancy_node: registered scans and poses in; the global 2D map, the policy's local map, the
// exploration figures (eq. 12-13) and the OctoMap out. All mapping is in mapping::OccupancyMapper.
#include <array>
#include <cmath>
#include <deque>
#include <exception>
#include <memory>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "lidar_active_slam/common/input_watch.hpp"
#include "lidar_active_slam/mapping/map_server_io.hpp"
#include "lidar_active_slam/mapping/occupancy_mapper.hpp"
#include "lidar_active_slam/ros/occupancy_conversion.hpp"
#include "lidar_active_slam/ros/occupancy_params.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"
#include "lidar_active_slam/ros/respawn.hpp"

namespace lidar_active_slam {

/// Feeds each cloud with its pose into the mapper and publishes what changed. Bad clouds, missing
/// or stale poses and pose jumps are reported (throttled) and skipped; the node keeps running.
class OccupancyNode {
 public:
  OccupancyNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                const ros_conversions::OccupancyNodeConfig& config)
      : config_(config),
        mapper_(config.mapper),
        watch_(private_nh.param("input_silence_warning", 3.0),
               10.0 * private_nh.param("input_silence_warning", 3.0)) {
    if (!config_.explorable_map.empty()) {
      const mapping::MapServerMap truth = mapping::loadMapServer(config_.explorable_map);
      mapper_.setExplorableArea(mapping::freeArea(truth));
      // rho and H(m) then count known cells inside the explorable area only (eq. 12-13).
      mapper_.grid().setExplorableRegion(
          mapping::explorableRegionOf(truth, config_.mapper.grid.resolution));
      ground_truth_area_ = true;
      ROS_INFO("occupancy_node: explorable area %.1f m^2 from %s", mapping::freeArea(truth),
               config_.explorable_map.c_str());
    }
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>(config_.map_topic, 1, true);
    local_map_pub_ = nh.advertise<sensor_msgs::Image>(config_.local_map_topic, 5);
    local_grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>(config_.local_map_grid_topic, 1);
    exploration_pub_ = nh.advertise<ExplorationStatus>(config_.exploration_topic, 5);
    octomap_pub_ = nh.advertise<sensor_msgs::PointCloud2>(config_.octomap_cloud_topic, 1, true);
    if (config_.pose_source == "tf") {
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);
    } else {
      odometry_sub_ = nh.subscribe(config_.odometry_topic, 50, &OccupancyNode::onOdometry, this);
    }
    cloud_sub_ = nh.subscribe(config_.cloud_topic, 5, &OccupancyNode::onCloud, this);
    const double start = ros::WallTime::now().toSec();
    if (config_.pose_source == "tf") {
      watch_.watch(config_.cloud_topic,
                   "sensor_msgs/PointCloud2 in any frame that tf links to '" + config_.map_frame +
                       "' and '" + config_.base_frame + "'",
                   start);
    } else {
      watch_.watch(config_.cloud_topic,
                   "sensor_msgs/PointCloud2 in frame '" + config_.map_frame + "'", start);
      watch_.watch(
          config_.odometry_topic,
          "nav_msgs/Odometry of '" + config_.base_frame + "' in frame '" + config_.map_frame + "'",
          start);
    }
    watch_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      for (const std::string& line : watch_.due(ros::WallTime::now().toSec())) {
        ROS_WARN("occupancy_node: %s", line.c_str());
      }
    });
    save_map_srv_ = private_nh.advertiseService("save_map", &OccupancyNode::onSaveMap, this);
    reset_srv_ = private_nh.advertiseService("reset", &OccupancyNode::onReset, this);
    if (!config_.episode_reset_topic.empty()) {
      episode_reset_sub_ =
          nh.subscribe(config_.episode_reset_topic, 5, &OccupancyNode::onEpisodeReset, this);
    }
    save_octomap_srv_ =
        private_nh.advertiseService("save_octomap", &OccupancyNode::onSaveOctomap, this);
    resumeAfterRespawn(private_nh);
    if (config_.autosave_period > 0.0) {
      autosave_ = nh.createWallTimer(ros::WallDuration(config_.autosave_period),
                                     &OccupancyNode::onAutosave, this);
    }
  }

  /// Writes both maps if configured to; called once spinning has stopped.
  void saveOnShutdown() {
    if (!config_.save_on_shutdown || (scans_ == 0 && !resumed_)) return;
    std::string message;
    saveMap(&message);
    ROS_INFO("occupancy_node: %s", message.c_str());
    if (mapper_.octomap() != nullptr) {
      saveOctomap(&message);
      ROS_INFO("occupancy_node: %s", message.c_str());
    }
  }

 private:
  struct StampedPose {
    double stamp;
    geometry_msgs::Pose pose;
  };

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    watch_.arrived(config_.odometry_topic, ros::WallTime::now().toSec());
    mapping::RobotPose robot;
    if (!ros_conversions::toRobotPose(msg->pose.pose, &robot)) {
      ROS_WARN_THROTTLE(5.0,
                        "occupancy_node: ignoring odometry with a non-finite pose or a "
                        "non-unit quaternion");
      return;
    }
    const double stamp = msg->header.stamp.toSec();
    if (!poses_.empty() && stamp < poses_.back().stamp)
      poses_.clear();  // time went back (bag loop)
    poses_.push_back({stamp, msg->pose.pose});
    while (poses_.size() > 2 && poses_.front().stamp < stamp - 2.0) poses_.pop_front();
  }

  // The odometry pose nearest to `stamp`, if one is within max_odometry_age.
  const geometry_msgs::Pose* poseAt(double stamp) const {
    const StampedPose* best = nullptr;
    for (const StampedPose& p : poses_) {
      if (best == nullptr || std::fabs(p.stamp - stamp) < std::fabs(best->stamp - stamp)) best = &p;
    }
    if (best == nullptr || std::fabs(best->stamp - stamp) > config_.max_odometry_age)
      return nullptr;
    return &best->pose;
  }

  // Fills points in the map frame, the sensor position and the robot pose; false (logged) if not.
  bool locate(const sensor_msgs::PointCloud2& msg, common::LidarScan* scan,
              geometry_msgs::Point* sensor, mapping::RobotPose* robot) {
    if (config_.pose_source == "odometry") {
      if (msg.header.frame_id != config_.map_frame) {
        ROS_WARN_THROTTLE(5.0,
                          "occupancy_node: cloud frame '%s' is not map_frame '%s' (use "
                          "pose_source tf for sensor-frame clouds); skipping",
                          msg.header.frame_id.c_str(), config_.map_frame.c_str());
        return false;
      }
      const geometry_msgs::Pose* pose = poseAt(msg.header.stamp.toSec());
      if (pose == nullptr) {
        ROS_WARN_THROTTLE(5.0, "occupancy_node: no odometry within %.3f s of the cloud; skipping",
                          config_.max_odometry_age);
        return false;
      }
      ros_conversions::toRobotPose(*pose, robot);
      geometry_msgs::Transform base;
      base.translation.x = pose->position.x;
      base.translation.y = pose->position.y;
      base.translation.z = pose->position.z;
      base.rotation = pose->orientation;
      std::vector<common::LidarPoint> offset(1);
      offset[0].x = static_cast<float>(config_.sensor_offset_x);
      offset[0].y = static_cast<float>(config_.sensor_offset_y);
      offset[0].z = static_cast<float>(config_.sensor_offset_z);
      ros_conversions::transformPoints(base, &offset);
      sensor->x = offset[0].x;
      sensor->y = offset[0].y;
      sensor->z = offset[0].z;
      return true;
    }
    try {
      const ros::Duration timeout(config_.tf_timeout);
      const geometry_msgs::TransformStamped cloud_tf = tf_buffer_.lookupTransform(
          config_.map_frame, msg.header.frame_id, msg.header.stamp, timeout);
      const geometry_msgs::TransformStamped base_tf = tf_buffer_.lookupTransform(
          config_.map_frame, config_.base_frame, msg.header.stamp, timeout);
      ros_conversions::transformPoints(cloud_tf.transform, &scan->points);
      sensor->x = cloud_tf.transform.translation.x;
      sensor->y = cloud_tf.transform.translation.y;
      sensor->z = cloud_tf.transform.translation.z;
      geometry_msgs::Pose pose;
      pose.position.x = base_tf.transform.translation.x;
      pose.position.y = base_tf.transform.translation.y;
      pose.position.z = base_tf.transform.translation.z;
      pose.orientation = base_tf.transform.rotation;
      if (!ros_conversions::toRobotPose(pose, robot)) {
        ROS_WARN_THROTTLE(5.0, "occupancy_node: TF gave a non-finite robot pose; skipping");
        return false;
      }
      return true;
    } catch (const std::exception& error) {
      ROS_WARN_THROTTLE(5.0, "occupancy_node: no transform for the cloud: %s", error.what());
      return false;
    }
  }

  /// A new episode: the old map, poses and counters go; clouds stamped before `stamp` (still on
  /// their way) are dropped.
  void resetMaps(double stamp, const std::string& why) {
    mapper_.reset();
    poses_.clear();
    scans_ = 0;
    reset_stamp_ = stamp;
    ROS_INFO("occupancy_node: maps reset (%s)", why.c_str());
  }

  bool onReset(std_srvs::Empty::Request& /*request*/, std_srvs::Empty::Response& /*response*/) {
    resetMaps(-1.0, "~reset");
    return true;
  }

  void onEpisodeReset(const std_msgs::Header::ConstPtr& msg) {
    resetMaps(msg->stamp.toSec(), "episode " + std::to_string(msg->seq) + " at " +
                                      std::to_string(msg->stamp.toSec()) + " s");
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    watch_.arrived(config_.cloud_topic, ros::WallTime::now().toSec());
    if (msg->header.stamp.toSec() < reset_stamp_) return;  // from the episode before the reset
    const ros_conversions::CloudConversionResult converted =
        ros_conversions::fromPointCloud2(*msg, config_.cloud, &scan_);
    if (!converted.ok) {
      ROS_WARN_THROTTLE(5.0, "occupancy_node: skipping cloud on %s: %s",
                        config_.cloud_topic.c_str(), converted.error.c_str());
      return;
    }
    if (converted.dropped_nonfinite > 0) {
      ROS_DEBUG_THROTTLE(5.0, "occupancy_node: dropped %zu NaN/inf points",
                         converted.dropped_nonfinite);
    }
    if (scan_.points.empty()) {
      ROS_WARN_THROTTLE(5.0, "occupancy_node: empty cloud on %s; skipping",
                        config_.cloud_topic.c_str());
      return;
    }
    geometry_msgs::Point sensor;
    mapping::RobotPose robot;
    if (!locate(*msg, &scan_, &sensor, &robot)) return;
    const mapping::ScanUpdate update =
        mapper_.insertScan(scan_.points, sensor.x, sensor.y, sensor.z, robot);
    if (!update.grid.accepted) {
      ROS_WARN_THROTTLE(2.0, "occupancy_node: scan refused: %s (robot at %.2f, %.2f)",
                        update.grid.rejection.c_str(), robot.x, robot.y);
      return;
    }
    if (update.pose == mapping::PoseJumpGuard::Verdict::kRelocalised) {
      ROS_WARN("occupancy_node: the odometry re-localised to (%.2f, %.2f); mapping from there",
               robot.x, robot.y);
    }
    if (update.grid.too_far + update.grid.nonfinite > 0) {
      ROS_DEBUG_THROTTLE(5.0, "occupancy_node: %zu points beyond max_range, %zu non-finite",
                         update.grid.too_far, update.grid.nonfinite);
    }
    const double stamp = msg->header.stamp.toSec();
    if (scans_++ == 0) first_stamp_ = stamp;
    publish(msg->header.stamp, robot, stamp - first_stamp_);
  }

  void publish(const ros::Time& stamp, const mapping::RobotPose& robot, double elapsed) {
    std_msgs::Header map_header;
    map_header.stamp = stamp;
    map_header.frame_id = config_.map_frame;
    mapper_.localMap(robot, &local_map_);
    std_msgs::Header robot_header = map_header;
    robot_header.frame_id = config_.base_frame;
    local_map_pub_.publish(ros_conversions::localMapToImageMsg(local_map_, robot_header));
    if (local_grid_pub_.getNumSubscribers() > 0) {
      local_grid_pub_.publish(
          ros_conversions::localMapToOccupancyGridMsg(local_map_, robot, map_header));
    }
    updateExplorableArea();
    exploration_pub_.publish(ros_conversions::toExplorationMsg(
        mapper_.exploration(), mapper_.trajectoryLength(), elapsed, map_header));
    const ros::WallTime now = ros::WallTime::now();
    if (scans_ == 1 || (now - last_map_).toSec() >= config_.map_publish_period) {
      map_pub_.publish(ros_conversions::toOccupancyGridMsg(mapper_.grid(), map_header));
      last_map_ = now;
    }
    // The OctoMap may be busy inserting in its worker thread; then the cloud waits a scan.
    std::vector<std::array<float, 3>> voxels;
    if (mapper_.octomap() != nullptr && octomap_pub_.getNumSubscribers() > 0 &&
        (now - last_octomap_).toSec() >= config_.octomap_publish_period &&
        mapper_.octomap()->tryOccupiedVoxels(&voxels)) {
      octomap_pub_.publish(ros_conversions::voxelsToPointCloud2(voxels, map_header));
      last_octomap_ = now;
    }
  }

  // The simulator's ground truth, when it publishes one, overrides the configured area.
  void updateExplorableArea() {
    if (ground_truth_area_ || config_.explorable_area_param.empty()) return;
    double area = 0.0;
    if (ros::param::getCached(config_.explorable_area_param, area) && std::isfinite(area) &&
        area > 0.0) {
      mapper_.setExplorableArea(area);
    }
  }

  // Restarted by roslaunch (respawn): the map saved last (autosave) is reloaded, so a crash costs
  // at most autosave_period of mapping. A new roslaunch on the same master starts empty.
  void resumeAfterRespawn(ros::NodeHandle& private_nh) {
    if (!ros_conversions::restartedByRoslaunch(private_nh) || !config_.resume_after_respawn) return;
    try {
      const mapping::MapServerMap saved = mapping::loadMapServer(config_.map_save_path);
      mapping::loadIntoGrid(saved, &mapper_.grid());
      resumed_ = true;
      ROS_WARN("occupancy_node: restarted by roslaunch: resumed the map saved in %s (%d x %d)",
               config_.map_save_path.c_str(), saved.width, saved.height);
      std_msgs::Header header;
      header.stamp = ros::Time::now();
      header.frame_id = config_.map_frame;
      map_pub_.publish(ros_conversions::toOccupancyGridMsg(mapper_.grid(), header));
    } catch (const std::exception& error) {
      ROS_WARN(
          "occupancy_node: restarted by roslaunch, but the saved map is unusable (%s): "
          "starting empty",
          error.what());
    }
  }

  void onAutosave(const ros::WallTimerEvent&) {
    if (scans_ == saved_scans_) return;  // nothing new
    std::string message;
    if (!saveMap(&message)) {
      ROS_WARN_THROTTLE(60.0, "occupancy_node: autosave: %s", message.c_str());
      return;
    }
    saved_scans_ = scans_;
  }

  bool saveMap(std::string* message) {
    try {
      mapping::saveMapServer(mapping::toMapServerMap(mapper_.grid()), config_.map_save_path);
      *message = "saved the 2D map to " + config_.map_save_path;
      return true;
    } catch (const std::exception& error) {
      *message = std::string("could not save the 2D map: ") + error.what();
      return false;
    }
  }

  bool saveOctomap(std::string* message) {
    if (mapper_.octomap() == nullptr) {
      *message = "the OctoMap is disabled (octomap_enabled: false)";
      return false;
    }
    std::string error;
    mapper_.octomap()->waitIdle();  // include the scan being inserted
    if (!mapper_.octomap()->save(config_.octomap_save_path, &error)) {
      *message = error;
      return false;
    }
    *message = "saved the OctoMap to " + config_.octomap_save_path;
    return true;
  }

  bool onSaveMap(std_srvs::Trigger::Request& /*request*/, std_srvs::Trigger::Response& response) {
    response.success = saveMap(&response.message);
    return true;
  }

  bool onSaveOctomap(std_srvs::Trigger::Request& /*request*/,
                     std_srvs::Trigger::Response& response) {
    response.success = saveOctomap(&response.message);
    return true;
  }

  ros_conversions::OccupancyNodeConfig config_;
  mapping::OccupancyMapper mapper_;
  bool ground_truth_area_ = false;
  common::InputWatch watch_;
  ros::WallTimer watch_timer_;
  common::LidarScan scan_;
  mapping::LocalMap local_map_;
  std::deque<StampedPose> poses_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  long scans_ = 0;
  long saved_scans_ = 0;
  bool resumed_ = false;
  ros::WallTimer autosave_;
  double first_stamp_ = 0.0;
  double reset_stamp_ = -1.0;
  ros::WallTime last_map_;
  ros::WallTime last_octomap_;
  ros::Publisher map_pub_;
  ros::Publisher local_map_pub_;
  ros::Publisher local_grid_pub_;
  ros::Publisher exploration_pub_;
  ros::Publisher octomap_pub_;
  ros::Subscriber cloud_sub_;
  ros::Subscriber odometry_sub_;
  ros::ServiceServer save_map_srv_;
  ros::ServiceServer reset_srv_;
  ros::Subscriber episode_reset_sub_;
  ros::ServiceServer save_octomap_srv_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "occupancy_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::OccupancyNode> node;
  try {
    const auto config = lidar_active_slam::ros_conversions::loadOccupancyNodeConfig(
        lidar_active_slam::ros_conversions::RosParamReader(private_nh));
    node = std::make_unique<lidar_active_slam::OccupancyNode>(nh, private_nh, config);
  } catch (const std::exception& error) {
    ROS_FATAL("occupancy_node: bad parameter: %s", error.what());
    return 1;
  }
  ros::spin();
  node->saveOnShutdown();
  return 0;
}
