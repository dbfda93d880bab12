#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// An axis-aligned rectangle of the ground, m.
struct Rect {
  double x0, y0, x1, y1;
};

/// The block-and-corridor layout the procedural and the training worlds share: a place of
/// size_x x size_y m (corner at the origin while it is built) split recursively into blocks with
/// corridors between them, walls with doors carved in them, outer walls, people walking the
/// corridors, and a start in the first corridor. One seeded stream draws everything, so a seed
/// gives one world.
class BlockLayout {
 public:
  struct Walls {
    double thickness = 0.15;  ///< m
    double height = 2.5;      ///< m
  };

  BlockLayout(std::uint64_t seed, double size_x, double size_y, Walls walls);

  /// A uniform draw from [low, high) of the layout's stream.
  double uniform(double low, double high);
  std::mt19937_64& rng() { return rng_; }

  /// Splits the whole place: a block longer than block_max (>= 2 block_min + corridor_width) is
  /// cut across its longer side by a corridor at a random place at least max(block_min, 0.3 of its
  /// length) from either end; `leaf` gets each final block, in order, as soon as it is found. A
  /// place no longer than block_max becomes one block beside a corridor strip along its south
  /// side (block_min + corridor_width must fit across the shorter side).
  void split(double block_min, double block_max, double corridor_width,
             const std::function<void(const Rect&)>& leaf);
  const std::vector<Rect>& corridors() const { return corridors_; }

  /// The part [from, to] (m along a -> b) of a straight wall; nothing when under 5 cm.
  void wall(const std::string& name, double ax, double ay, double bx, double by, double from,
            double to, World* world) const;
  /// A wall a -> b with one door of door_width whose centre is drawn at least end_margin + half
  /// the door from either end; returns the distance of the door's centre from a.
  double wallWithDoor(const std::string& name, double ax, double ay, double bx, double by,
                      double door_width, double end_margin, World* world);
  /// Four walls just outside the place.
  void outerWalls(World* world) const;

  /// `count` people walking two-waypoint loops along corridor centre lines, from the second
  /// corridor on, so that the start corridor stays free while there are others.
  void corridorPeople(int count, World* world) const;
  /// The centre of the first corridor (of the place when there is none), heading drawn from
  /// [-pi, pi).
  Pose2 startInFirstCorridor();
  /// Moves everything but planes (and the start and the people) so that the place is centred on
  /// the world origin, as maps and rviz expect.
  void centreOnOrigin(World* world) const;

 private:
  void split(const Rect& block, double block_min, double block_max, double corridor_width,
             const std::function<void(const Rect&)>& leaf);

  std::mt19937_64 rng_;
  double size_x_;
  double size_y_;
  Walls walls_;
  std::vector<Rect> corridors_;
};

}  // namespace lidar_active_slam::sim
