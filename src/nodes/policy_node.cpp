// policy_node: depth images and local maps in, /cmd_vel and the D3QN decision out (paper Fig. 2).
// A guided card (inputs.map.guide: frontier_path and/or inputs.depth.guide: frontier_bearing)
// also takes frontier_node's plan and the odometry, and draws the plan into every local map
// and/or its bearing from the LiDAR into every depth image's top row before it goes to the policy.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/PolicyDecision.h"
#include "lidar_active_slam/common/input_watch.hpp"
#include "lidar_active_slam/exploration/action_mask.hpp"
#include "lidar_active_slam/exploration/people_guard.hpp"
#include "lidar_active_slam/exploration/safety_filter.hpp"
#include "lidar_active_slam/exploration/stall_watch.hpp"
#include "lidar_active_slam/policy/policy_controller.hpp"
#include "lidar_active_slam/ros/guide_conversion.hpp"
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
        map_guided_(policy_.card().map_input.guide == "frontier_path"),
        depth_guided_(policy_.card().depth_input.guide == "frontier_bearing"),
        guided_(map_guided_ || depth_guided_),
        watch_(config.input_silence_warning, 10.0 * config.input_silence_warning),
        stall_fallback_(guided_ && config.stall_fallback),
        stall_(stallConfig(config, stall_fallback_)),
        people_guard_(guided_ && config.people_guard),
        people_(exploration::FrontierExplorerConfig{}) {
    masker_.relaxWhenTrapped(policy_.card().anti_stall);
    cmd_vel_ = nh.advertise<geometry_msgs::Twist>(config_.cmd_vel_topic, 5);
    decision_ = nh.advertise<lidar_active_slam::PolicyDecision>(config_.decision_topic, 5);
    map_sub_ = nh.subscribe(config_.map_topic, 2, &PolicyNode::onMap, this);
    depth_sub_ = nh.subscribe(config_.depth_topic, 2, &PolicyNode::onDepth, this);
    if (config_.safety.enabled || masked_ || people_guard_) {
      cloud_sub_ = nh.subscribe(config_.cloud_topic, 2, &PolicyNode::onCloud, this);
    }
    if (guided_) {
      guide_sub_ = nh.subscribe(config_.guide_topic, 2, &PolicyNode::onGuide, this);
      odom_sub_ = nh.subscribe(config_.odometry_topic, 20, &PolicyNode::onOdometry, this);
    }
    if (stall_fallback_) {
      advice_sub_ = nh.subscribe(config_.advice_topic, 5, &PolicyNode::onAdvice, this);
    }
    const double start = ros::WallTime::now().toSec();
    watch_.watch(config_.depth_topic, "sensor_msgs/Image 32FC1 depth images (depth_image_node)",
                 start);
    watch_.watch(config_.map_topic, "sensor_msgs/Image 32FC1 local maps (occupancy_node)", start);
    if (config_.safety.enabled) {
      watch_.watch(config_.cloud_topic, "sensor_msgs/PointCloud2 scans for the safety filter",
                   start);
    }
    if (guided_) {
      watch_.watch(config_.guide_topic, "nav_msgs/Path plans (frontier_node with drive: false)",
                   start);
      watch_.watch(config_.odometry_topic, "nav_msgs/Odometry in the plan's frame", start);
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
    if (guided_) {
      const std::string into =
          std::string(map_guided_ ? "every local map" : "") +
          (map_guided_ && depth_guided_ ? " and " : "") +
          (depth_guided_ ? "every depth image's top row (its bearing from the LiDAR)" : "");
      ROS_INFO("policy_node: guided card: the plan on %s drawn around the pose on %s into %s",
               config_.guide_topic.c_str(), config_.odometry_topic.c_str(), into.c_str());
    }
    if (people_guard_) {
      ROS_INFO(
          "policy_node: people guard on: slower near walking people tracked in %s, and a step out "
          "of their way",
          config_.cloud_topic.c_str());
    }
    if (stall_fallback_) {
      ROS_INFO(
          "policy_node: stall fallback on: frontier_node's command on %s drives for %.1f s when "
          "the pose has not moved %.2f m in %.1f s",
          config_.advice_topic.c_str(), config_.stall_takeover, config_.stall_distance,
          config_.stall_window);
    }
  }

 private:
  void onMap(const sensor_msgs::Image::ConstPtr& msg) {
    watch_.arrived(config_.map_topic, ros::WallTime::now().toSec());
    std::string why;
    try {
      policy::Frame frame = ros_conversions::frameFromImageMsg(*msg);
      if (map_guided_) drawGuide(&frame);
      why = controller_.onLocalMap(frame, now());
      if (why.empty() && (masked_ || people_guard_)) last_map_ = std::move(frame);
    } catch (const std::invalid_argument& error) {
      why = error.what();
    }
    if (!why.empty()) {
      ++refused_maps_;
      warn("local map refused (" + std::to_string(refused_maps_) + " so far): " + why);
    }
  }

  static exploration::StallFallbackConfig stallConfig(const ros_conversions::PolicyNodeConfig& c,
                                                      bool enabled) {
    exploration::StallFallbackConfig stall;
    stall.enabled = enabled;
    stall.window = c.stall_window;
    stall.distance = c.stall_distance;
    stall.takeover = c.stall_takeover;
    return stall;
  }

  void onAdvice(const geometry_msgs::TwistStamped::ConstPtr& msg) {
    if (!std::isfinite(msg->twist.linear.x) || !std::isfinite(msg->twist.angular.z)) {
      warn("advice refused (" + std::to_string(++refused_advice_) + " so far) on " +
           config_.advice_topic + ": not a number");
      return;
    }
    advice_ = msg;
    advice_time_ = now();
  }

  // The stall fallback on a decision the policy would drive from `pose`: while the odometry
  // shows no progress for stall_window s, frontier_node's latest command drives for
  // stall_takeover s instead.
  void fallBackWhenStalled(const exploration::Pose2D& pose, policy::DriveCommand* command) {
    if (!stall_fallback_ || command->stop) return;
    const double time = now();
    if (!stall_.update(time, pose.x, pose.y)) {
      took_over_ = false;
      return;
    }
    if (!advice_ || time < advice_time_ || time - advice_time_ > config_.max_advice_age) {
      warn("stalled, but no fresh advice on " + config_.advice_topic + ": the policy drives on");
      return;
    }
    if (!took_over_) {
      ROS_INFO("policy_node: stalled (%.2f m in %.1f s): frontier_node's command drives for %.1f s",
               config_.stall_distance, config_.stall_window, config_.stall_takeover);
    }
    took_over_ = true;
    command->linear = advice_->twist.linear.x;
    command->angular = advice_->twist.angular.z;
  }

  // The latest odometry pose when fresh (max_guide_pose_age), for the stall fallback and the
  // people guard.
  bool freshPose(exploration::Pose2D* pose) {
    if (!odometry_) return false;
    const double time = now();
    if (time < odometry_time_ || time - odometry_time_ > config_.max_guide_pose_age) return false;
    return ros_conversions::poseFromOdometry(*odometry_, pose).empty();
  }

  // Whether the latest scan is at most max_scan_age old (and not from before a time jump).
  bool scanFresh() const {
    const ros::Time time = ros::Time::now();
    return !last_scan_.isZero() && time >= last_scan_ &&
           (time - last_scan_).toSec() <= config_.max_scan_age;
  }

  // The people guard's tracker on every scan, with the latest local map's occupied cells.
  void trackPeople() {
    exploration::Pose2D pose;
    if (!people_guard_ || !freshPose(&pose)) return;
    const exploration::SafetyFilterConfig& f = config_.mask.filter;
    const exploration::FrontierExplorerConfig& explorer = people_.config();
    const std::vector<exploration::Point2> obstacles = exploration::scanObstacles(
        scan_.points, f.sensor_offset_x, f.sensor_offset_y, f.sensor_offset_z, explorer);
    std::vector<exploration::Point2> cells;
    if (!last_map_.values.empty()) {
      try {
        cells = exploration::localMapObstacles(last_map_.values, last_map_.height,
                                               config_.action_mask_map_resolution,
                                               explorer.obstacle_range);
      } catch (const std::invalid_argument& error) {
        warn(std::string("people guard without the map: ") + error.what());
      }
    }
    people_.update(now(), pose, obstacles, cells, config_.action_mask_map_resolution);
  }

  // The people guard on a decision the robot would drive from `pose`: slower near walking
  // people, a step out of their way when one would come too near.
  void guardAgainstPeople(const exploration::Pose2D& pose, policy::DriveCommand* command) {
    if (!people_guard_ || command->stop) return;
    if (!scanFresh()) {
      // No recent scan, no people known: the tracks of the last one are forgotten, not kept.
      people_.reset();
      return;
    }
    // With the safety filter on, the way out is one it keeps (at least
    // action_mask_safety_min_scale of it, as for the mask): before, the filter stopped a dodge
    // towards a wall 0.23 m off and the person walked into the standing robot (env-4, the full
    // stack, 2 runs of 3 on 2026-12-18).
    exploration::CommandCheck kept;
    if (config_.safety.enabled) {
      kept = [this](double linear, double angular) {
        return safety_.keepsAtLeast(linear, angular, config_.action_mask_safety_min_scale);
      };
    }
    const exploration::DodgeCommand d =
        people_.guard(command->linear, command->angular, pose, kept);
    if (d.dodged) {
      warn("people guard: stepping out of a walking person's way (" + std::to_string(++dodges_) +
           " decisions so far)");
    }
    command->linear = d.linear;
    command->angular = d.angular;
  }

  void onGuide(const nav_msgs::Path::ConstPtr& msg) {
    watch_.arrived(config_.guide_topic, ros::WallTime::now().toSec());
    const double time = now();
    forgetGuideIfTimeWentBack(time);
    std::vector<exploration::Point2> points;
    std::string why = ros_conversions::pointsFromPath(*msg, &points);
    const double stamp = stampOf(msg->header.stamp);
    if (why.empty() && path_ && stamp < path_stamp_ - 1e-6) {
      why = "stamped " + std::to_string(path_stamp_ - stamp) + " s before the previous one";
    }
    if (!why.empty()) {
      warn("path refused (" + std::to_string(++refused_paths_) + " so far) on " +
           config_.guide_topic + ": " + why);
      return;
    }
    path_ = msg;
    path_time_ = time;
    path_stamp_ = stamp;
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    watch_.arrived(config_.odometry_topic, ros::WallTime::now().toSec());
    const double time = now();
    forgetGuideIfTimeWentBack(time);
    exploration::Pose2D pose;
    std::string why = ros_conversions::poseFromOdometry(*msg, &pose);
    const double stamp = stampOf(msg->header.stamp);
    if (why.empty() && odometry_ && stamp < odometry_stamp_ - 1e-6) {
      why = "stamped " + std::to_string(odometry_stamp_ - stamp) + " s before the previous one";
    }
    if (!why.empty()) {
      warn("odometry refused (" + std::to_string(++refused_odometry_) + " so far) on " +
           config_.odometry_topic + ": " + why);
      return;
    }
    odometry_ = msg;
    odometry_time_ = time;
    odometry_stamp_ = stamp;
  }

  // The node's clock before the latest guide input's arrival (a simulator reset, a bag loop):
  // the plan and the pose belong to another timeline.
  void forgetGuideIfTimeWentBack(double time) {
    if ((path_ && time < path_time_) || (odometry_ && time < odometry_time_)) {
      warn("time went backwards: the guide's plan and pose were forgotten");
      path_.reset();
      odometry_.reset();
      people_.reset();
    }
  }

  // The latest plan and pose in guide_, when both are fresh and agree; otherwise the frame goes
  // to the policy as it is, and the node says why.
  bool currentGuide() {
    const double time = now();
    forgetGuideIfTimeWentBack(time);
    ros_conversions::GuideFreshness freshness;
    freshness.plan_topic = config_.guide_topic;
    freshness.pose_topic = config_.odometry_topic;
    freshness.plan_age = path_ ? std::max(0.0, time - path_time_) : -1.0;
    freshness.pose_age = odometry_ ? std::max(0.0, time - odometry_time_) : -1.0;
    freshness.max_plan_age = config_.max_guide_age;
    freshness.max_pose_age = config_.max_guide_pose_age;
    const std::string missing = ros_conversions::staleGuide(freshness);
    if (!missing.empty()) {
      warn("no guide drawn: " + missing);
      return false;
    }
    // The map and the depth image of one scan share a plan and a pose: converted once a pair.
    if (path_ != converted_path_ || odometry_ != converted_odometry_) {
      guide_error_ = ros_conversions::guideFromMessages(*path_, *odometry_, &guide_);
      converted_path_ = path_;
      converted_odometry_ = odometry_;
    }
    if (!guide_error_.empty()) {
      warn("guide refused (" + std::to_string(++refused_guides_) + " so far): " + guide_error_);
      return false;
    }
    return true;
  }

  // The latest plan drawn around the latest pose into a local map.
  void drawGuide(policy::Frame* frame) {
    if (!currentGuide()) return;
    const std::string why = ros_conversions::drawGuide(guide_, config_.action_mask_map_resolution,
                                                       policy_.card().map_input.height, frame);
    if (!why.empty()) warn("no guide drawn: " + why);
  }

  // The latest plan's bearing from the LiDAR (the pose plus the mount offset) into a depth
  // image's top row, at -divide_by of the card's depth normalisation.
  void drawBearing(policy::Frame* frame) {
    if (!currentGuide()) return;
    const exploration::SafetyFilterConfig& f = config_.mask.filter;
    const std::string why = ros_conversions::drawGuideBearing(
        guide_, f.sensor_offset_x, f.sensor_offset_y,
        static_cast<float>(-policy_.card().depth_input.normalisation.divide_by), frame);
    if (!why.empty()) warn("no guide drawn: " + why);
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
    trackPeople();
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
      policy::Frame frame = ros_conversions::frameFromImageMsg(*msg);
      if (depth_guided_) drawBearing(&frame);
      command = controller_.onDepthImage(frame, now(), actionMask());
      // The layers beyond the paper act from a fresh pose only (one conversion a decision).
      exploration::Pose2D pose;
      if ((stall_fallback_ || people_guard_) && freshPose(&pose)) {
        fallBackWhenStalled(pose, &command);
        guardAgainstPeople(pose, &command);
      }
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
  // as the node has no odometry. With the safety filter on (action_mask_follows_safety), the
  // actions it would stop or slow below action_mask_safety_min_scale are left out as well, so the
  // policy chooses among commands that will be driven.
  std::vector<std::uint8_t> actionMask() {
    const bool fresh = scanFresh();
    std::vector<std::uint8_t> allowed;
    if (masked_ && !last_map_.values.empty()) {
      try {
        masker_.setObstaclesFromLocalMap(last_map_.values, last_map_.height,
                                         config_.action_mask_map_resolution,
                                         fresh ? scan_xy_ : std::vector<float>{});
        allowed = masker_.allowed(std::abs(last_linear_));
      } catch (const std::invalid_argument& error) {
        warn(std::string("no action mask: ") + error.what());
      }
    }
    if (!config_.safety.enabled || !config_.action_mask_follows_safety || !fresh) return allowed;
    const auto& card = policy_.card();
    if (allowed.empty())
      allowed.assign(card.linear_actions.size() * card.angular_actions.size(), 1);
    exploration::maskWhatTheFilterLimits(safety_, card.linear_actions, card.angular_actions,
                                         config_.action_mask_safety_min_scale, &allowed);
    return allowed;
  }

  static double now() { return ros::Time::now().toSec(); }
  static double stampOf(const ros::Time& stamp) { return stamp.isZero() ? now() : stamp.toSec(); }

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
  bool map_guided_ = false;    // inputs.map.guide: frontier_path
  bool depth_guided_ = false;  // inputs.depth.guide: frontier_bearing
  bool guided_ = false;        // either: the plan and odometry are subscribed
  ros::Subscriber guide_sub_;
  ros::Subscriber odom_sub_;
  nav_msgs::Path::ConstPtr path_;  // the latest accepted plan, its arrival (node clock) and stamp
  double path_time_ = 0.0;
  double path_stamp_ = 0.0;
  nav_msgs::Odometry::ConstPtr odometry_;
  double odometry_time_ = 0.0;
  double odometry_stamp_ = 0.0;
  ros_conversions::GuideInput guide_;  // converted from these two messages, or guide_error_
  nav_msgs::Path::ConstPtr converted_path_;
  nav_msgs::Odometry::ConstPtr converted_odometry_;
  std::string guide_error_;
  std::size_t refused_paths_ = 0;
  std::size_t refused_odometry_ = 0;
  std::size_t refused_guides_ = 0;
  std::map<std::string, ros::WallTime> last_warning_;
  common::InputWatch watch_;
  bool stall_fallback_ = false;
  exploration::StallWatch stall_;
  geometry_msgs::TwistStamped::ConstPtr advice_;
  double advice_time_ = -1.0;
  std::size_t refused_advice_ = 0;
  bool took_over_ = false;
  ros::Subscriber advice_sub_;
  bool people_guard_ = false;
  exploration::PeopleGuard people_;
  std::size_t dodges_ = 0;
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
