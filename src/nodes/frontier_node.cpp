// frontier_node: nearest-frontier exploration on ROS: /map, the robot's odometry and the latest
// LiDAR scan in, /cmd_vel at control_rate out. All decisions are exploration::FrontierExplorer's.
// With drive: false it only guides (policy_node's guided card): it plans and publishes its plan
// and the command it would drive (~advice, geometry_msgs/TwistStamped, for policy_node's stall
// fallback) at every decision, and /cmd_vel is not even advertised.
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <string>

#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/exploration/frontier_explorer.hpp"
#include "lidar_active_slam/ros/frontier_params.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"
#include "lidar_active_slam/ros/yaw_quaternion.hpp"

namespace lidar_active_slam {

/// Converts the inputs for the FrontierExplorer and publishes its commands; stops the robot and
/// says why while the map, the pose or the scan is missing or stale (never drives blind).
class FrontierNode {
 public:
  FrontierNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
               const ros_conversions::FrontierNodeConfig& config)
      : config_(config), explorer_(config.explorer) {
    ros::NodeHandle& plan_nh = config_.plan_topic.rfind("~", 0) == 0 ? private_nh : nh;
    const std::string plan_topic =
        config_.plan_topic.rfind("~", 0) == 0 ? config_.plan_topic.substr(1) : config_.plan_topic;
    if (config_.drive) cmd_vel_ = nh.advertise<geometry_msgs::Twist>(config_.cmd_vel_topic, 5);
    plan_ = plan_nh.advertise<nav_msgs::Path>(plan_topic, 1, true);
    // A guide's own command at every decision (policy_node's stall fallback drives it).
    if (!config_.drive) advice_ = private_nh.advertise<geometry_msgs::TwistStamped>("advice", 5);
    map_sub_ = nh.subscribe(config_.map_topic, 1, &FrontierNode::onMap, this);
    odom_sub_ = nh.subscribe(config_.odometry_topic, 20, &FrontierNode::onOdometry, this);
    cloud_sub_ = nh.subscribe(config_.cloud_topic, 2, &FrontierNode::onCloud, this);
    timer_ =
        nh.createTimer(ros::Duration(1.0 / config_.control_rate), &FrontierNode::onTimer, this);
    watchdog_ =
        nh.createTimer(ros::Duration(1.0 / config_.watchdog_rate), &FrontierNode::onWatchdog, this);
    ROS_INFO("frontier_node: safety filter %s, person avoidance %s",
             config_.explorer.safety.enabled ? "on" : "off",
             config_.explorer.avoidance.enabled ? "on" : "off");
    if (config_.drive) {
      ROS_INFO("frontier_node: driving (commands on %s)", config_.cmd_vel_topic.c_str());
    } else {
      ROS_INFO(
          "frontier_node: guide only (drive: false): the plan on %s and its own command on %s "
          "at every decision, nothing on %s",
          plan_.getTopic().c_str(), advice_.getTopic().c_str(), config_.cmd_vel_topic.c_str());
    }
  }

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    exploration::GridPicture picture;
    picture.width = static_cast<int>(msg->info.width);
    picture.height = static_cast<int>(msg->info.height);
    picture.resolution = msg->info.resolution;
    picture.origin_x = msg->info.origin.position.x;
    picture.origin_y = msg->info.origin.position.y;
    picture.cells = msg->data;
    try {
      if (!grid_) {
        grid_ = std::make_unique<exploration::PlanningGrid>(picture.resolution,
                                                            config_.explorer.costmap);
      }
      grid_->updateFromPicture(picture, config_.occupied_threshold);
      have_map_ = true;
      map_frame_ = msg->header.frame_id;
    } catch (const std::invalid_argument& error) {
      warn("map refused (" + std::to_string(++refused_maps_) + " so far): " + error.what());
    }
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const auto& p = msg->pose.pose;
    const double yaw = ros_conversions::yawOf(p.orientation);
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(yaw)) {
      warn("odometry refused (" + std::to_string(++refused_odometry_) +
           " so far): a non-finite pose");
      return;
    }
    const double stamp = stampOf(msg->header.stamp);
    if (stamp < pose_stamp_ - 1e-6) startAfresh("odometry stamp went back");
    pose_ = exploration::Pose2D{p.position.x, p.position.y, yaw};
    pose_stamp_ = stamp;
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    const ros_conversions::CloudConversionResult converted =
        ros_conversions::fromPointCloud2(*msg, ros_conversions::CloudConversionConfig{}, &scan_);
    if (!converted.ok) {
      warn("cloud refused (" + std::to_string(++refused_clouds_) + " so far): " + converted.error);
      return;
    }
    const double stamp = stampOf(msg->header.stamp);
    if (stamp < scan_stamp_ - 1e-6) startAfresh("scan stamp went back");
    obstacles_ =
        exploration::scanObstacles(scan_.points, config_.sensor_offset_x, config_.sensor_offset_y,
                                   config_.sensor_offset_z, config_.explorer);
    scan_stamp_ = stamp;
  }

  // Why the robot must stand still now ("" when it may drive). Inputs stamped after now mean the
  // clock went back (a simulator reset, a bag loop): everything is forgotten and begins anew.
  std::string stopReason(double now) {
    if (pose_stamp_ > now + 1e-3 || scan_stamp_ > now + 1e-3 || now < last_now_ - 1e-3) {
      startAfresh("time went back");
    }
    last_now_ = now;
    std::string why;
    if (!have_map_) {
      why = "no map on " + config_.map_topic + " yet";
    } else if (pose_stamp_ < 0.0 || now - pose_stamp_ > config_.max_input_age) {
      why = "no odometry on " + config_.odometry_topic + " for " +
            std::to_string(age(pose_stamp_)) + " s";
    } else if (scan_stamp_ < 0.0 || now - scan_stamp_ > config_.max_input_age + 0.1) {
      why = "no scan on " + config_.cloud_topic + " for " + std::to_string(age(scan_stamp_)) + " s";
    }
    return why;
  }

  void startAfresh(const std::string& what) {
    warn(what + ": inputs and plan forgotten, starting afresh");
    pose_stamp_ = -1.0;
    scan_stamp_ = -1.0;
    obstacles_.clear();
    explorer_.reset();
  }

  // Between commands: a zero as soon as an input goes stale (within 1 / watchdog_rate).
  void onWatchdog(const ros::TimerEvent&) {
    if (!moving_) return;
    const std::string why = stopReason(ros::Time::now().toSec());
    if (why.empty()) return;
    warn("zero velocity: " + why);
    command(geometry_msgs::Twist());
    moving_ = false;
  }

  // The follower's command on cmd_vel_topic; dropped when the node only guides.
  void command(const geometry_msgs::Twist& twist) {
    if (config_.drive) cmd_vel_.publish(twist);
  }

  void onTimer(const ros::TimerEvent&) {
    const double now = ros::Time::now().toSec();
    geometry_msgs::Twist twist;  // zero unless the explorer decides
    const std::string why = stopReason(now);
    if (!why.empty()) {
      warn((config_.drive ? "zero velocity: " : "no plan: ") + why);
      command(twist);
      moving_ = false;
      return;
    }
    const exploration::ExplorerDecision d = explorer_.decide(now, pose_, *grid_, obstacles_);
    twist.linear.x = d.linear;
    twist.angular.z = d.angular;
    command(twist);
    moving_ = config_.drive && (twist.linear.x != 0.0 || twist.angular.z != 0.0);
    if (!d.note.empty()) ROS_INFO("frontier_node: %s", d.note.c_str());
    // A guide's plan is sent every decision, so that its stamp tells the policy the guide is
    // alive (no replanning while recovering, up to recovery_rotate_time + recovery_backoff_time).
    if (d.replanned || !config_.drive) publishPlan();
    if (!config_.drive) {
      geometry_msgs::TwistStamped advice;
      advice.header.stamp = ros::Time(now);
      advice.header.frame_id = "base_link";
      advice.twist = twist;
      advice_.publish(advice);
    }
  }

  // The plan as exploration::FrontierGuide draws it: empty without a plan and once done.
  void publishPlan() {
    nav_msgs::Path path;
    path.header.stamp = ros::Time::now();
    path.header.frame_id = map_frame_;
    const exploration::PlannedPath& plan = explorer_.plan();
    if (!plan.found || explorer_.done()) {
      plan_.publish(path);
      return;
    }
    for (const exploration::Point2& p : plan.points) {
      geometry_msgs::PoseStamped pose;
      pose.header = path.header;
      pose.pose.position.x = p.x;
      pose.pose.position.y = p.y;
      pose.pose.orientation.w = 1.0;
      path.poses.push_back(pose);
    }
    plan_.publish(path);
  }

  static double stampOf(const ros::Time& stamp) {
    return stamp.isZero() ? ros::Time::now().toSec() : stamp.toSec();
  }
  static double age(double stamp) {
    return stamp < 0.0 ? INFINITY : ros::Time::now().toSec() - stamp;
  }

  // Throttled per kind of reason (the text before its first digit).
  void warn(const std::string& reason) {
    const std::string kind = reason.substr(0, reason.find_first_of("0123456789"));
    const ros::WallTime wall = ros::WallTime::now();
    const auto last = last_warning_.find(kind);
    if (last != last_warning_.end() && (wall - last->second).toSec() < config_.warn_period) return;
    last_warning_[kind] = wall;
    ROS_WARN("frontier_node: %s", reason.c_str());
  }

  ros_conversions::FrontierNodeConfig config_;
  exploration::FrontierExplorer explorer_;
  std::unique_ptr<exploration::PlanningGrid> grid_;
  bool have_map_ = false;
  std::string map_frame_;
  exploration::Pose2D pose_;
  double pose_stamp_ = -1.0;
  common::LidarScan scan_;
  std::vector<exploration::Point2> obstacles_;
  double scan_stamp_ = -1.0;
  double last_now_ = 0.0;
  bool moving_ = false;
  std::size_t refused_maps_ = 0;
  std::size_t refused_odometry_ = 0;
  std::size_t refused_clouds_ = 0;
  ros::Publisher cmd_vel_;
  ros::Publisher plan_;
  ros::Publisher advice_;
  ros::Subscriber map_sub_;
  ros::Subscriber odom_sub_;
  ros::Subscriber cloud_sub_;
  ros::Timer timer_;
  ros::Timer watchdog_;
  std::map<std::string, ros::WallTime> last_warning_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "frontier_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::FrontierNode> node;
  try {
    const auto config = lidar_active_slam::ros_conversions::loadFrontierNodeConfig(
        lidar_active_slam::ros_conversions::RosParamReader(private_nh));
    node = std::make_unique<lidar_active_slam::FrontierNode>(nh, private_nh, config);
  } catch (const std::exception& error) {
    ROS_FATAL("frontier_node: refusing to start: %s", error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
