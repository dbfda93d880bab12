#pragma once

#include <memory>
#include <vector>

#include "lidar_active_slam/exploration/frontier_explorer.hpp"
#include "lidar_active_slam/exploration/planning_grid.hpp"
#include "lidar_active_slam/mapping/local_map.hpp"
#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::exploration {

/// Draws `path` (map frame, from near the robot to the goal) into a robot-centred heading-up
/// local map at nn::kGuidePathValue: every block of `block` x `block` cells (the pooling block of
/// the card's input, so that the pooled input cell reads the value exactly) that the path crosses
/// from its point nearest the robot on, except the cells that are occupied (>= 0.75), which stay
/// as they are. The part of the path behind its nearest point is not drawn.
void drawGuidePath(const std::vector<Point2>& path, const Pose2D& pose, int block,
                   mapping::LocalMap* map);

/// The bearing guide of a depth image (`inputs.depth.guide: frontier_bearing`): in `row` (the
/// depth image's top row, `width` columns of eq. 1: column floor(0.5 (1 - azimuth / pi) width),
/// azimuth in the sensor frame), the columns towards the path's points from `near` to `far` m
/// along it from its point nearest the sensor, and each one's two neighbours, are set to `value`.
void drawGuideBearing(const std::vector<Point2>& path, const Pose2D& sensor, float value, int width,
                      float* row, double near = 0.8, double far = 3.0);

/// The guide of a model card with `inputs.map.guide: frontier_path`: a FrontierExplorer on the
/// robot's own map that plans to the nearest frontier every scan; its path is drawn into the
/// policy's local map, its decision is the teacher's advice in training. The policy, not the
/// explorer, drives. Every actor of such a card (ExplorationEnv, evaluate's PolicyAgent,
/// policy_node) owns one.
class FrontierGuide {
 public:
  /// Throws std::invalid_argument when config.validate() complains.
  explicit FrontierGuide(const FrontierExplorerConfig& config);

  /// Forgets the plan and the grid (a new episode).
  void reset();
  /// One decision on the grid: `changed` is the rectangle the last scan touched (nullptr: read
  /// the whole grid), `scan_obstacles` the scan's returns in the robot frame (scanObstacles()).
  const ExplorerDecision& update(double now, const Pose2D& pose,
                                 const mapping::OccupancyGrid2D& grid, const CellRect* changed,
                                 const std::vector<Point2>& scan_obstacles);
  /// The current plan drawn into `map` around `pose` (nothing while there is no plan).
  void draw(const Pose2D& pose, int block, mapping::LocalMap* map) const;
  /// The current plan's bearing drawn into a depth image's top row (drawGuideBearing) as seen
  /// from the sensor at `sensor` (nothing while there is no plan).
  void drawBearing(const Pose2D& sensor, float value, int width, float* row) const;

  const ExplorerDecision& decision() const { return decision_; }
  const FrontierExplorer& explorer() const { return explorer_; }
  void setBounds(double min_x, double min_y, double max_x, double max_y) {
    explorer_.setBounds(min_x, min_y, max_x, max_y);
  }

 private:
  FrontierExplorerConfig config_;
  FrontierExplorer explorer_;
  std::unique_ptr<PlanningGrid> grid_;
  ExplorerDecision decision_;
};

}  // namespace lidar_active_slam::exploration
