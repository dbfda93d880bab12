#pragma once

#include <cstdint>
#include <vector>

#include "lidar_active_slam/exploration/frontier_explorer.hpp"
#include "lidar_active_slam/exploration/moving_obstacles.hpp"
#include "lidar_active_slam/exploration/path_follower.hpp"

namespace lidar_active_slam::exploration {

/// The speed cap near people and the dodge (beyond the paper) for any command: capped at
/// avoidance.slow_speed while a moving obstacle is within slow_radius, replaced by dodgePeople's
/// way out when a person would come nearer than the clearance (`dodged`). The one rule the
/// frontier explorer applies to its own commands and the people guards apply to a policy's.
/// `allowed`: dodgePeople's (the dodge is chosen among the commands it passes).
DodgeCommand guardAgainst(double linear, double angular, const Pose2D& pose,
                          const std::vector<MovingObstacle>& people, const Obstacles& statics,
                          const PathFollower& follower, const PersonAvoidanceConfig& avoidance,
                          const CommandCheck& allowed = {});

/// The scan's obstacles without the points of moving tracks; `unmapped` flags (may be empty:
/// none) pick the ones that also go to Obstacles::unmapped.
Obstacles staticObstacles(const std::vector<Point2>& scan, const std::vector<std::uint8_t>& moving,
                          const std::vector<std::uint8_t>& unmapped,
                          const std::vector<Point2>& map_cells, double cell_size);

/// The occupied cells (>= 0.75) of a robot-centred, heading-up local map (mapping::LocalMap's
/// layout: row 0 ahead, column 0 to the left; `size` x `size` cells of `resolution` m) within
/// `range` m of the robot, as cell centres in the robot frame. Throws std::invalid_argument when
/// `cells` is not size x size or the resolution is not positive.
std::vector<Point2> localMapObstacles(const std::vector<float>& cells, int size, double resolution,
                                      double range);

/// policy_node's people layer (no grid there, only the local map): the frontier explorer's
/// tracker and guardAgainst on the scan and the robot-centred local map.
class PeopleGuard {
 public:
  /// The explorer's avoidance, follower (the body) and obstacle band and range. Throws
  /// std::invalid_argument when config.validate() complains.
  explicit PeopleGuard(const FrontierExplorerConfig& config);
  /// One scan: its obstacles in the robot frame (scanObstacles()), the pose in the odometry frame,
  /// and the occupied cells of the local map (robot frame, `cell_size` m): a scan point with an
  /// occupied cell within a cell of it is mapped.
  void update(double now, const Pose2D& pose, const std::vector<Point2>& scan,
              const std::vector<Point2>& map_cells, double cell_size);
  /// The command to drive instead of (linear, angular) from `pose` (guardAgainst on the last
  /// update); unchanged while avoidance is off or nobody moving is tracked. `allowed`: a way out
  /// must pass it as well (policy_node: the safety filter keeps it).
  DodgeCommand guard(double linear, double angular, const Pose2D& pose,
                     const CommandCheck& allowed = {}) const;
  void reset();
  const MovingObstacleTracker& tracker() const { return tracker_; }
  const FrontierExplorerConfig& config() const { return config_; }

 private:
  FrontierExplorerConfig config_;
  MovingObstacleTracker tracker_;
  PathFollower follower_;
  Obstacles statics_;
};

}  // namespace lidar_active_slam::exploration
