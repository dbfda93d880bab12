#include "lidar_active_slam/sim/training_world.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/sim/block_layout.hpp"

namespace lidar_active_slam::sim {

std::string TrainingWorldConfig::validate() const {
  using common::badValue;
  if (!(size_x >= 15.0 && size_x <= 400.0))
    return badValue("size_x", size_x, "must be in [15, 400] m");
  if (!(size_y >= 15.0 && size_y <= 400.0))
    return badValue("size_y", size_y, "must be in [15, 400] m");
  if (!(wall_height > 0.0)) return badValue("wall_height", wall_height, "must be > 0 m");
  if (!(wall_thickness > 0.0 && wall_thickness < 1.0)) {
    return badValue("wall_thickness", wall_thickness, "must be in (0, 1) m");
  }
  if (!(corridor_width >= 1.2))
    return badValue("corridor_width", corridor_width, "must be >= 1.2 m");
  if (!(door_width >= 0.9)) return badValue("door_width", door_width, "must be >= 0.9 m");
  if (!(door_clearance >= 0.0)) return badValue("door_clearance", door_clearance, "must be >= 0 m");
  if (!(block_min >= door_width + 2.0)) {
    return badValue("block_min", block_min, "must be >= door_width + 2 m");
  }
  if (!(block_max >= 2.0 * block_min + corridor_width)) {
    return badValue("block_max", block_max, "must be >= 2 block_min + corridor_width");
  }
  if (!(block_min + corridor_width <= std::min(size_x, size_y))) {
    return badValue("block_min", block_min, "must be <= the shorter side - corridor_width");
  }
  if (!(hall_fraction >= 0.0 && hall_fraction <= 1.0)) {
    return badValue("hall_fraction", hall_fraction, "must be in [0, 1]");
  }
  if (!(closed_fraction >= 0.0 && closed_fraction <= 1.0)) {
    return badValue("closed_fraction", closed_fraction, "must be in [0, 1]");
  }
  if (!(second_door >= 0.0 && second_door <= 1.0)) {
    return badValue("second_door", second_door, "must be in [0, 1]");
  }
  if (!(room_clutter >= 0.0 && room_clutter <= 0.3)) {
    return badValue("room_clutter", room_clutter, "must be in [0, 0.3] per m^2");
  }
  if (!(hall_clutter >= 0.0 && hall_clutter <= 0.3)) {
    return badValue("hall_clutter", hall_clutter, "must be in [0, 0.3] per m^2");
  }
  if (pedestrians < 0 || pedestrians > 1000) {
    return badValue("pedestrians", pedestrians, "must be in [0, 1000]");
  }
  return "";
}

TrainingWorldConfig trainingWorldConfig(std::uint64_t seed, double min_size, double max_size) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 1);
  std::uniform_real_distribution<double> size(min_size, max_size);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  TrainingWorldConfig config;
  config.seed = seed;
  config.size_x = size(rng);
  config.size_y = size(rng);
  config.hall_fraction = 0.2 + 0.4 * unit(rng);
  config.room_clutter = 0.02 + 0.05 * unit(rng);
  config.hall_clutter = 0.02 + 0.06 * unit(rng);
  return config;
}

namespace {

struct Disc {
  double x, y, r;
};

class TrainingGenerator {
 public:
  explicit TrainingGenerator(const TrainingWorldConfig& config)
      : config_(config),
        layout_(config.seed, config.size_x, config.size_y,
                BlockLayout::Walls{config.wall_thickness, config.wall_height}) {}

  World run() {
    World world;
    world.name = "training_" + std::to_string(config_.seed);
    world.addGroundPlane();
    layout_.split(config_.block_min, config_.block_max, config_.corridor_width,
                  [this](const Rect& block) { leaves_.push_back(block); });
    // Walls (and their doors' keep-out discs) first, clutter after, so no clutter lands in a door.
    std::vector<bool> hall(leaves_.size());
    std::vector<bool> closed(leaves_.size());
    for (std::size_t i = 0; i < leaves_.size(); ++i) {
      hall[i] = uniform(0.0, 1.0) < config_.hall_fraction;
      closed[i] = !hall[i] && uniform(0.0, 1.0) < config_.closed_fraction;
      if (closed[i]) {
        const Rect& b = leaves_[i];
        world.addBox("block_" + std::to_string(i) + "_building", 0.5 * (b.x0 + b.x1),
                     0.5 * (b.y0 + b.y1), 0.0, b.x1 - b.x0, b.y1 - b.y0, config_.wall_height);
      } else if (!hall[i]) {
        room(leaves_[i], "block_" + std::to_string(i), &world);
      }
    }
    for (std::size_t i = 0; i < leaves_.size(); ++i) {
      if (!closed[i]) clutter(leaves_[i], hall[i], "block_" + std::to_string(i), &world);
    }
    layout_.outerWalls(&world);
    world.start = layout_.startInFirstCorridor();
    layout_.corridorPeople(config_.pedestrians, &world);
    layout_.centreOnOrigin(&world);
    return world;
  }

 private:
  double uniform(double low, double high) { return layout_.uniform(low, high); }

  /// Walls just inside the block; one door (a dead end) or, with chance second_door, two. A door
  /// on the outer wall would lead nowhere, so doors go on sides that face a corridor.
  void room(const Rect& b, const std::string& name, World* world) {
    const double t = config_.wall_thickness;
    struct Side {
      const char* name;
      double ax, ay, bx, by;
      bool inner;  // faces a corridor, not the outer wall
    };
    const double eps = 1e-6;
    std::vector<Side> sides = {
        {"_south", b.x0, b.y0 + 0.5 * t, b.x1, b.y0 + 0.5 * t, b.y0 > eps},
        {"_north", b.x0, b.y1 - 0.5 * t, b.x1, b.y1 - 0.5 * t, b.y1 < config_.size_y - eps},
        {"_west", b.x0 + 0.5 * t, b.y0, b.x0 + 0.5 * t, b.y1, b.x0 > eps},
        {"_east", b.x1 - 0.5 * t, b.y0, b.x1 - 0.5 * t, b.y1, b.x1 < config_.size_x - eps}};
    std::vector<int> candidates;
    for (int i = 0; i < 4; ++i) {
      if (sides[static_cast<std::size_t>(i)].inner) candidates.push_back(i);
    }
    std::vector<bool> door(4, false);
    if (!candidates.empty()) {
      std::shuffle(candidates.begin(), candidates.end(), layout_.rng());
      door[static_cast<std::size_t>(candidates[0])] = true;
      if (candidates.size() > 1 && uniform(0.0, 1.0) < config_.second_door) {
        door[static_cast<std::size_t>(candidates[1])] = true;
      }
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const Side& s = sides[i];
      if (door[i]) {
        addDoorWall(name + s.name, s.ax, s.ay, s.bx, s.by, world);
      } else {
        layout_.wall(name + s.name, s.ax, s.ay, s.bx, s.by, 0.0,
                     std::hypot(s.bx - s.ax, s.by - s.ay), world);
      }
    }
  }

  /// A wall with a door, and the door's keep-out disc for the clutter.
  void addDoorWall(const std::string& name, double ax, double ay, double bx, double by,
                   World* world) {
    const double door = config_.door_width;
    const double centre = layout_.wallWithDoor(name, ax, ay, bx, by, door, 0.8, world);
    const double length = std::hypot(bx - ax, by - ay);
    const double ux = (bx - ax) / length;
    const double uy = (by - ay) / length;
    keep_out_.push_back({ax + ux * centre, ay + uy * centre, 0.5 * door + config_.door_clearance});
  }

  bool clear(double x, double y, double r) const {
    for (const Disc& d : keep_out_) {
      if (std::hypot(x - d.x, y - d.y) < r + d.r) return false;
    }
    return true;
  }

  /// Clutter wholly inside the block's margin (never in a corridor) and outside every door's
  /// keep-out disc: low boxes and crates (in the robot's band), pillars, tables on four legs the
  /// robot fits under, beams overhead.
  void clutter(const Rect& b, bool hall, const std::string& name, World* world) {
    const double margin = hall ? 0.3 : config_.wall_thickness + 0.6;
    const double area = (b.x1 - b.x0 - 2 * margin) * (b.y1 - b.y0 - 2 * margin);
    if (area <= 0.0) return;
    const int count = static_cast<int>(
        std::floor(area * (hall ? config_.hall_clutter : config_.room_clutter) + uniform(0, 1)));
    for (int i = 0; i < count; ++i) {
      const std::string item = name + "_clutter_" + std::to_string(i);
      const double kind = uniform(0.0, 1.0);
      double sx = 0.0, sy = 0.0, radius = 0.0;
      if (kind < 0.55) {
        sx = uniform(0.3, hall ? 2.5 : 1.5);
        sy = uniform(0.3, hall ? 2.5 : 1.5);
        radius = 0.5 * std::hypot(sx, sy);
      } else if (kind < 0.8) {
        radius = uniform(0.1, 0.5);
      } else if (kind < 0.92) {
        sx = uniform(1.4, 2.0);  // a table: legs at the corners, top above the robot
        sy = uniform(0.9, 1.2);
        radius = 0.5 * std::hypot(sx, sy);
      } else {
        sx = uniform(2.0, 6.0);  // an overhead beam or shelf, the robot passes below
        sy = uniform(0.2, 0.5);
        radius = 0.5 * std::hypot(sx, sy);
      }
      const double x =
          uniform(b.x0 + margin + radius, std::max(b.x0 + margin + radius, b.x1 - margin - radius));
      const double y =
          uniform(b.y0 + margin + radius, std::max(b.y0 + margin + radius, b.y1 - margin - radius));
      const double yaw = uniform(-M_PI, M_PI);
      if (x + radius > b.x1 - margin + 1e-9 || y + radius > b.y1 - margin + 1e-9 ||
          !clear(x, y, radius)) {
        continue;
      }
      if (kind < 0.55) {
        const double height = uniform(0.0, 1.0) < 0.3 ? uniform(0.15, 0.35) : uniform(0.4, 2.0);
        world->addBox(item, x, y, yaw, sx, sy, height);
      } else if (kind < 0.8) {
        world->addCylinder(item, x, y, radius, uniform(0.3, 3.0));
      } else if (kind < 0.92) {
        const double top = uniform(0.7, 0.8);
        const double c = std::cos(yaw);
        const double s = std::sin(yaw);
        for (int leg = 0; leg < 4; ++leg) {
          const double lx = (leg % 2 == 0 ? -0.5 : 0.5) * (sx - 0.1);
          const double ly = (leg < 2 ? -0.5 : 0.5) * (sy - 0.1);
          world->addBox(item + "_leg_" + std::to_string(leg), x + c * lx - s * ly,
                        y + s * lx + c * ly, yaw, 0.05, 0.05, top);
        }
        world->addBox(item + "_top", x, y, yaw, sx, sy, 0.04, top);
      } else {
        world->addBox(item, x, y, yaw, sx, sy, 0.2, uniform(1.0, 1.8));
      }
      keep_out_.push_back({x, y, radius});
    }
  }

  TrainingWorldConfig config_;
  BlockLayout layout_;
  std::vector<Rect> leaves_;
  std::vector<Disc> keep_out_;
};

}  // namespace

World generateTrainingWorld(const TrainingWorldConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("training world: " + why);
  return TrainingGenerator(config).run();
}

}  // namespace lidar_active_slam::sim
