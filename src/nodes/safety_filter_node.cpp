// safety_filter_node: any planner's velocity command in, the same command limited so the robot can
// stop before what the latest scan shows in its swept path out (exploration::SafetyFilter).
#include <cmath>
#include <exception>
#include <memory>
#include <string>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/exploration/safety_filter.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"
#include "lidar_active_slam/ros/safety_params.hpp"

namespace lidar_active_slam {

/// Limits each command with the latest scan; stops the robot without a recent scan, and when the
/// planner goes quiet while the robot moves.
class SafetyFilterNode {
 public:
  SafetyFilterNode(ros::NodeHandle& nh, const ros_conversions::SafetyFilterNodeConfig& config)
      : config_(config), filter_(config.safety) {
    output_ = nh.advertise<geometry_msgs::Twist>(config_.output_topic, 5);
    command_sub_ = nh.subscribe(config_.input_topic, 5, &SafetyFilterNode::onCommand, this);
    cloud_sub_ = nh.subscribe(config_.cloud_topic, 2, &SafetyFilterNode::onCloud, this);
    watchdog_ = nh.createTimer(ros::Duration(0.05), &SafetyFilterNode::onTimer, this);
    ROS_INFO("safety_filter_node: %s -> %s, scans from %s, filter %s", config_.input_topic.c_str(),
             config_.output_topic.c_str(), config_.cloud_topic.c_str(),
             config_.safety.enabled ? "on" : "off (commands pass unchanged)");
  }

 private:
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    const auto result = ros_conversions::fromPointCloud2(*msg, cloud_config_, &scan_);
    if (!result.ok) {
      ++refused_scans_;
      ROS_WARN_THROTTLE(2.0, "safety_filter_node: scan refused (%zu so far): %s", refused_scans_,
                        result.error.c_str());
      return;
    }
    filter_.setScan(scan_);
    last_scan_ = ros::Time::now();
  }

  void onCommand(const geometry_msgs::Twist::ConstPtr& msg) {
    last_command_ = ros::Time::now();
    geometry_msgs::Twist out;
    // No drive goes this fast: a command beyond it is malformed, not a request (the swept path of
    // 1e300 m/s is longer than any vector can hold: std::length_error killed the node).
    constexpr double kMaxSpeed = 20.0;  // m/s and rad/s
    if (!(std::abs(msg->linear.x) <= kMaxSpeed && std::abs(msg->angular.z) <= kMaxSpeed)) {
      ++refused_commands_;
      ROS_WARN_THROTTLE(2.0, "safety_filter_node: command refused (%zu so far): %g m/s, %g rad/s",
                        refused_commands_, msg->linear.x, msg->angular.z);
      moving_ = false;
      output_.publish(out);
      return;
    }
    const ros::Time now = ros::Time::now();
    const bool scan_fresh = config_.safety.enabled && !last_scan_.isZero() && now >= last_scan_ &&
                            (now - last_scan_).toSec() <= config_.max_scan_age;
    if (config_.safety.enabled && !scan_fresh) {
      ROS_WARN_THROTTLE(2.0, "safety_filter_node: zero velocity: %s",
                        last_scan_.isZero() ? "no scan received yet" : "the scan is stale");
    } else {
      const exploration::SafeCommand safe = filter_.limit(msg->linear.x, msg->angular.z);
      out.linear.x = safe.linear;
      out.angular.z = safe.angular;
      if (safe.limited) ROS_WARN_THROTTLE(2.0, "safety_filter_node: %s", safe.reason.c_str());
    }
    moving_ = out.linear.x != 0.0 || out.angular.z != 0.0;
    output_.publish(out);
  }

  void onTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    if (!moving_ || last_command_.isZero()) return;
    if (now >= last_command_ && (now - last_command_).toSec() <= config_.max_command_age) return;
    ROS_WARN("safety_filter_node: zero velocity: no command on %s for %.2f s",
             config_.input_topic.c_str(), (now - last_command_).toSec());
    output_.publish(geometry_msgs::Twist());
    moving_ = false;
  }

  ros_conversions::SafetyFilterNodeConfig config_;
  exploration::SafetyFilter filter_;
  ros_conversions::CloudConversionConfig cloud_config_;
  common::LidarScan scan_;
  ros::Time last_scan_;
  ros::Time last_command_;
  bool moving_ = false;
  std::size_t refused_scans_ = 0;
  std::size_t refused_commands_ = 0;
  ros::Publisher output_;
  ros::Subscriber command_sub_;
  ros::Subscriber cloud_sub_;
  ros::Timer watchdog_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "safety_filter_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::SafetyFilterNode> node;
  try {
    const auto config = lidar_active_slam::ros_conversions::loadSafetyFilterNodeConfig(
        lidar_active_slam::ros_conversions::RosParamReader(private_nh));
    node = std::make_unique<lidar_active_slam::SafetyFilterNode>(nh, config);
  } catch (const std::exception& error) {
    ROS_FATAL("safety_filter_node: bad parameter: %s", error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
