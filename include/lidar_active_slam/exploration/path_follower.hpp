#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "lidar_active_slam/exploration/planning_grid.hpp"

namespace lidar_active_slam::exploration {

/// Distance of a point (body frame) to a centred rectangle of half sizes hx, hy; 0 inside (the
/// follower's and the person tracker's footprint clearance).
inline double outlineDistance(double x, double y, double hx, double hy) {
  const double dx = std::max(std::fabs(x) - hx, 0.0);
  const double dy = std::max(std::fabs(y) - hy, 0.0);
  return std::sqrt(dx * dx + dy * dy);
}

/// Pure pursuit within the policy's velocity limits, with a swept-footprint check of every
/// command against the latest scan and the mapped obstacles near the robot.
struct FollowerConfig {
  double max_linear_speed = 1.8;            ///< m/s, the policy's largest linear action
  double max_angular_speed = 1.0471975512;  ///< rad/s, pi/3, the policy's largest turn
  double lookahead_distance = 1.0;          ///< m along the path
  double rotate_in_place_angle = 0.9;       ///< rad; larger heading errors turn on the spot
  double heading_gain = 1.5;                ///< rad/s per rad of heading error on the spot
  double goal_tolerance = 0.4;              ///< m from the path's end: arrived
  double slow_distance = 1.5;  ///< m of clearance ahead (in the band driving straight sweeps)
                               ///< below which the speed falls
  /// m of clearance elsewhere (beside, diagonally ahead, behind) below which the speed falls. A
  /// 1.4 m corridor leaves 0.41 m either side of the body: 0.5 drives it at 1.5 m/s, 1.5 at
  /// 0.49 m/s (env-3 then ends at rho 0.54 after 2000 s: 0 of 10 runs, 2026-12-18).
  double slow_distance_side = 0.5;
  /// The same while people are about (PathFollower::setAmongPeople): they step out of corners
  /// and doors, and a robot driving a corridor at 1.5 m/s meets them faster than it can dodge
  /// (env-4: 5 collisions with people in 30 runs at 0.5, none at 1.5, 2026-12-18).
  double slow_distance_side_people = 1.5;
  double side_band = 0.15;           ///< m beyond the body's half width that still counts as ahead
  double min_speed = 0.25;           ///< m/s floor of that slow-down
  double body_length = 0.612;        ///< m (Scout-mini)
  double body_width = 0.580;         ///< m
  double safety_margin = 0.04;       ///< m around the body in the swept check
  double deceleration = 1.5;         ///< m/s^2 assumed when braking (the drive does 2)
  double reaction_time = 0.3;        ///< s added to the braking time
  double path_check_distance = 3.0;  ///< m of path ahead checked against the scan
  double path_clearance = 0.25;      ///< m; a scan point this near the path blocks it
  /// m/s; returns the map does not explain may be a person walking towards the robot: the swept
  /// check keeps them this much further per second of its horizon.
  double person_speed = 0.7;
  /// Empty when usable, else "field = value: rule".
  std::string validate() const;
};

enum class FollowStatus { kFollowing, kArrived, kBlocked, kNoPath };

struct FollowCommand {
  double linear = 0.0;   ///< m/s
  double angular = 0.0;  ///< rad/s
  FollowStatus status = FollowStatus::kNoPath;
  std::string reason;  ///< for kBlocked
};

/// What the robot must not touch, in its own frame (x forward, y left): the latest scan's returns
/// in the body's height band, and occupied map cells (their centres; the surface may be half a
/// cell nearer, so they count half a cell nearer than they are).
struct Obstacles {
  std::vector<Point2> scan;
  /// The scan returns the map does not explain yet (a person, a newly seen obstacle): only these
  /// block the path ahead; the planner already keeps the path clear of what the map has.
  std::vector<Point2> unmapped;
  std::vector<Point2> map_cells;
  double cell_size = 0.2;  ///< m, of map_cells
};

class PathFollower {
 public:
  /// Throws std::invalid_argument when config.validate() complains.
  explicit PathFollower(const FollowerConfig& config);

  void setPath(const std::vector<Point2>& path);
  void clear();
  /// Whether people have been seen about lately: the side clearance then slows the robot from
  /// slow_distance_side_people instead of slow_distance_side.
  void setAmongPeople(bool among_people) { among_people_ = among_people; }
  bool amongPeople() const { return among_people_; }
  bool hasPath() const { return !path_.empty(); }
  const std::vector<Point2>& path() const { return path_; }

  /// The command for this scan.
  FollowCommand follow(const Pose2D& pose, const Obstacles& obstacles);

  /// Whether driving (linear, angular) until the robot could stop keeps the body clear (or, where
  /// it is already too near something, does not bring it nearer).
  /// With floor >= 0 the test is only that the body stays floor (m) clear: the creeping way out
  /// of a robot wedged within safety_margin of several things.
  bool safe(double linear, double angular, const Obstacles& obstacles, double floor = -1.0) const;
  /// The nearest obstacle's distance to the body outline now (m, 0 inside it).
  double clearance(const Obstacles& obstacles) const;
  /// The same split in two: obstacles straight ahead of the front (within the body's half width
  /// plus side_band; m from the front) and all others (m from the outline).
  struct Clearances {
    double ahead;
    double side;
  };
  Clearances clearances(const Obstacles& obstacles) const;
  /// The speed the clearances allow: max_linear_speed scaled by the tighter of ahead /
  /// slow_distance and side / slow_distance_side, at least min_speed.
  double clearanceSpeed(const Obstacles& obstacles) const;
  /// The largest fraction of (linear, angular) in {1, 1/2, 1/4} that is safe; 0 when none is.
  double safeFraction(double linear, double angular, const Obstacles& obstacles) const;

  const FollowerConfig& config() const { return config_; }

 private:
  FollowerConfig config_;
  std::vector<Point2> path_;
  std::size_t progress_ = 0;  ///< segment the robot is on
  double last_linear_ = 0.0;  ///< m/s of the last command (the lookahead grows with speed)
  /// +1 / -1 while the last command was the way out straight on / straight back, else 0: kept
  /// while it stays safe, so that a path square to the body does not flip it every scan.
  int straight_way_out_ = 0;
  bool among_people_ = false;
};

}  // namespace lidar_active_slam::exploration
