#include "lidar_active_slam/ros/guide_conversion.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "lidar_active_slam/exploration/frontier_guide.hpp"
#include "lidar_active_slam/mapping/local_map.hpp"
#include "lidar_active_slam/ros/yaw_quaternion.hpp"

namespace lidar_active_slam::ros_conversions {

namespace {

std::string seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f s", value);
  return text;
}

}  // namespace

std::string staleGuide(const GuideFreshness& f) {
  if (f.plan_age < 0.0) return "no plan received yet on " + f.plan_topic;
  if (!(f.plan_age <= f.max_plan_age)) {
    return "the plan on " + f.plan_topic + " is " + seconds(f.plan_age) + " old (max_guide_age " +
           seconds(f.max_plan_age) + ")";
  }
  if (f.pose_age < 0.0) return "no odometry received yet on " + f.pose_topic;
  if (!(f.pose_age <= f.max_pose_age)) {
    return "the odometry on " + f.pose_topic + " is " + seconds(f.pose_age) +
           " old (max_guide_pose_age " + seconds(f.max_pose_age) + ")";
  }
  return "";
}

std::string poseFromOdometry(const nav_msgs::Odometry& msg, exploration::Pose2D* pose) {
  const geometry_msgs::Point& p = msg.pose.pose.position;
  const geometry_msgs::Quaternion& q = msg.pose.pose.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    return "a non-finite position";
  }
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
    return "a non-finite orientation";
  }
  // A zero quaternion (an unset orientation) has no heading; any other is normalised by yawOf.
  if (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w < 1e-6) return "a zero orientation quaternion";
  *pose = exploration::Pose2D{p.x, p.y, yawOf(q)};
  return "";
}

std::string pointsFromPath(const nav_msgs::Path& msg, std::vector<exploration::Point2>* points) {
  points->clear();
  points->reserve(msg.poses.size());
  for (std::size_t i = 0; i < msg.poses.size(); ++i) {
    const geometry_msgs::Point& p = msg.poses[i].pose.position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      points->clear();
      return "point " + std::to_string(i) + " of " + std::to_string(msg.poses.size()) +
             " is not finite";
    }
    points->push_back(exploration::Point2{p.x, p.y});
  }
  return "";
}

std::string guideFromMessages(const nav_msgs::Path& path, const nav_msgs::Odometry& odometry,
                              GuideInput* out) {
  std::string why = poseFromOdometry(odometry, &out->pose);
  if (!why.empty()) return "odometry: " + why;
  why = pointsFromPath(path, &out->path);
  if (!why.empty()) return "path: " + why;
  if (!out->path.empty() && path.header.frame_id != odometry.header.frame_id) {
    out->path.clear();
    return "the path is in frame '" + path.header.frame_id + "', the odometry in '" +
           odometry.header.frame_id + "'";
  }
  return "";
}

std::string drawGuide(const GuideInput& guide, double resolution, int input_height,
                      policy::Frame* frame) {
  if (frame->values.size() != static_cast<std::size_t>(frame->height) * frame->width) {
    return "the local map holds " + std::to_string(frame->values.size()) + " values for " +
           std::to_string(frame->height) + " x " + std::to_string(frame->width);
  }
  if (frame->height != frame->width || input_height <= 0 || frame->height < input_height ||
      frame->height % input_height != 0) {
    return "a " + std::to_string(frame->height) + " x " + std::to_string(frame->width) +
           " local map is no square whole multiple of the card's " + std::to_string(input_height) +
           " rows";
  }
  if (guide.path.empty()) return "";
  mapping::LocalMap map;
  map.size = frame->height;
  map.resolution = resolution;
  map.cells = std::move(frame->values);
  exploration::drawGuidePath(guide.path, guide.pose, frame->height / input_height, &map);
  frame->values = std::move(map.cells);
  return "";
}

std::string drawGuideBearing(const GuideInput& guide, double sensor_offset_x,
                             double sensor_offset_y, float value, policy::Frame* frame) {
  if (frame->height <= 0 || frame->width <= 0 ||
      frame->values.size() != static_cast<std::size_t>(frame->height) * frame->width) {
    return "the depth image holds " + std::to_string(frame->values.size()) + " values for " +
           std::to_string(frame->height) + " x " + std::to_string(frame->width);
  }
  if (guide.path.empty()) return "";
  const double c = std::cos(guide.pose.yaw);
  const double s = std::sin(guide.pose.yaw);
  const exploration::Pose2D sensor{guide.pose.x + c * sensor_offset_x - s * sensor_offset_y,
                                   guide.pose.y + s * sensor_offset_x + c * sensor_offset_y,
                                   guide.pose.yaw};
  exploration::drawGuideBearing(guide.path, sensor, value, frame->width, frame->values.data());
  return "";
}

}  // namespace lidar_active_slam::ros_conversions
