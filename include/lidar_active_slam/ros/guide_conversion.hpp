#pragma once

#include <string>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>

#include "lidar_active_slam/exploration/planning_grid.hpp"
#include "lidar_active_slam/policy/observation_stack.hpp"

namespace lidar_active_slam::ros_conversions {

/// The guide of a card with `inputs.map.guide: frontier_path` or `inputs.depth.guide:
/// frontier_bearing` as policy_node receives it: the
/// explorer's path (frontier_node's ~plan) and the robot's pose, in one frame.
struct GuideInput {
  std::vector<exploration::Point2> path;  ///< empty: no plan (the explorer is done), nothing drawn
  exploration::Pose2D pose;
};

/// How old the guide's inputs are when a frame is to be drawn (the node's clock): the plan must
/// be at most max_plan_age (max_guide_age) s old, the pose max_pose_age (max_guide_pose_age).
struct GuideFreshness {
  std::string plan_topic;
  std::string pose_topic;
  double plan_age = -1.0;  ///< s; < 0: no plan received yet
  double pose_age = -1.0;  ///< s; < 0: no odometry received yet
  double max_plan_age = 2.0;
  double max_pose_age = 0.5;
};

/// "" when the plan and the pose are both there and fresh, or why no guide can be drawn (the
/// frame goes to the policy without it).
std::string staleGuide(const GuideFreshness& freshness);

/// The planar pose (x, y, yaw) of an odometry message; "" or why it is refused (a non-finite
/// position or orientation, an orientation that is no rotation).
std::string poseFromOdometry(const nav_msgs::Odometry& msg, exploration::Pose2D* pose);

/// The points of a path, in its header's frame; "" or why it is refused (a non-finite point).
std::string pointsFromPath(const nav_msgs::Path& msg, std::vector<exploration::Point2>* points);

/// The path and the pose together; "" or why they are refused: either refused alone, or a
/// non-empty path in another frame than the odometry's (header.frame_id; no transform is
/// looked up). An empty path is valid in any frame.
std::string guideFromMessages(const nav_msgs::Path& path, const nav_msgs::Odometry& odometry,
                              GuideInput* out);

/// Draws the guide into a local-map frame (square, heading-up, robot-centred, `resolution` m per
/// cell: mapping/local_map.hpp) with exploration::drawGuidePath, in blocks of frame height /
/// `input_height` cells (the card's map input height, so that the pooled input cells read -1).
/// "" or why nothing was drawn (a frame that is not square or not a whole multiple of the input).
std::string drawGuide(const GuideInput& guide, double resolution, int input_height,
                      policy::Frame* frame);

/// Draws the guide of a card with `inputs.depth.guide: frontier_bearing` into a depth frame's top
/// row with exploration::drawGuideBearing, as seen from the sensor: the guide's (robot) pose plus
/// the LiDAR's mount offset (`sensor_offset_x`, `sensor_offset_y` m in base_link, axes aligned)
/// rotated by the yaw. `value` is the card's -normalisation.divide_by. An empty path draws
/// nothing. "" or why nothing was drawn (a frame without rows, or whose size is not height x
/// width).
std::string drawGuideBearing(const GuideInput& guide, double sensor_offset_x,
                             double sensor_offset_y, float value, policy::Frame* frame);

}  // namespace lidar_active_slam::ros_conversions
