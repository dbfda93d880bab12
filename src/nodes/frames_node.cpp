// frames_node: the fixed frames that join the simulator, the odometry and rviz into one tf tree,
//   map -> world  (identity: the simulator's world is the map),
//   map -> odom   (where the odometry started: fixed parameters, or the first ground-truth pose
//                  after start and after each /sim/episode_reset),
// and, standing in for the LiDAR-inertial odometry (pose_source ground_truth), the ground-truth
// pose relative to that start as odom -> base_link and as nav_msgs/Odometry in frame odom.
// The anchor is kept in the private parameter `anchor` ([x, y, z, yaw]), so that an instance
// restarted by roslaunch (respawn) keeps the odom frame where the first one put it.
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2/utils.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "lidar_active_slam/common/input_watch.hpp"
#include "lidar_active_slam/ros/respawn.hpp"

namespace lidar_active_slam {

/// Everything frames_node reads from its private parameters.
struct FramesNodeConfig {
  std::string map_frame = "map";
  std::string world_frame = "world";  ///< "" = no world frame (a robot without a simulator)
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  double odom_x = 0.0, odom_y = 0.0, odom_z = 0.0, odom_yaw = 0.0;  ///< map -> odom when fixed
  /// nav_msgs/Odometry in world_frame (the simulator's ground truth); when set, map -> odom is the
  /// first pose on it (after start and after each reset) instead of odom_x .. odom_yaw.
  std::string anchor_topic = "";
  std::string reset_topic = "/sim/episode_reset";
  /// When set, the anchored ground truth is republished here in odom_frame and as odom -> base.
  std::string relay_topic = "";
  /// nav_msgs/Path of the ground truth in world_frame for rviz (a pose every 0.1 m); "" = none.
  std::string path_topic = "/ground_truth/path";
  double input_silence_warning = 3.0;
};

class FramePublisher {
 public:
  FramePublisher(ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
                 const FramesNodeConfig& config)
      : config_(config),
        private_nh_(private_nh),
        watch_(config.input_silence_warning, 10.0 * config.input_silence_warning) {
    const bool restarted = ros_conversions::restartedByRoslaunch(private_nh_);
    if (!config_.world_frame.empty()) {
      statics_.push_back(stamped(tf2::Transform::getIdentity(), config_.world_frame));
    }
    if (config_.anchor_topic.empty()) {
      tf2::Quaternion q;
      q.setRPY(0.0, 0.0, config_.odom_yaw);
      statics_.push_back(
          stamped(tf2::Transform(q, tf2::Vector3(config_.odom_x, config_.odom_y, config_.odom_z)),
                  config_.odom_frame));
      anchored_ = true;
    } else {
      if (restarted) resumeAnchor();
      anchor_sub_ = nh.subscribe(config_.anchor_topic, 50, &FramePublisher::onTruth, this);
      reset_sub_ = nh.subscribe(config_.reset_topic, 2, &FramePublisher::onReset, this);
      watch_.watch(config_.anchor_topic,
                   "nav_msgs/Odometry of '" + config_.base_frame + "' in frame '" +
                       config_.world_frame + "' (sim_node's ground truth)",
                   ros::WallTime::now().toSec());
      if (!config_.relay_topic.empty()) {
        relay_pub_ = nh.advertise<nav_msgs::Odometry>(config_.relay_topic, 50);
      }
      if (!config_.path_topic.empty()) {
        path_pub_ = nh.advertise<nav_msgs::Path>(config_.path_topic, 1, true);
      }
    }
    publishStatics();
    watch_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      for (const std::string& line : watch_.due(ros::WallTime::now().toSec())) {
        ROS_WARN("frames_node: %s", line.c_str());
      }
    });
  }

 private:
  geometry_msgs::TransformStamped stamped(const tf2::Transform& t, const std::string& child) const {
    geometry_msgs::TransformStamped out;
    out.header.stamp = ros::Time::now();
    out.header.frame_id = config_.map_frame;
    out.child_frame_id = child;
    out.transform.translation.x = t.getOrigin().x();
    out.transform.translation.y = t.getOrigin().y();
    out.transform.translation.z = t.getOrigin().z();
    out.transform.rotation.x = t.getRotation().x();
    out.transform.rotation.y = t.getRotation().y();
    out.transform.rotation.z = t.getRotation().z();
    out.transform.rotation.w = t.getRotation().w();
    return out;
  }

  // map -> world, and map -> odom once it is known.
  void publishStatics() {
    std::vector<geometry_msgs::TransformStamped> all = statics_;
    if (!config_.anchor_topic.empty() && anchored_) {
      all.push_back(stamped(anchor_, config_.odom_frame));
    }
    statics_broadcaster_.sendTransform(all);
  }

  // The anchor the instance before this one had found (it died, and roslaunch restarted us): the
  // robot has moved since, so the next ground-truth pose would put odom in the wrong place.
  void resumeAnchor() {
    std::vector<double> saved;
    if (!private_nh_.getParam("anchor", saved) || saved.size() != 4 ||
        !std::all_of(saved.begin(), saved.end(), [](double v) { return std::isfinite(v); })) {
      ROS_WARN("frames_node: restarted by roslaunch without a usable ~anchor: anchoring anew");
      return;
    }
    tf2::Quaternion yaw_only;
    yaw_only.setRPY(0.0, 0.0, saved[3]);
    anchor_ = tf2::Transform(yaw_only, tf2::Vector3(saved[0], saved[1], saved[2]));
    anchored_ = true;
    ROS_WARN("frames_node: restarted by roslaunch: %s -> %s kept at (%.2f, %.2f, %.2f), yaw %.3f",
             config_.map_frame.c_str(), config_.odom_frame.c_str(), saved[0], saved[1], saved[2],
             saved[3]);
  }

  static bool toTransform(const geometry_msgs::Pose& pose, tf2::Transform* out) {
    const auto& q = pose.orientation;
    const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if (!std::isfinite(norm2) || std::fabs(norm2 - 1.0) > 1e-3 || !std::isfinite(pose.position.x) ||
        !std::isfinite(pose.position.y) || !std::isfinite(pose.position.z)) {
      return false;
    }
    out->setOrigin(tf2::Vector3(pose.position.x, pose.position.y, pose.position.z));
    out->setRotation(tf2::Quaternion(q.x, q.y, q.z, q.w).normalized());
    return true;
  }

  void onReset(const std_msgs::Header::ConstPtr& msg) {
    ROS_INFO("frames_node: episode %u starts; odom is anchored anew at the next pose", msg->seq);
    anchored_ = false;
    private_nh_.deleteParam("anchor");
    path_.poses.clear();
  }

  void extendPath(const nav_msgs::Odometry& msg) {
    if (config_.path_topic.empty()) return;
    const auto& p = msg.pose.pose.position;
    if (!path_.poses.empty()) {
      const auto& last = path_.poses.back().pose.position;
      if (std::hypot(p.x - last.x, p.y - last.y) < 0.1) return;
    }
    geometry_msgs::PoseStamped pose;
    pose.header = msg.header;
    pose.pose = msg.pose.pose;
    path_.header.frame_id = config_.world_frame;
    path_.header.stamp = msg.header.stamp;
    path_.poses.push_back(pose);
    const ros::WallTime now = ros::WallTime::now();
    if ((now - last_path_).toSec() >= 0.5) {
      path_pub_.publish(path_);
      last_path_ = now;
    }
  }

  void onTruth(const nav_msgs::Odometry::ConstPtr& msg) {
    watch_.arrived(config_.anchor_topic, ros::WallTime::now().toSec());
    tf2::Transform world_base;
    if (!toTransform(msg->pose.pose, &world_base)) {
      ROS_WARN_THROTTLE(5.0, "frames_node: ignoring a ground-truth pose that is not finite");
      return;
    }
    if (!anchored_) {
      // The odometry frame starts level where the robot stands: keep the start's heading only.
      tf2::Quaternion yaw_only;
      yaw_only.setRPY(0.0, 0.0, tf2::getYaw(world_base.getRotation()));
      anchor_ = tf2::Transform(yaw_only, world_base.getOrigin());
      anchored_ = true;
      publishStatics();
      private_nh_.setParam("anchor",
                           std::vector<double>{anchor_.getOrigin().x(), anchor_.getOrigin().y(),
                                               anchor_.getOrigin().z(), tf2::getYaw(yaw_only)});
      ROS_INFO("frames_node: %s -> %s at (%.2f, %.2f, %.2f), yaw %.3f", config_.map_frame.c_str(),
               config_.odom_frame.c_str(), anchor_.getOrigin().x(), anchor_.getOrigin().y(),
               anchor_.getOrigin().z(), tf2::getYaw(yaw_only));
    }
    extendPath(*msg);
    if (config_.relay_topic.empty()) return;
    const tf2::Transform odom_base = anchor_.inverse() * world_base;
    nav_msgs::Odometry relay = *msg;
    relay.header.frame_id = config_.odom_frame;
    relay.child_frame_id = config_.base_frame;
    relay.pose.pose.position.x = odom_base.getOrigin().x();
    relay.pose.pose.position.y = odom_base.getOrigin().y();
    relay.pose.pose.position.z = odom_base.getOrigin().z();
    relay.pose.pose.orientation.x = odom_base.getRotation().x();
    relay.pose.pose.orientation.y = odom_base.getRotation().y();
    relay.pose.pose.orientation.z = odom_base.getRotation().z();
    relay.pose.pose.orientation.w = odom_base.getRotation().w();
    relay_pub_.publish(relay);  // twist stays in the child frame, so it is unchanged
    geometry_msgs::TransformStamped tf;
    tf.header = relay.header;
    tf.child_frame_id = config_.base_frame;
    tf.transform.translation.x = relay.pose.pose.position.x;
    tf.transform.translation.y = relay.pose.pose.position.y;
    tf.transform.translation.z = relay.pose.pose.position.z;
    tf.transform.rotation = relay.pose.pose.orientation;
    if (tf.header.stamp != last_tf_stamp_) broadcaster_.sendTransform(tf);  // tf2 warns on repeats
    last_tf_stamp_ = tf.header.stamp;
  }

  FramesNodeConfig config_;
  ros::NodeHandle private_nh_;
  common::InputWatch watch_;
  std::vector<geometry_msgs::TransformStamped> statics_;
  tf2::Transform anchor_ = tf2::Transform::getIdentity();
  bool anchored_ = false;
  ros::Time last_tf_stamp_;
  tf2_ros::StaticTransformBroadcaster statics_broadcaster_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::Subscriber anchor_sub_;
  ros::Subscriber reset_sub_;
  ros::Publisher relay_pub_;
  ros::Publisher path_pub_;
  nav_msgs::Path path_;
  ros::WallTime last_path_;
  ros::WallTimer watch_timer_;
};

FramesNodeConfig loadFramesNodeConfig(const ros::NodeHandle& p) {
  FramesNodeConfig c;
  p.param("map_frame", c.map_frame, c.map_frame);
  p.param("world_frame", c.world_frame, c.world_frame);
  p.param("odom_frame", c.odom_frame, c.odom_frame);
  p.param("base_frame", c.base_frame, c.base_frame);
  p.param("odom_x", c.odom_x, c.odom_x);
  p.param("odom_y", c.odom_y, c.odom_y);
  p.param("odom_z", c.odom_z, c.odom_z);
  p.param("odom_yaw", c.odom_yaw, c.odom_yaw);
  p.param("anchor_topic", c.anchor_topic, c.anchor_topic);
  p.param("reset_topic", c.reset_topic, c.reset_topic);
  p.param("relay_topic", c.relay_topic, c.relay_topic);
  p.param("path_topic", c.path_topic, c.path_topic);
  p.param("input_silence_warning", c.input_silence_warning, c.input_silence_warning);
  for (const auto& [name, value] :
       {std::pair<const char*, const std::string&>{"map_frame", c.map_frame},
        {"odom_frame", c.odom_frame},
        {"base_frame", c.base_frame}}) {
    if (value.empty()) throw std::invalid_argument(std::string(name) + " is empty");
  }
  for (const auto& [name, value] : {std::pair<const char*, double>{"odom_x", c.odom_x},
                                    {"odom_y", c.odom_y},
                                    {"odom_z", c.odom_z},
                                    {"odom_yaw", c.odom_yaw}}) {
    if (!std::isfinite(value)) throw std::invalid_argument(std::string(name) + " is not finite");
  }
  if (!c.relay_topic.empty() && c.anchor_topic.empty()) {
    throw std::invalid_argument("relay_topic '" + c.relay_topic +
                                "' needs anchor_topic (the ground truth it relays)");
  }
  if (!c.anchor_topic.empty() && c.world_frame.empty()) {
    throw std::invalid_argument("anchor_topic needs world_frame (the ground truth's frame)");
  }
  return c;
}

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "frames_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::FramePublisher> node;
  try {
    node = std::make_unique<lidar_active_slam::FramePublisher>(
        nh, private_nh, lidar_active_slam::loadFramesNodeConfig(private_nh));
  } catch (const std::exception& error) {
    ROS_FATAL("frames_node: bad parameter: %s", error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
