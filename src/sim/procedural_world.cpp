#include "lidar_active_slam/sim/procedural_world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/sim/block_layout.hpp"

namespace lidar_active_slam::sim {

std::string ProceduralWorldConfig::validate() const {
  using common::badValue;
  if (!(size_x >= 20.0 && size_x <= 400.0))
    return badValue("size_x", size_x, "must be in [20, 400] m");
  if (!(size_y >= 20.0 && size_y <= 400.0))
    return badValue("size_y", size_y, "must be in [20, 400] m");
  if (!(wall_height > 0.0)) return badValue("wall_height", wall_height, "must be > 0 m");
  if (!(wall_thickness > 0.0)) return badValue("wall_thickness", wall_thickness, "must be > 0 m");
  if (!(corridor_width >= 1.0)) return badValue("corridor_width", corridor_width, "must be >= 1 m");
  if (!(door_width >= 0.8)) return badValue("door_width", door_width, "must be >= 0.8 m");
  if (!(block_min >= door_width + 2.0))
    return badValue("block_min", block_min, "must be >= door_width + 2 m");
  if (!(block_max >= 2.0 * block_min + corridor_width)) {
    return badValue("block_max", block_max, "must be >= 2 block_min + corridor_width");
  }
  // The place holds at least one block beside one corridor (also when it is not split at all).
  if (!(block_min + corridor_width <= std::min(size_x, size_y))) {
    return badValue("block_min", block_min, "must be <= the shorter side - corridor_width");
  }
  if (!(open_fraction >= 0.0 && open_fraction <= 1.0)) {
    return badValue("open_fraction", open_fraction, "must be in [0, 1]");
  }
  if (!(room_clutter >= 0.0 && room_clutter <= 0.5)) {
    return badValue("room_clutter", room_clutter, "must be in [0, 0.5] per m^2");
  }
  if (!(ramps >= 0 && ramps <= 10000)) return badValue("ramps", ramps, "must be in [0, 10000]");
  if (!(ramp_height >= 0.0 && ramp_height <= 1.0)) {
    return badValue("ramp_height", ramp_height, "must be in [0, 1] m");
  }
  if (!(ramp_plateau_radius >= 0.0 && ramp_plateau_radius <= 20.0)) {
    return badValue("ramp_plateau_radius", ramp_plateau_radius, "must be in [0, 20] m");
  }
  if (!(ramp_run >= 0.5 && ramp_run <= 50.0 && ramp_height <= 0.15 * ramp_run)) {
    return badValue("ramp_run", ramp_run,
                    "must be in [0.5, 50] m and >= ramp_height / 0.15 (gentle)");
  }
  if (!(open_clutter >= 0.0 && open_clutter <= 0.5)) {
    return badValue("open_clutter", open_clutter, "must be in [0, 0.5] per m^2");
  }
  if (pedestrians < 0 || pedestrians > 1000)
    return badValue("pedestrians", pedestrians, "must be in [0, 1000]");
  return "";
}

namespace {

class Generator {
 public:
  explicit Generator(const ProceduralWorldConfig& config)
      : config_(config),
        layout_(config.seed, config.size_x, config.size_y,
                BlockLayout::Walls{config.wall_thickness, config.wall_height}) {}

  World run() {
    World world;
    world.name = "procedural_" + std::to_string(config_.seed);
    world.addGroundPlane();
    layout_.split(config_.block_min, config_.block_max, config_.corridor_width,
                  [&](const Rect& block) { leaf(block, &world); });
    layout_.outerWalls(&world);
    world.start = layout_.startInFirstCorridor();
    layout_.corridorPeople(config_.pedestrians, &world);
    ramps(&world);
    layout_.centreOnOrigin(&world);
    return world;
  }

 private:
  double uniform(double low, double high) { return layout_.uniform(low, high); }

  void leaf(const Rect& block, World* world) {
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
        // One draw a statement: the order a call's arguments are evaluated in is unspecified
        // (GCC took these three right to left, clang left to right, so one seed made two worlds
        // and the sanitized clang build failed SimEnvironment.FixedStepRegression). GCC's order
        // is kept, so the worlds are the ones every build made before.
        const double size_y = uniform(0.3, 1.2);
        const double size_x = uniform(0.3, 1.2);
        const double yaw = uniform(-M_PI, M_PI);
        world->addBox(item, x, y, yaw, size_x, size_y, height);
      } else {
        world->addCylinder(item, x, y, uniform(0.1, 0.4), height);
      }
    }
  }

  // Four walls just inside the block, each with one door.
  void room(const Rect& b, const std::string& name, World* world) {
    const double t = config_.wall_thickness;
    const double door = config_.door_width;
    layout_.wallWithDoor(name + "_south", b.x0, b.y0 + 0.5 * t, b.x1, b.y0 + 0.5 * t, door, 0.5,
                         world);
    layout_.wallWithDoor(name + "_north", b.x0, b.y1 - 0.5 * t, b.x1, b.y1 - 0.5 * t, door, 0.5,
                         world);
    layout_.wallWithDoor(name + "_west", b.x0 + 0.5 * t, b.y0, b.x0 + 0.5 * t, b.y1, door, 0.5,
                         world);
    layout_.wallWithDoor(name + "_east", b.x1 - 0.5 * t, b.y0, b.x1 - 0.5 * t, b.y1, door, 0.5,
                         world);
  }

  // Distance in the ground plane from (x, y) to a box's or cylinder's footprint.
  static double footprintDistance(const WorldShape& shape, double x, double y) {
    const Eigen::Vector3d local =
        shape.pose.inverse() * Eigen::Vector3d(x, y, shape.pose.translation().z());
    if (shape.type == ShapeType::kCylinder) {
      return std::max(0.0, std::hypot(local.x(), local.y()) - shape.radius);
    }
    const double dx = std::max(0.0, std::fabs(local.x()) - 0.5 * shape.size.x());
    const double dy = std::max(0.0, std::fabs(local.y()) - 0.5 * shape.size.y());
    return std::hypot(dx, dy);
  }

  void ramps(World* world) {
    if (config_.ramps <= 0) return;
    std::mt19937_64 rng(config_.seed ^ 0x52414D50ULL);
    const auto draw = [&rng](double low, double high) {
      return std::uniform_real_distribution<double>(low, high)(rng);
    };
    Ramp ramp;
    ramp.height = config_.ramp_height;
    ramp.plateau_radius = config_.ramp_plateau_radius;
    ramp.run = config_.ramp_run;
    const double keep_clear = ramp.plateau_radius + 0.5;
    for (int attempt = 0;
         attempt < 200 * config_.ramps && static_cast<int>(world->ramps.size()) < config_.ramps;
         ++attempt) {
      ramp.x = draw(keep_clear, config_.size_x - keep_clear);
      ramp.y = draw(keep_clear, config_.size_y - keep_clear);
      if (std::hypot(ramp.x - world->start->x, ramp.y - world->start->y) <
          ramp.outerRadius() + 1.0) {
        continue;
      }
      bool clear = true;
      for (const Ramp& other : world->ramps) {
        clear = clear && std::hypot(ramp.x - other.x, ramp.y - other.y) >
                             ramp.outerRadius() + other.outerRadius();
      }
      for (const WorldShape& shape : world->shapes) {
        if (!clear) break;
        if (shape.type != ShapeType::kBox && shape.type != ShapeType::kCylinder) continue;
        clear = footprintDistance(shape, ramp.x, ramp.y) > keep_clear;
      }
      if (clear) world->ramps.push_back(ramp);
    }
  }

  ProceduralWorldConfig config_;
  BlockLayout layout_;
  int leaves_ = 0;
};

}  // namespace

World generateProceduralWorld(const ProceduralWorldConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return Generator(config).run();
}

}  // namespace lidar_active_slam::sim
