#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/exploration/safety_filter.hpp"
#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::exploration {

/// The policy's safety action mask (beyond the paper): which actions of the card's grid are
/// allowed this decision. An action (v, w) is masked when the swept footprint (+ margin) along
/// its arc, over the distance the robot needs to stop after driving it for one decision period,
/// meets an occupied cell of the 0.4 m occupancy grid (which remembers what the 0.4 m blind zone
/// of the depth image hides) or a return of the latest scan. The swept path is SafetyFilter's
/// (issue 14); nothing here computes a second one.
struct ActionMaskConfig {
  /// The footprint, margin and braking the check uses: the Scout-mini of the simulator
  /// (2 m/s^2, 4 rad/s^2), one 0.1 s decision period before the next decision can brake, a
  /// 5 cm margin (the grid's cells add their own, see cell_samples), static obstacles.
  SafetyFilterConfig filter = [] {
    SafetyFilterConfig c;
    c.stop_margin = 0.05;
    c.linear_deceleration = 2.0;
    c.angular_deceleration = 4.0;
    c.reaction_time = 0.1;
    c.obstacle_speed = 0.0;
    return c;
  }();
  /// m (or rad when turning on the spot) checked at least, however slow the action.
  double min_lookahead = 0.1;
  /// m around the robot within which occupied grid cells count.
  double map_radius = 3.0;
  /// An occupied cell enters as n x n points spread over it (1: its centre only; 2: the centres
  /// of its four quarters, at most a quarter-cell diagonal from anything inside it).
  int cell_samples = 2;
  /// Scans whose obstacle returns count, the latest included, remembered in the world frame
  /// beside the grid: a thin table leg that rays past it erase from the grid, and that the blind
  /// zone hides once the robot is beside it, still masks the turn that would sweep into it.
  /// 10 = the last second; 1 = the latest scan only.
  int recent_scans = 10;
  /// m: remembered returns are merged on a grid this fine (fewer points to sweep).
  double memory_resolution = 0.05;
  /// m: the margin of the check when the robot is trapped (relaxWhenTrapped): standing, and no
  /// action that drives is allowed. 0: the bare footprint.
  double trapped_margin = 0.0;

  /// Empty when usable, otherwise a sentence naming the bad field and its value.
  std::string validate() const;
};

/// Computes the mask for a card's action tables (linear-major: allowed[i * angular + j]).
class ActionMasker {
 public:
  /// Throws std::invalid_argument for a bad config or empty tables.
  ActionMasker(const ActionMaskConfig& config, std::vector<double> linear_actions,
               std::vector<double> angular_actions);

  /// The obstacles of this decision: the occupied cells of `grid` within map_radius of the robot
  /// at (x, y, yaw) in the grid's frame, the remembered returns (rememberReturns) within
  /// map_radius, and `scan_xy` (points already in base_link, x0 y0 x1 ...,
  /// filtered to obstacle heights by the caller, those beyond map_radius left out; may be empty).
  void setObstacles(const mapping::OccupancyGrid2D& grid, double x, double y, double yaw,
                    const std::vector<float>& scan_xy);
  /// The same from a robot-centred, heading-up local map (occupancy_node's, mapping::LocalMap's
  /// layout: row 0 ahead, column 0 to the left; `size` x `size` cells of `resolution` m): its
  /// occupied cells (values >= 0.75) within map_radius, for policy_node, which has no grid.
  void setObstaclesFromLocalMap(const std::vector<float>& cells, int size, double resolution,
                                const std::vector<float>& scan_xy);
  /// Remembers one scan's obstacle returns, world frame (x0 y0 x1 y1 ..., the grid's frame), for
  /// the next setObstacles(grid, ...) calls; the oldest of recent_scans scans is forgotten.
  void rememberReturns(const std::vector<float>& world_xy);
  /// Forgets the remembered returns (a new episode).
  void forgetReturns();
  /// Obstacle points directly (base_link), for tests and callers without a grid.
  void setObstacles(std::vector<float> xy);

  /// The mask for the current obstacles with the robot driving `speed` m/s now (>= 0). Trapped
  /// (relaxWhenTrapped on, standing, no driving action allowed): every action checked again
  /// with trapped_margin instead of the filter's margin.
  std::vector<std::uint8_t> allowed(double speed) const;
  /// The trap rule of allowed() (the model card's anti_stall): a robot that drove into a slot
  /// narrower than its turning circle, where the margin masks every forward action and the turns
  /// on the spot beyond a few degrees, has no reverse action and no way out otherwise (measured,
  /// seed1d's weights on the compact_masked card: 4 of 10 held-out 22 m runs spent 781-1375 of
  /// their 1500 decisions so; the rule freed one of them). Off by default. Set it before the
  /// first setObstacles.
  void relaxWhenTrapped(bool on) { relax_when_trapped_ = on; }
  bool relaxesWhenTrapped() const { return relax_when_trapped_; }
  /// Whether (linear, angular) is free: the arc of the faster of `linear` and `speed` (the drive
  /// cannot slow down at once), over that speed's stopping distance, plus a turn on the spot
  /// swept over its stopping angle for linear 0.
  bool isFree(double linear, double angular, double speed) const;

  /// The action to take when everything is masked: the slowest linear action and the smallest
  /// turn (linear 0, angular 0 on a card with a stop action).
  int stopLinear() const { return stop_linear_; }
  int stopAngular() const { return stop_angular_; }
  std::size_t obstacleCount() const { return filter_.obstacleCount(); }
  const ActionMaskConfig& config() const { return config_; }

 private:
  ActionMaskConfig config_;
  SafetyFilter filter_;
  SafetyFilter bare_;  // the filter with trapped_margin
  bool relax_when_trapped_ = false;
  bool isFreeWith(const SafetyFilter& filter, double linear, double angular, double speed) const;
  std::vector<double> linear_;
  std::vector<double> angular_;
  int stop_linear_ = 0;
  int stop_angular_ = 0;
  /// Keeps the scan points within map_radius in points_.
  void takeScan(const std::vector<float>& scan_xy);
  /// Adds an occupied cell centred at (x, y) in base_link, `side` m wide, as cell_samples^2 points.
  void addCell(double x, double y, double side, double c, double s);

  std::vector<float> points_;
  std::vector<std::vector<float>> memory_;  // a ring of recent_scans scans, world frame
  std::size_t memory_next_ = 0;
  std::vector<std::uint64_t> keys_;
};

/// Makes a mask agree with the safety filter that will limit the command it chooses (policy_node,
/// where the filter is on): each allowed action of the tables (linear-major, as
/// ActionMasker::allowed) that `filter` would stop, or slow to less than `min_scale` of itself, is
/// masked too, so that the policy picks among the commands that will be driven instead of choosing
/// one the filter stops again and again. A disabled filter masks nothing. Returns how many actions
/// it masked. Throws std::invalid_argument when `allowed` does not have linear x angular entries
/// or min_scale is outside [0, 1].
int maskWhatTheFilterLimits(const SafetyFilter& filter, const std::vector<double>& linear,
                            const std::vector<double>& angular, double min_scale,
                            std::vector<std::uint8_t>* allowed);

/// Scan points (sensor frame, the sensor at `sensor_x, sensor_y, sensor_z` in base_link) between
/// the filter's obstacle heights, in base_link (x0 y0 x1 y1 ...), appended to `out`.
void appendObstaclePoints(const std::vector<common::LidarPoint>& points,
                          const SafetyFilterConfig& filter, double sensor_x, double sensor_y,
                          double sensor_z, std::vector<float>* out);

}  // namespace lidar_active_slam::exploration
