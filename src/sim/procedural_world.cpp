#include "lidar_active_slam/sim/procedural_world.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace lidar_active_slam::sim {

std::string ProceduralWorldConfig::validate() const {
  const auto bad = [](const char* name, double value, const char* reason) {
    return std::string(name) + " = " + std::to_string(value) + ": must be " + reason;
  };
  if (!(size_x >= 20.0 && size_x <= 400.0)) return bad("size_x", size_x, "in [20, 400] m");
  if (!(size_y >= 20.0 && size_y <= 400.0)) return bad("size_y", size_y, "in [20, 400] m");
  if (!(wall_height > 0.0)) return bad("wall_height", wall_height, "> 0 m");
  if (!(wall_thickness > 0.0)) return bad("wall_thickness", wall_thickness, "> 0 m");
  if (!(corridor_width >= 1.0)) return bad("corridor_width", corridor_width, ">= 1 m");
  if (!(door_width >= 0.8)) return bad("door_width", door_width, ">= 0.8 m");
  if (!(block_min >= door_width + 2.0)) return bad("block_min", block_min, ">= door_width + 2 m");
  if (!(block_max >= 2.0 * block_min + corridor_width)) {
    return bad("block_max", block_max, ">= 2 block_min + corridor_width");
  }
  // The place holds at least one block beside one corridor (also when it is not split at all).
  if (!(block_min + corridor_width <= std::min(size_x, size_y))) {
    return bad("block_min", block_min, "<= the shorter side - corridor_width");
  }
  if (!(open_fraction >= 0.0 && open_fraction <= 1.0)) {
    return bad("open_fraction", open_fraction, "in [0, 1]");
  }
  if (!(room_clutter >= 0.0 && room_clutter <= 0.5)) {
    return bad("room_clutter", room_clutter, "in [0, 0.5] per m^2");
  }
  if (!(open_clutter >= 0.0 && open_clutter <= 0.5)) {
    return bad("open_clutter", open_clutter, "in [0, 0.5] per m^2");
  }
  if (pedestrians < 0 || pedestrians > 1000) return bad("pedestrians", pedestrians, "in [0, 1000]");
  return "";
}

namespace {

struct Block {
  double x0, y0, x1, y1;
};

struct Corridor {
  double x0, y0, x1, y1;  ///< the free strip between two blocks
};

class Generator {
 public:
  explicit Generator(const ProceduralWorldConfig& config) : config_(config), rng_(config.seed) {}

  World run() {
    World world;
    world.name = "procedural_" + std::to_string(config_.seed);
    world.addGroundPlane();
    if (std::max(config_.size_x, config_.size_y) <= config_.block_max) {
      // Too small to split: one block beside a corridor strip along the south side, so that the
      // start pose and the people have a corridor (there was none: front() of an empty vector).
      corridors_.push_back({0.0, 0.0, config_.size_x, config_.corridor_width});
      leaf(Block{0.0, config_.corridor_width, config_.size_x, config_.size_y}, &world);
    } else {
      split(Block{0.0, 0.0, config_.size_x, config_.size_y}, &world);
    }
    outerWalls(&world);
    const Corridor& first = corridors_.front();
    world.start =
        Pose2{0.5 * (first.x0 + first.x1), 0.5 * (first.y0 + first.y1), uniform(-M_PI, M_PI)};
    people(&world);
    // Centre the place on the world origin, as maps and rviz expect.
    const Eigen::Vector3d shift(-0.5 * config_.size_x, -0.5 * config_.size_y, 0.0);
    for (WorldShape& shape : world.shapes) {
      if (shape.type != ShapeType::kPlane) shape.pose.pretranslate(shift);
    }
    world.start->x += shift.x();
    world.start->y += shift.y();
    for (PedestrianRoute& route : world.pedestrians) {
      for (Eigen::Vector2d& p : route.waypoints) p += shift.head<2>();
    }
    return world;
  }

 private:
  double uniform(double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(rng_);
  }

  void split(const Block& block, World* world) {
    const double w = block.x1 - block.x0;
    const double h = block.y1 - block.y0;
    if (std::max(w, h) <= config_.block_max) {
      leaf(block, world);
      return;
    }
    const double gap = config_.corridor_width;
    const bool along_x = w >= h;
    const double length = along_x ? w : h;
    const double low = std::max(config_.block_min, 0.3 * length);
    const double cut = uniform(low, std::max(low, length - gap - low));
    if (along_x) {
      corridors_.push_back({block.x0 + cut, block.y0, block.x0 + cut + gap, block.y1});
      split(Block{block.x0, block.y0, block.x0 + cut, block.y1}, world);
      split(Block{block.x0 + cut + gap, block.y0, block.x1, block.y1}, world);
    } else {
      corridors_.push_back({block.x0, block.y0 + cut, block.x1, block.y0 + cut + gap});
      split(Block{block.x0, block.y0, block.x1, block.y0 + cut}, world);
      split(Block{block.x0, block.y0 + cut + gap, block.x1, block.y1}, world);
    }
  }

  void leaf(const Block& block, World* world) {
    const std::string name = "block_" + std::to_string(leaves_++);
    const bool open = uniform(0.0, 1.0) < config_.open_fraction;
    if (!open) room(block, name, world);
    const double margin = open ? 0.5 : 1.0;
    const double area = (block.x1 - block.x0 - 2 * margin) * (block.y1 - block.y0 - 2 * margin);
    const int count = static_cast<int>(
        std::floor(area * (open ? config_.open_clutter : config_.room_clutter) + uniform(0, 1)));
    for (int i = 0; i < count; ++i) {
      const double x = uniform(block.x0 + margin, block.x1 - margin);
      const double y = uniform(block.y0 + margin, block.y1 - margin);
      const double height = uniform(0.4, 2.0);
      const std::string item = name + "_clutter_" + std::to_string(i);
      if (uniform(0.0, 1.0) < 0.6) {
        world->addBox(item, x, y, uniform(-M_PI, M_PI), uniform(0.3, 1.2), uniform(0.3, 1.2),
                      height);
      } else {
        world->addCylinder(item, x, y, uniform(0.1, 0.4), height);
      }
    }
  }

  // Four walls just inside the block, each with one door.
  void room(const Block& b, const std::string& name, World* world) {
    const double t = config_.wall_thickness;
    wallWithDoor(name + "_south", b.x0, b.y0 + 0.5 * t, b.x1, b.y0 + 0.5 * t, world);
    wallWithDoor(name + "_north", b.x0, b.y1 - 0.5 * t, b.x1, b.y1 - 0.5 * t, world);
    wallWithDoor(name + "_west", b.x0 + 0.5 * t, b.y0, b.x0 + 0.5 * t, b.y1, world);
    wallWithDoor(name + "_east", b.x1 - 0.5 * t, b.y0, b.x1 - 0.5 * t, b.y1, world);
  }

  void wallWithDoor(const std::string& name, double ax, double ay, double bx, double by,
                    World* world) {
    const double length = std::hypot(bx - ax, by - ay);
    const double door = config_.door_width;
    const double centre = uniform(0.5 * door + 0.5, length - 0.5 * door - 0.5);
    wall(name + "_a", ax, ay, bx, by, 0.0, centre - 0.5 * door, world);
    wall(name + "_b", ax, ay, bx, by, centre + 0.5 * door, length, world);
  }

  // The part [from, to] (metres along a -> b) of a straight wall.
  void wall(const std::string& name, double ax, double ay, double bx, double by, double from,
            double to, World* world) {
    const double length = std::hypot(bx - ax, by - ay);
    if (to - from < 0.05) return;
    const double ux = (bx - ax) / length;
    const double uy = (by - ay) / length;
    const double mid = 0.5 * (from + to);
    world->addBox(name, ax + ux * mid, ay + uy * mid, std::atan2(uy, ux), to - from,
                  config_.wall_thickness, config_.wall_height);
  }

  void outerWalls(World* world) {
    const double t = config_.wall_thickness;
    const double sx = config_.size_x;
    const double sy = config_.size_y;
    wall("outer_south", -t, -0.5 * t, sx + t, -0.5 * t, 0.0, sx + 2 * t, world);
    wall("outer_north", -t, sy + 0.5 * t, sx + t, sy + 0.5 * t, 0.0, sx + 2 * t, world);
    wall("outer_west", -0.5 * t, 0.0, -0.5 * t, sy, 0.0, sy, world);
    wall("outer_east", sx + 0.5 * t, 0.0, sx + 0.5 * t, sy, 0.0, sy, world);
  }

  // People walk up and down corridors (a two-waypoint loop along the corridor's centre line),
  // starting with the second corridor so that the start corridor is free while there are others.
  void people(World* world) {
    for (int i = 0; i < config_.pedestrians; ++i) {
      const std::size_t first = corridors_.size() > 1 ? 1 : 0;
      const std::size_t index = first + static_cast<std::size_t>(i) % (corridors_.size() - first);
      const Corridor& c = corridors_[index];
      PedestrianRoute route;
      route.name = "pedestrian_" + std::to_string(i);
      const bool along_x = (c.x1 - c.x0) > (c.y1 - c.y0);
      const double cx = 0.5 * (c.x0 + c.x1);
      const double cy = 0.5 * (c.y0 + c.y1);
      if (along_x) {
        route.waypoints = {{c.x0 + 1.0, cy}, {c.x1 - 1.0, cy}};
      } else {
        route.waypoints = {{cx, c.y0 + 1.0}, {cx, c.y1 - 1.0}};
      }
      world->pedestrians.push_back(route);
    }
  }

  ProceduralWorldConfig config_;
  std::mt19937_64 rng_;
  std::vector<Corridor> corridors_;
  int leaves_ = 0;
};

}  // namespace

World generateProceduralWorld(const ProceduralWorldConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return Generator(config).run();
}

}  // namespace lidar_active_slam::sim
