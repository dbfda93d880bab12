#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "lidar_active_slam/exploration/path_follower.hpp"
#include "lidar_active_slam/exploration/planning_grid.hpp"

namespace lidar_active_slam::exploration {

/// Tracking the small things that move (people) in the scan, and stepping out of their way.
struct PersonAvoidanceConfig {
  bool enabled = true;
  double cluster_gap = 0.35;   ///< m between neighbouring returns of one object
  double max_extent = 1.0;     ///< m; wider clusters are walls, not people
  double gate = 0.6;           ///< m a track may move between two scans
  double track_timeout = 0.6;  ///< s unseen before a track is dropped
  int confirm_scans = 3;       ///< associations before a track's velocity is trusted
  double moving_speed = 0.25;  ///< m/s above which a track is a moving obstacle
  /// m a track must have travelled to count as moving when the map explains most of its returns
  /// (a person walking the same line again, whose earlier passes the map has as obstacles).
  double moving_distance = 1.5;
  double person_radius = 0.35;      ///< m around a track's (visible surface) centre
  double horizon = 3.0;             ///< s of constant-velocity prediction
  double clearance = 0.5;           ///< m wanted between the body and a moving obstacle
  double velocity_smoothing = 0.4;  ///< weight of a new velocity measurement (0, 1]
  /// m/s the robot drives at most while a moving obstacle is within slow_radius (the dodge may
  /// still drive faster to get out of the way): people do not keep out of its way.
  double slow_speed = 0.5;
  double slow_radius = 4.0;  ///< m between the robot and a moving obstacle
  /// s after the last moving obstacle seen during which the follower drives as among people
  /// (FollowerConfig::slow_distance_side_people); 0: never.
  double people_memory = 120.0;
  /// Scans a moving track must have been seen before it starts people_memory: a static thing
  /// taken for moving for a scan or two (env-3, no people: a track confirmed at its third hit and
  /// dropped at its fourth) does not slow the robot for two minutes.
  int people_confirm_scans = 8;
  /// With the safety filter on (FrontierExplorer), a way out it would stop or slow below this
  /// fraction of itself is not taken (policy_node: its action_mask_safety_min_scale).
  double dodge_min_safety_scale = 0.5;
  /// Empty when usable, else "field = value: rule".
  std::string validate() const;
};

/// One tracked object in the map frame.
struct MovingObstacle {
  int id = 0;
  Point2 position;                 ///< centroid of its returns (m)
  Point2 velocity;                 ///< m/s
  double extent = 0.0;             ///< m, the cluster's largest distance from its centroid
  double unmapped_fraction = 0.0;  ///< of its points in the last scan
  /// In the last scan nothing nearer bordered it in angle: it is in front of what lies behind,
  /// not a piece of a farther surface seen past an occluder (whose visible part slides).
  bool foreground = false;
  Point2 first_position;  ///< where the track began
  int hits = 0;
  double last_seen = 0.0;
};

/// Nearest-neighbour tracking of the scan's small clusters (a person is one cluster of returns
/// narrower than max_extent) with smoothed finite-difference velocities.
class MovingObstacleTracker {
 public:
  /// Throws std::invalid_argument when config.validate() complains.
  explicit MovingObstacleTracker(const PersonAvoidanceConfig& config);

  /// One scan: `points` in the robot frame in angular order (scanObstacles()'s output), with
  /// `unmapped` flags (1: no occupied map cell explains the point). Clusters reaching beyond
  /// `range` (m from the robot) may be cut by it and are not tracked. A fast confirmed track
  /// counts as moving while at least a third of its points are unmapped (a wall's sliding end
  /// is mapped), once it has walked moving_distance, or while it is in the foreground and comes
  /// nearer the robot faster than moving_speed (a person walking their own mapped trail
  /// head-on: the map explains them and they would reach the robot before moving_distance).
  void update(double time, const Pose2D& pose, const std::vector<Point2>& points,
              const std::vector<std::uint8_t>& unmapped, double range);
  void reset();

  const std::vector<MovingObstacle>& tracks() const { return tracks_; }
  /// Confirmed tracks faster than moving_speed.
  std::vector<MovingObstacle> moving() const;
  /// Per point of the last update: whether it belongs to a moving track.
  const std::vector<std::uint8_t>& pointIsMoving() const { return point_moving_; }

 private:
  /// Confirmed, faster than moving_speed, and unexplained by the map or travelled far.
  bool isMoving(const MovingObstacle& track) const;

  PersonAvoidanceConfig config_;
  std::vector<MovingObstacle> tracks_;
  std::vector<std::uint8_t> point_moving_;
  double last_time_ = -1.0;
  Pose2D pose_;  ///< of the last update
  int next_id_ = 1;
};

/// The body outline driven at (linear, angular) from `pose` against the people walking on at
/// their velocities, over the horizon.
struct PredictedEncounter {
  double clearance = 0.0;  ///< m, the smallest distance (0 when they touch)
  double contact_time = std::numeric_limits<double>::infinity();  ///< s of the first touch
};
PredictedEncounter predictEncounter(double linear, double angular, const Pose2D& pose,
                                    const std::vector<MovingObstacle>& people,
                                    const PersonAvoidanceConfig& config,
                                    const FollowerConfig& body);
/// predictEncounter(...).clearance.
double predictedClearance(double linear, double angular, const Pose2D& pose,
                          const std::vector<MovingObstacle>& people,
                          const PersonAvoidanceConfig& config, const FollowerConfig& body);

/// What to drive instead of (linear, angular) when a moving obstacle would come nearer than the
/// clearance: of a fan of commands (forward, still, reverse, turning) that the follower's swept
/// check passes against the static obstacles, the one that keeps the people farthest (ties go to
/// the one nearest the wanted command); when every one of them would touch a person within the
/// horizon (a person walking head-on down a corridor), the one that touches latest, which backs
/// away and buys the person time to turn or pass. `dodged` says whether it differs from the
/// wanted one. `allowed`, when given, must pass a command too: the verdict of whatever stands
/// between the planner and the base (policy_node's safety filter, which would otherwise stop a
/// way out the follower's check passed and leave the robot standing in the person's way).
struct DodgeCommand {
  double linear = 0.0;
  double angular = 0.0;
  bool dodged = false;
  double clearance = 0.0;                                         ///< predicted (m)
  double contact_time = std::numeric_limits<double>::infinity();  ///< predicted (s)
};
using CommandCheck = std::function<bool(double linear, double angular)>;
DodgeCommand dodgePeople(double linear, double angular, const Pose2D& pose,
                         const std::vector<MovingObstacle>& people, const Obstacles& statics,
                         const PathFollower& follower, const PersonAvoidanceConfig& config,
                         const CommandCheck& allowed = {});

}  // namespace lidar_active_slam::exploration
