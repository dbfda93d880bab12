// policy_node: depth images and local maps in, /cmd_vel and the D3QN decision out (paper Fig. 2).
#include <algorithm>
#include <cctype>
#include <exception>
#include <map>
#include <memory>
#include <string>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "lidar_active_slam/PolicyDecision.h"
#include "lidar_active_slam/policy/policy_controller.hpp"
#include "lidar_active_slam/ros/policy_params.hpp"

namespace lidar_active_slam {

/// Converts the inputs for the PolicyController, publishes what it commands and says why when it
/// stops the robot.
class PolicyNode {
 public:
  PolicyNode(ros::NodeHandle& nh, const ros_conversions::PolicyNodeConfig& config)
      : config_(config), policy_(config.policy), controller_(&policy_, config.max_input_age) {
    cmd_vel_ = nh.advertise<geometry_msgs::Twist>(config_.cmd_vel_topic, 5);
    decision_ = nh.advertise<lidar_active_slam::PolicyDecision>(config_.decision_topic, 5);
    map_sub_ = nh.subscribe(config_.map_topic, 2, &PolicyNode::onMap, this);
    depth_sub_ = nh.subscribe(config_.depth_topic, 2, &PolicyNode::onDepth, this);
    watchdog_ =
        nh.createTimer(ros::Duration(1.0 / config_.watchdog_rate), &PolicyNode::onTimer, this);
    ROS_INFO("policy_node: model '%s' (%zu weights, %s linear layers), beta %.3f, %s acting",
             policy_.card().name.c_str(), policy_.network().parameterCount(),
             config_.policy.linear_precision.c_str(), config_.policy.beta,
             config_.policy.noisy ? "noisy" : "mean-weight");
  }

 private:
  void onMap(const sensor_msgs::Image::ConstPtr& msg) {
    std::string why;
    try {
      why = controller_.onLocalMap(ros_conversions::frameFromImageMsg(*msg), now());
    } catch (const std::invalid_argument& error) {
      why = error.what();
    }
    if (!why.empty()) warn("local map refused: " + why);
  }

  void onDepth(const sensor_msgs::Image::ConstPtr& msg) {
    policy::DriveCommand command;
    try {
      command = controller_.onDepthImage(ros_conversions::frameFromImageMsg(*msg), now());
    } catch (const std::invalid_argument& error) {
      command.publish = true;
      command.stop_reason = std::string("depth image refused: ") + error.what();
    }
    send(command, msg->header);
  }

  void onTimer(const ros::TimerEvent&) {
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    send(controller_.onTimer(now()), header);
  }

  void send(const policy::DriveCommand& command, const std_msgs::Header& header) {
    if (!command.publish) return;
    geometry_msgs::Twist twist;  // zero unless the policy decided
    if (!command.stop) {
      twist.linear.x = command.linear;
      twist.angular.z = command.angular;
    } else {
      warn("zero velocity: " + command.stop_reason);
    }
    cmd_vel_.publish(twist);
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
    out.linear_velocity = twist.linear.x;
    out.angular_velocity = twist.angular.z;
    out.kept_previous_turn = d.kept_previous_turn;
    out.inference_time_ms = d.inference_ms;
    decision_.publish(out);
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
  ros::Timer watchdog_;
  std::map<std::string, ros::WallTime> last_warning_;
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
