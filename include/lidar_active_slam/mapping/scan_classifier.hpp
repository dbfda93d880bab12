#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/common/height_band.hpp"
#include "lidar_active_slam/common/lidar_scan.hpp"

namespace lidar_active_slam::mapping {

/// How a registered 3D scan is projected onto the 2D grid.
struct ProjectionConfig {
  double min_range = 0.5;   ///< m (3D); closer returns are the robot itself
  double max_range = 80.0;  ///< m (3D); farther returns are dropped, not clipped
  /// m above the local ground that still count as ground: the obstacle band's bottom
  double ground_tolerance = common::kObstacleBandLow;
  /// m above the local ground; higher returns are overhead, and a beam clears cells only while it
  /// is below this (what passes over an obstacle proves nothing about it): the band's top
  double obstacle_max_height = common::kObstacleBandHigh;
  double ground_cell_size = 1.0;    ///< m, cells of the local-ground estimate
  double max_ground_slope = 0.015;  ///< local ground stays within +-slope * distance of the robot's
  /// Consecutive returns within this azimuth (rad) of the first of their run share one free-space
  /// ray, the longest: the 16 beams of a firing. 0: a ray per return.
  double ray_merge_angle = 0.001;
  /// The end of every free ray, its last `protected_tail_fraction` of its length but at least
  /// `protected_tail_min` m, does not clear a cell the map already holds occupied (it still clears
  /// unknown and free ones). A ray that grazes a wall on its way to a farther return of the same
  /// wall crosses the wall's own cells just before its end, and beyond a few metres such crossings
  /// outnumber the returns in a cell: without this a thin wall ahead erodes into free gaps, which
  /// look like frontiers into the room behind it. 0 and 0: every cell of a ray is a miss.
  double protected_tail_fraction = 0.2;
  double protected_tail_min = 0.4;  ///< m
  bool hasProtectedTail() const {
    return protected_tail_fraction > 0.0 || protected_tail_min > 0.0;
  }
  double max_coordinate =
      1.0e6;  ///< m; poses and points beyond are refused (cell indices stay int32)
  std::string validate() const;
};

/// The sensor for one scan: its position in the map frame and the ground height under the robot.
struct SensorOrigin {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double ground_z = 0.0;
};

enum class PointKind : std::uint8_t { kGround, kObstacle, kOverhead };

/// One return after projection: offsets from the sensor (m, map axes) of the return and of the end
/// of its free-space ray (the return itself, or where the beam leaves the obstacle band).
struct ClassifiedPoint {
  double dx = 0.0;
  double dy = 0.0;
  double free_dx = 0.0;
  double free_dy = 0.0;
  PointKind kind = PointKind::kGround;
};

/// What happened to a scan; `accepted` false means nothing was written and `rejection` says why.
struct InsertStats {
  bool accepted = true;
  std::string rejection;
  std::size_t points = 0;
  std::size_t nonfinite = 0;  ///< NaN or infinite coordinates
  std::size_t too_close = 0;
  std::size_t too_far = 0;  ///< beyond max_range (a point kilometres away lands here)
  std::size_t ground = 0;
  std::size_t obstacle = 0;
  std::size_t overhead = 0;
  std::size_t free_cells = 0;      ///< distinct cells updated as free
  std::size_t occupied_cells = 0;  ///< distinct cells updated as occupied
};

/// Splits a registered scan into ground, obstacle and overhead returns. The local ground is the
/// lowest return in the 3 x 3 ground cells around a point, kept within +-max_ground_slope x
/// distance of the robot's ground so that a distant wall seen only above its foot is not taken for
/// a hill.
class ScanClassifier {
 public:
  explicit ScanClassifier(const ProjectionConfig& config);

  /// Fills `out` (reused) and the point counts of `stats`; points are in the map frame.
  void classify(const std::vector<common::LidarPoint>& points, const SensorOrigin& origin,
                std::vector<ClassifiedPoint>* out, InsertStats* stats);

 private:
  ProjectionConfig config_;
  int half_;  ///< ground cells from the sensor to the edge of the window
  int side_;
  std::vector<float> lowest_;     ///< lowest z per ground cell (+inf when empty)
  std::vector<float> local_min_;  ///< 3 x 3 minimum of lowest_
  std::vector<int> touched_;
  std::vector<int> point_cell_;
  std::vector<std::size_t> kept_;
};

}  // namespace lidar_active_slam::mapping
