#pragma once

#include <cstdint>
#include <string>

#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// A seeded generator of large indoor/outdoor places for training variety.
struct ProceduralWorldConfig {
  double size_x = 40.0;  ///< m, 20 .. 400
  double size_y = 40.0;  ///< m
  std::uint64_t seed = 1;
  double wall_height = 2.5;      ///< m
  double wall_thickness = 0.15;  ///< m
  double block_min = 5.0;        ///< m, smallest room or open block side
  double block_max = 12.0;       ///< m, blocks larger than this are split
  double corridor_width = 2.0;   ///< m, left free between blocks
  double door_width = 1.2;       ///< m, one per room wall
  double open_fraction = 0.3;    ///< share of blocks that are open areas (no walls)
  double room_clutter = 0.04;    ///< obstacles per m^2 in rooms
  double open_clutter = 0.06;    ///< obstacles per m^2 in open areas
  int pedestrians = 0;           ///< people walking loops in corridors
  /// Ramps (World::ramps) to place where their plateau is clear of every shape, away from the
  /// start; drawn from their own stream, so the rest of the world is the same with or without.
  int ramps = 0;
  double ramp_height = 0.2;          ///< m
  double ramp_plateau_radius = 1.0;  ///< m
  double ramp_run = 3.0;             ///< m (0.2 over 3 m: at most 7 deg with the smootherstep)
  std::string validate() const;
};

/// Rooms with doors, corridors between them, open areas, clutter (boxes and cylinders) and outer
/// walls, from a recursive split of the area. The same config gives the same world. world.start
/// is a free pose in a corridor. Throws std::invalid_argument when config.validate() complains.
World generateProceduralWorld(const ProceduralWorldConfig& config);

}  // namespace lidar_active_slam::sim
