#pragma once

#include <string>
#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"

namespace lidar_active_slam::exploration {

/// The safety layer between any planner and the base (beyond the paper). Defaults: a Scout-mini
/// with the VLP-16 0.3 m above base_link. On by default on the robot; evaluations switch it off so
/// that the paper's numbers stay comparable.
struct SafetyFilterConfig {
  bool enabled = true;
  /// Footprint: a rectangle around base_link, metres to each side.
  double footprint_front = 0.305;
  double footprint_rear = 0.305;
  double footprint_left = 0.29;
  double footprint_right = 0.29;
  /// m around the footprint: an obstacle this close in the swept path stops the robot dead.
  double stop_margin = 0.15;
  double linear_deceleration = 1.0;   ///< m/s^2 the drive brakes at
  double angular_deceleration = 2.0;  ///< rad/s^2 the drive brakes a turn at
  double reaction_time = 0.15;        ///< s before braking starts (a decision period + latency)
  /// m/s an obstacle may close in while the robot stops (people walk at about 0.7 m/s).
  double obstacle_speed = 0.7;
  /// Scan points between these heights above the ground are obstacles (lower: ground, higher:
  /// overhangs the robot passes under).
  double min_obstacle_height = 0.1;
  double max_obstacle_height = 1.0;
  double base_link_height = 0.0;  ///< base_link above the ground under the wheels
  /// The sensor's origin in base_link (its axes parallel to base_link's).
  double sensor_offset_x = 0.0;
  double sensor_offset_y = 0.0;
  double sensor_offset_z = 0.3;
  double path_step = 0.02;  ///< m between checked poses along the swept path

  /// Empty when usable, otherwise a sentence naming the bad field and its value.
  std::string validate() const;
};

/// What the filter made of a command.
struct SafeCommand {
  double linear = 0.0;   ///< m/s
  double angular = 0.0;  ///< rad/s
  double scale = 1.0;    ///< the fraction of the command kept (the curvature is kept)
  /// Free travel along the commanded path before the margin touches an obstacle: metres of arc, or
  /// radians when turning on the spot; infinite when nothing is within the stopping distance.
  double free_travel = 0.0;
  bool limited = false;  ///< slowed or stopped
  bool stopped = false;  ///< stopped dead by an obstacle within the margin
  std::string reason;    ///< why it was limited, in words
};

/// Limits a commanded (v, w) so that, braking at the drive's deceleration after the reaction time,
/// the robot stops before the margin around its footprint reaches anything the latest scan shows in
/// its swept path. The path is the arc of the command's curvature; slowing keeps the curvature, so
/// the robot still goes where the planner meant, only slower.
class SafetyFilter {
 public:
  /// Throws std::invalid_argument when config.validate() fails.
  explicit SafetyFilter(const SafetyFilterConfig& config);

  /// Keeps the obstacle points of a scan in the sensor frame (NaN, ground, overhangs and the
  /// robot's own body are left out).
  void setScan(const common::LidarScan& scan);
  /// Obstacle points already in base_link (x, y), for callers with their own height filtering.
  void setObstacles(std::vector<float> xy);

  /// The command to send instead of (linear, angular). A disabled filter passes it unchanged.
  SafeCommand limit(double linear, double angular) const;

  /// Whether limit(linear, angular) would keep the command (not stopped, and at least `min_scale`
  /// of it, in [0, 1]): the same verdict, looking only as far along the path as that slower
  /// command needs to stop, so that a whole action table is checked in a fraction of the time
  /// (maskWhatTheFilterLimits, every decision of policy_node).
  bool keepsAtLeast(double linear, double angular, double min_scale) const;
  /// The farthest the filter looks along a path, m of arc: a command whose stopping distance is
  /// longer (about 6.9 m/s at the default 1 m/s^2 with people walking) is slowed to the speed that
  /// stops within it, so that a huge finite command costs a bounded path, never an unbounded one.
  static constexpr double kMaxPathHorizon = 30.0;

  /// Arc length (v != 0) or angle (v == 0) along the path of (linear, angular) before the margin
  /// touches an obstacle, looking no farther than `horizon`; infinity when it is free that far.
  /// The horizon is cut to kMaxPathHorizon along a path, and to a full turn plus a step when
  /// turning on the spot (the corners only retrace their circle beyond it).
  double freeTravel(double linear, double angular, double horizon) const;

  /// The fastest speed along a path with `free` metres (or radians) of room: the stopping distance
  /// reaction * v + v^2 / (2 decel), plus what an obstacle closes in meanwhile, fits into `free`.
  static double maxSpeed(double free, double deceleration, double reaction, double closing);

  const SafetyFilterConfig& config() const { return config_; }
  std::size_t obstacleCount() const { return xy_.size() / 2; }

 private:
  /// How deep (x, y) in base_link lies inside the footprint grown by `grow` (> 0: inside).
  double depthInside(double x, double y, double grow) const;

  SafetyFilterConfig config_;
  std::vector<float> xy_;  // obstacle points in base_link, x0 y0 x1 y1 ...
};

}  // namespace lidar_active_slam::exploration
