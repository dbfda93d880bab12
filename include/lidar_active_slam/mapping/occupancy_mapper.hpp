#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/mapping/exploration.hpp"
#include "lidar_active_slam/mapping/local_map.hpp"
#include "lidar_active_slam/mapping/occupancy_grid.hpp"
#include "lidar_active_slam/mapping/octomap_3d.hpp"
#include "lidar_active_slam/mapping/octomap_worker.hpp"
#include "lidar_active_slam/mapping/pose_jump_guard.hpp"
#include "lidar_active_slam/mapping/scan_inserter.hpp"

namespace lidar_active_slam::mapping {

/// Everything the mapping module needs; the grid's pooling follows from the local-map resolution.
struct OccupancyMapperConfig {
  OccupancyGridConfig grid;
  ProjectionConfig projection;
  LocalMapConfig local_map;
  OctoMapConfig octomap;
  PoseJumpConfig pose_jump;
  int octomap_every_n_scans = 1;     ///< OctoMap insertion is ~1000x dearer than the grid's
  bool octomap_background = false;   ///< insert in a worker thread (the node does; tests need not)
  double base_link_height = 0.0;     ///< m of the robot pose above the ground under the wheels
  double explorable_area = 40000.0;  ///< m^2, used until ground truth says otherwise; <= 0 unknown
  /// Fills grid.pooling from the resolutions, then validates; empty or a sentence.
  std::string finalise();
};

/// What one scan did to the maps.
struct ScanUpdate {
  PoseJumpGuard::Verdict pose = PoseJumpGuard::Verdict::kAccepted;
  InsertStats grid;
  std::size_t octomap_points = 0;  ///< handed to the OctoMap; 0 when it skipped this scan
};

/// The mapping pipeline of occupancy_node, without ROS: registered scans and sensor poses in, the
/// global grid, local map, OctoMap and exploration figures out.
class OccupancyMapper {
 public:
  explicit OccupancyMapper(const OccupancyMapperConfig& config);

  /// `points` in the map frame, `sensor` the LiDAR's position, `robot` the base pose (for the
  /// ground height and the pose-jump check).
  ScanUpdate insertScan(const std::vector<common::LidarPoint>& points, double sensor_x,
                        double sensor_y, double sensor_z, const RobotPose& robot);

  /// Forgets everything mapped (a new episode): grid, OctoMap, pose history, trajectory length.
  /// The grid's explorable region stays.
  void reset();

  void localMap(const RobotPose& robot, LocalMap* out) const;
  ExplorationStats exploration() const { return computeExploration(grid_, explorable_area_); }
  void setExplorableArea(double area) { explorable_area_ = area; }
  double trajectoryLength() const { return trajectory_length_; }

  const OccupancyGrid2D& grid() const { return grid_; }
  OccupancyGrid2D& grid() { return grid_; }
  /// The OctoMap, or nullptr when disabled (thread-safe to read while it works in the background).
  OctoMapWorker* octomap() const { return octomap_.get(); }
  const OccupancyMapperConfig& config() const { return config_; }

 private:
  OccupancyMapperConfig config_;
  OccupancyGrid2D grid_;
  ScanInserter inserter_;
  PoseJumpGuard guard_;
  std::unique_ptr<OctoMapWorker> octomap_;
  double explorable_area_;
  bool has_pose_ = false;
  RobotPose last_pose_;
  double trajectory_length_ = 0.0;
  long scans_ = 0;
};

}  // namespace lidar_active_slam::mapping
