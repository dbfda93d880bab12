#pragma once

#include <cstdint>
#include <vector>

#include "lidar_active_slam/mapping/occupancy_grid.hpp"
#include "lidar_active_slam/mapping/ray_line.hpp"
#include "lidar_active_slam/mapping/scan_classifier.hpp"

namespace lidar_active_slam::mapping {

/// Writes registered scans into an OccupancyGrid2D: obstacle returns mark their cell occupied, the
/// 2D rays (RayLine: digital lines through the real segments) up to every return or to where it
/// leaves the obstacle band mark cells free, except that a ray's protected tail leaves cells the
/// map holds occupied as they are; a cell gets at most one update per scan and occupied wins.
///
/// Speed comes from three choices: consecutive returns of one azimuth (the 16 beams of a firing)
/// share the ray to the farthest free end; rays are traced into a byte window around the sensor
/// instead of the hash map; and the window is applied tile by tile, one hash lookup per touched
/// tile. insertScanReference() is the plain twin the tests compare it with.
class ScanInserter {
 public:
  ScanInserter(const ProjectionConfig& config, double grid_resolution);

  /// Points in the map frame. A non-finite or out-of-range origin rejects the whole scan.
  InsertStats insert(const std::vector<common::LidarPoint>& points, const SensorOrigin& origin,
                     OccupancyGrid2D* grid);

  const std::vector<ClassifiedPoint>& lastClassified() const { return classified_; }

 private:
  void traceFree(const RayLine& line, int tail_columns, std::int64_t sensor_index,
                 std::uint8_t* window) const;

  ProjectionConfig config_;
  double resolution_;
  ScanClassifier classifier_;
  std::vector<ClassifiedPoint> classified_;
  int reach_;         ///< cells from the sensor cell to the farthest possible endpoint
  int window_tiles_;  ///< tiles per side of the window
  int window_side_;   ///< cells per side
  /// row-major flags: 1 = a ray's body passed, 2 = return, 4 = a ray's protected tail passed
  std::vector<std::uint8_t> window_;
};

/// The naive twin of ScanInserter: every return traces its own ray (RayLine evaluated per column by
/// multiplication), cells are collected in std::set and written one by one through
/// OccupancyGrid2D::update. With ray_merge_angle = 0 the two must give the same grid bit for bit.
InsertStats insertScanReference(const ProjectionConfig& config,
                                const std::vector<common::LidarPoint>& points,
                                const SensorOrigin& origin, OccupancyGrid2D* grid);

/// How many of a ray's last intermediate columns (its end cell always, when the tail is not 0) lie
/// in the protected tail of ProjectionConfig: `free_dx`, `free_dy` are the ray's length in m.
int protectedTailColumns(const ProjectionConfig& config, double resolution, double free_dx,
                         double free_dy, const RayLine& line);

/// Checks an origin against the config; empty when usable.
std::string checkOrigin(const ProjectionConfig& config, const SensorOrigin& origin);

}  // namespace lidar_active_slam::mapping
