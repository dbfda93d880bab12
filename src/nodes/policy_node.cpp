// policy_node: depth images and local maps in, /cmd_vel and the D3QN decision out (paper Fig. 2).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/PolicyDecision.h"
#include "lidar_active_slam/common/input_watch.hpp"
#include "lidar_active_slam/exploration/action_mask.hpp"
#include "lidar_active_slam/exploration/safety_filter.hpp"
#include "lidar_active_slam/policy/policy_controller.hpp"
#include "lidar_active_slam/ros/policy_params.hpp"

namespace lidar_active_slam {

/// Converts the inputs for the PolicyController, publishes what it commands and says why when it
/// stops the robot.
class PolicyNode {
 public:
  PolicyNode(ros::NodeHandle& nh, const ros_conversions::PolicyNodeConfig& config)
      : config_(config),
        policy_(config.policy),
        controller_(&policy_, config.max_input_age),
        safety_(config.safety),
        masked_(config.action_mask == "card" ? policy_.card().action_mask
                                             : config.action_mask == "on"),
        masker_(config.mask, policy_.card().linear_actions, policy_.card().angular_actions),
        watch_(config.input_silence_warning, 10.0 * config.input_silence_warning) {
    masker_.relaxWhenTrapped(policy_.card().anti_stall);
    cmd_vel_ = nh.advertise<geometry_msgs::Twist>(config_.cmd_vel_topic, 5);
    decision_ = nh.advertise<lidar_active_slam::PolicyDecision>(config_.decision_topic, 5);
    map_sub_ = nh.subscribe(config_.map_topic, 2, &PolicyNode::onMap, this);
    depth_sub_ = nh.subscribe(config_.depth_topic, 2, &PolicyNode::onDepth, this);
    if (config_.safety.enabled || masked_) {
      cloud_sub_ = nh.subscribe(config_.cloud_topic, 2, &PolicyNode::onCloud, this);
    }
    const double start = ros::WallTime::now().toSec();
    watch_.watch(config_.depth_topic, "sensor_msgs/Image 32FC1 depth images (depth_image_node)",
                 start);
    watch_.watch(config_.map_topic, "sensor_msgs/Image 32FC1 local maps (occupancy_node)", start);
    if (config_.safety.enabled) {
      watch_.watch(config_.cloud_topic, "sensor_msgs/PointCloud2 scans for the safety filter",
                   start);
    }
    watch_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      for (const std::string& line : watch_.due(ros::WallTime::now().toSec())) {
        ROS_WARN("policy_node: %s", line.c_str());
      }
    });
    watchdog_ =
        nh.createTimer(ros::Duration(1.0 / config_.watchdog_rate), &PolicyNode::onTimer, this);
    ROS_INFO("policy_node: model '%s' (%zu weights, %s linear layers), beta %.3f, %s acting",
             policy_.card().name.c_str(), policy_.network().parameterCount(),
             config_.policy.linear_precision.c_str(), config_.policy.beta,
             config_.policy.noisy ? "noisy" : "mean-weight");
    ROS_INFO("policy_node: safety filter %s",
             config_.safety.enabled ? ("on, scans from " + config_.cloud_topic).c_str() : "off");
    ROS_INFO("policy_node: safety action mask %s (action_mask: %s)", masked_ ? "on" : "off",
             config_.action_mask.c_str());
  }

 private:
  void onMap(const sensor_msgs::Image::ConstPtr& msg) {
    watch_.arrived(config_.map_topic, ros::WallTime::now().toSec());
    std::string why;
    try {
      policy::Frame frame = ros_conversions::frameFromImageMsg(*msg);
      why = controller_.onLocalMap(frame, now());
      if (why.empty() && masked_) last_map_ = std::move(frame);
    } catch (const std::invalid_argument& error) {
      why = error.what();
    }
    if (!why.empty()) {
      ++refused_maps_;
      warn("local map refused (" + std::to_string(refused_maps_) + " so far): " + why);
    }
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    watch_.arrived(config_.cloud_topic, ros::WallTime::now().toSec());
    const ros_conversions::CloudConversionResult result =
        ros_conversions::fromPointCloud2(*msg, config_.cloud, &scan_);
    if (!result.ok) {
      ++refused_scans_;
      warn("scan refused (" + std::to_string(refused_scans_) + " so far): " + result.error);
      return;
    }
    safety_.setScan(scan_);
    last_scan_ = ros::Time::now();
    if (masked_) {
      scan_xy_.clear();
      const exploration::SafetyFilterConfig& f = config_.mask.filter;
      exploration::appendObstaclePoints(scan_.points, f, f.sensor_offset_x, f.sensor_offset_y,
                                        f.sensor_offset_z, &scan_xy_);
    }
  }

  void onDepth(const sensor_msgs::Image::ConstPtr& msg) {
    const ros::WallTime received = ros::WallTime::now();
    watch_.arrived(config_.depth_topic, received.toSec());
    policy::DriveCommand command;
    try {
      command =
          controller_.onDepthImage(ros_conversions::frameFromImageMsg(*msg), now(), actionMask());
    } catch (const std::invalid_argument& error) {
      ++refused_depth_;
      command.publish = true;
      command.stop_reason =
          "depth image refused (" + std::to_string(refused_depth_) + " so far): " + error.what();
    }
    send(command, msg->header, received);
  }

  void onTimer(const ros::TimerEvent&) {
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    send(controller_.onTimer(now()), header, ros::WallTime::now());
  }

  // header: the depth image's (its stamp is the scan's, carried through for latency);
  // received: wall time the input that caused this command arrived.
  void send(const policy::DriveCommand& command, const std_msgs::Header& header,
            const ros::WallTime& received) {
    if (!command.publish) return;
    geometry_msgs::Twist twist;  // zero unless the policy decided
    if (!command.stop) {
      const exploration::SafeCommand safe = limit(command.linear, command.angular);
      twist.linear.x = safe.linear;
      twist.angular.z = safe.angular;
      if (safe.limited) warn("safety filter: " + safe.reason);
    } else {
      warn("zero velocity: " + command.stop_reason);
    }
    cmd_vel_.publish(twist);
    last_linear_ = twist.linear.x;
    const ros::WallTime published = ros::WallTime::now();
    const policy::Decision& d = command.decision;
    if (!d.ok) return;
    lidar_active_slam::PolicyDecision out;
    out.header = header;
    for (std::size_t i = 0; i < out.linear_q.size() && i < d.q.linear.size(); ++i) {
      out.linear_q[i] = d.q.linear[i];
    }
    for (std::size_t i = 0; i < out.angular_q.size() && i < d.q.angular.size(); ++i) {
      out.angular_q[i] = d.q.angular[i];
    }
    out.linear_index = static_cast<std::uint8_t>(d.linear_index);
    out.angular_index = static_cast<std::uint8_t>(d.angular_index);
    out.chosen_linear_velocity = d.chosen_linear_velocity;
    out.chosen_angular_velocity = d.angular_velocity;
    out.speed_capped = d.speed_capped;
    out.linear_velocity = twist.linear.x;
    out.angular_velocity = twist.angular.z;
    out.kept_previous_turn = d.kept_previous_turn;
    out.inference_time_ms = d.inference_ms;
    out.input_received.sec = received.sec;
    out.input_received.nsec = received.nsec;
    out.cmd_vel_published.sec = published.sec;
    out.cmd_vel_published.nsec = published.nsec;
    decision_.publish(out);
  }

  // The safety filter's verdict on a decision; without a recent scan the robot does not move.
  exploration::SafeCommand limit(double linear, double angular) const {
    if (!config_.safety.enabled) return safety_.limit(linear, angular);
    const ros::Time time = ros::Time::now();
    if (last_scan_.isZero() || time < last_scan_ ||
        (time - last_scan_).toSec() > config_.max_scan_age) {
      exploration::SafeCommand stop;
      stop.linear = stop.angular = stop.scale = 0.0;
      stop.limited = stop.stopped = true;
      stop.reason = last_scan_.isZero() ? "stopped: no scan received yet on " + config_.cloud_topic
                                        : "stopped: the scan is stale or from before a time jump";
      return stop;
    }
    return safety_.limit(linear, angular);
  }

  // The safety action mask for this decision (empty when off): the local map's occupied cells
  // and the latest scan's returns (a stale scan is left out); the speed is the last command's,
  // as the node has no odometry.
  std::vector<std::uint8_t> actionMask() {
    if (!masked_ || last_map_.values.empty()) return {};
    const ros::Time time = ros::Time::now();
    const bool fresh = !last_scan_.isZero() && time >= last_scan_ &&
                       (time - last_scan_).toSec() <= config_.max_scan_age;
    try {
      masker_.setObstaclesFromLocalMap(last_map_.values, last_map_.height,
                                       config_.action_mask_map_resolution,
                                       fresh ? scan_xy_ : std::vector<float>{});
    } catch (const std::invalid_argument& error) {
      warn(std::string("no action mask: ") + error.what());
      return {};
    }
    return masker_.allowed(std::abs(last_linear_));
  }

  static double now() { return ros::Time::now().toSec(); }

  // Throttled per kind of reason (the text before its first number), so that a new reason is
  // always heard while a repeating one is said once per warn_period.
  void warn(const std::string& reason) {
    std::string kind = reason;
    const auto digit = std::find_if(kind.begin(), kind.end(),
                                    [](unsigned char c) { return std::isdigit(c) != 0; });
    kind.erase(digit, kind.end());
    const ros::WallTime wall = ros::WallTime::now();
    const auto last = last_warning_.find(kind);
    if (last != last_warning_.end() && (wall - last->second).toSec() < config_.warn_period) return;
    last_warning_[kind] = wall;
    ROS_WARN("policy_node: %s", reason.c_str());
  }

  ros_conversions::PolicyNodeConfig config_;
  policy::Policy policy_;
  policy::PolicyController controller_;
  ros::Publisher cmd_vel_;
  ros::Publisher decision_;
  ros::Subscriber map_sub_;
  ros::Subscriber depth_sub_;
  ros::Subscriber cloud_sub_;
  ros::Timer watchdog_;
  exploration::SafetyFilter safety_;
  bool masked_ = false;
  exploration::ActionMasker masker_;
  policy::Frame last_map_;
  std::vector<float> scan_xy_;
  double last_linear_ = 0.0;
  common::LidarScan scan_;
  ros::Time last_scan_;
  std::size_t refused_depth_ = 0;
  std::size_t refused_maps_ = 0;
  std::size_t refused_scans_ = 0;
  std::map<std::string, ros::WallTime> last_warning_;
  common::InputWatch watch_;
  ros::WallTimer watch_timer_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "policy_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::PolicyNode> node;
  try {
    const auto config = lidar_active_slam::ros_conversions::loadPolicyNodeConfig(
        lidar_active_slam::ros_conversions::RosParamReader(private_nh));
    node = std::make_unique<lidar_active_slam::PolicyNode>(nh, config);
  } catch (const std::exception& error) {
    ROS_FATAL("policy_node: refusing to start: %s", error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
