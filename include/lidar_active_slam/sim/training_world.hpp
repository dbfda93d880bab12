#pragma once

#include <cstdint>
#include <string>

#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// The training places of the paper (Fig. 3: 85 x 32 m, about 2200 m^2 explorable): corridors,
/// rooms with one or two doors (dead ends), open halls, clutter of varied sizes and heights (low
/// boxes, crates, pillars, tables the robot can pass under, overhead beams), seeded. Clutter keeps
/// clear of every door and corridor, so that everything reachable in the floor plan stays
/// reachable.
struct TrainingWorldConfig {
  double size_x = 85.0;  ///< m, 15 .. 400
  double size_y = 32.0;  ///< m, 15 .. 400
  std::uint64_t seed = 1;
  double wall_height = 2.5;      ///< m
  double wall_thickness = 0.15;  ///< m
  double block_min = 5.0;        ///< m, smallest room or hall side
  double block_max = 14.0;       ///< m, larger blocks are split by a corridor
  double corridor_width = 2.4;   ///< m
  double door_width = 1.2;       ///< m
  double door_clearance = 1.2;   ///< m kept free of clutter in front of and behind each door
  double hall_fraction = 0.35;   ///< share of blocks that are open halls
  double second_door = 0.4;      ///< chance that a room has a second door (else a dead end)
  double closed_fraction =
      0.25;                    ///< share of blocks that are closed buildings (no door, no inside)
  double room_clutter = 0.04;  ///< obstacles per m^2 in rooms
  double hall_clutter = 0.05;  ///< obstacles per m^2 in halls
  int pedestrians = 0;         ///< people walking loops in corridors
  std::string validate() const;
};

/// A training world: the paper's 85 x 32 m when `size_x`, `size_y` are left at their defaults,
/// or a size drawn from [min_size, max_size] (both sides) with the seed.
TrainingWorldConfig trainingWorldConfig(std::uint64_t seed, double min_size = 15.0,
                                        double max_size = 90.0);

/// Generates the world (centred on the origin, world.start a free pose in a corridor). The same
/// config gives the same world. Throws std::invalid_argument when config.validate() complains.
World generateTrainingWorld(const TrainingWorldConfig& config);

}  // namespace lidar_active_slam::sim
