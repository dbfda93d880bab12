#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/types.hpp"

namespace lidar_active_slam::sim {

/// How the evaluation drive moves: through free space, at most this fast.
struct DriveRouteConfig {
  double cell = 0.2;                  ///< m, planning grid
  double clearance = 0.8;             ///< m from the body centre to anything in the obstacle band
  double max_speed = 1.8;             ///< m/s (the largest linear action)
  double max_turn_rate = M_PI / 3.0;  ///< rad/s (the largest angular action)
  double lookahead = 1.0;             ///< m, pure pursuit
  double min_goal_distance = 15.0;    ///< m between consecutive random waypoints
};

/// A tour of random reachable waypoints: breadth-first paths on a grid of the cells with enough
/// clearance, followed by pure pursuit with the speed limited so that turns stay within the rate.
class DriveRoute {
 public:
  DriveRoute(const GroundTruthMap& map, const Pose2& start, const DriveRouteConfig& config,
             std::uint64_t seed);

  /// The command for the robot at pose (plans the next leg when the waypoint is reached).
  Twist2 command(const Pose2& pose);
  /// Gives up the current leg (the robot is stuck): the next command plans a new one.
  void abandonLeg() { path_.clear(); }
  std::size_t reachableCells() const { return reachable_.size(); }
  std::size_t legs() const { return legs_; }

 private:
  int index(int x, int y) const { return y * width_ + x; }
  bool cellOf(double x, double y, int* cx, int* cy) const;
  Eigen::Vector2d centre(int i) const;
  bool plan(const Pose2& pose);

  DriveRouteConfig config_;
  int width_ = 0;
  int height_ = 0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<char> free_;
  std::vector<int> reachable_;
  std::vector<Eigen::Vector2d> path_;
  std::size_t progress_ = 0;
  std::size_t legs_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace lidar_active_slam::sim
