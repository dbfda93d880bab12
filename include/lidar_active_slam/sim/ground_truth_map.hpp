#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/common/height_band.hpp"
#include "lidar_active_slam/sim/types.hpp"
#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

struct GroundTruthMapConfig {
  double resolution = 0.1;                       ///< m per cell
  double band_low = common::kObstacleBandLow;    ///< m, bottom of the band that blocks the robot
  double band_high = common::kObstacleBandHigh;  ///< m, top of the band
  double margin = 1.0;                           ///< m of free border around the world's obstacles
  double robot_radius = 0.3;       ///< m, obstacles are grown by this for reachability
  double sensor_range = 80.0;      ///< m, how far a viewpoint sees
  double viewpoint_spacing = 2.0;  ///< m between the reachable cells that look around
  int visibility_rays = 360;       ///< rays per viewpoint over 360 deg
  int gap_fill = 2;                ///< cells the seen area grows by through free space
  int cylinder_segments = 32;
  std::string validate() const;
};

/// The ground truth of a world, as nav_msgs/OccupancyGrid stores it (row 0 at the bottom).
struct GroundTruthMap {
  int width = 0;
  int height = 0;
  double resolution = 0.1;
  double origin_x = 0.0;  ///< m, world position of cell (0, 0)'s corner
  double origin_y = 0.0;
  std::vector<std::int8_t> occupancy;   ///< 100 where anything is in the band, else 0
  std::vector<std::int8_t> explorable;  ///< 0 explorable, 100 occupied, -1 neither
  std::vector<std::uint8_t> reachable;  ///< 1 where the robot's centre can get from the start
  std::size_t explorable_cells = 0;

  /// The explored ratio's denominator (m^2).
  double explorableArea() const {
    return static_cast<double>(explorable_cells) * resolution * resolution;
  }
  std::int8_t occupancyAt(double x, double y) const;
  std::int8_t explorableAt(double x, double y) const;
  bool reachableAt(double x, double y) const;
};

/// Rasterises the world's shapes within the height band (convex shapes by the hull of their
/// slice, meshes triangle by triangle) and finds the explorable area: the free cells that can be
/// seen, in line of sight and within sensor_range, from where the robot can go. Reach is a
/// 4-connected flood fill from start around obstacles grown by robot_radius; sight is cast on the
/// grid from viewpoints every viewpoint_spacing over the reachable cells.
GroundTruthMap computeGroundTruthMap(const World& world, const Pose2& start,
                                     const GroundTruthMapConfig& config);

/// Writes <stem>_occupancy.{yaml,pgm} and <stem>_explorable.{yaml,pgm} as map_server maps,
/// creating the stem's folder when it is missing.
void writeGroundTruthMaps(const GroundTruthMap& map, const std::string& stem);

}  // namespace lidar_active_slam::sim
