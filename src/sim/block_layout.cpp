#include "lidar_active_slam/sim/block_layout.hpp"

#include <algorithm>
#include <cmath>

namespace lidar_active_slam::sim {

BlockLayout::BlockLayout(std::uint64_t seed, double size_x, double size_y, Walls walls)
    : rng_(seed), size_x_(size_x), size_y_(size_y), walls_(walls) {}

double BlockLayout::uniform(double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng_);
}

void BlockLayout::split(double block_min, double block_max, double corridor_width,
                        const std::function<void(const Rect&)>& leaf) {
  if (std::max(size_x_, size_y_) <= block_max) {
    // Too small to split: one block beside a corridor strip along the south side, so that the
    // start and the people have a corridor too.
    corridors_.push_back({0.0, 0.0, size_x_, corridor_width});
    leaf(Rect{0.0, corridor_width, size_x_, size_y_});
    return;
  }
  split(Rect{0.0, 0.0, size_x_, size_y_}, block_min, block_max, corridor_width, leaf);
}

void BlockLayout::split(const Rect& block, double block_min, double block_max,
                        double corridor_width, const std::function<void(const Rect&)>& leaf) {
  const double w = block.x1 - block.x0;
  const double h = block.y1 - block.y0;
  if (std::max(w, h) <= block_max) {
    leaf(block);
    return;
  }
  const double gap = corridor_width;
  const bool along_x = w >= h;
  const double length = along_x ? w : h;
  const double low = std::max(block_min, 0.3 * length);
  const double cut = uniform(low, std::max(low, length - gap - low));
  if (along_x) {
    corridors_.push_back({block.x0 + cut, block.y0, block.x0 + cut + gap, block.y1});
    split(Rect{block.x0, block.y0, block.x0 + cut, block.y1}, block_min, block_max, gap, leaf);
    split(Rect{block.x0 + cut + gap, block.y0, block.x1, block.y1}, block_min, block_max, gap,
          leaf);
  } else {
    corridors_.push_back({block.x0, block.y0 + cut, block.x1, block.y0 + cut + gap});
    split(Rect{block.x0, block.y0, block.x1, block.y0 + cut}, block_min, block_max, gap, leaf);
    split(Rect{block.x0, block.y0 + cut + gap, block.x1, block.y1}, block_min, block_max, gap,
          leaf);
  }
}

void BlockLayout::wall(const std::string& name, double ax, double ay, double bx, double by,
                       double from, double to, World* world) const {
  const double length = std::hypot(bx - ax, by - ay);
  if (to - from < 0.05) return;
  const double ux = (bx - ax) / length;
  const double uy = (by - ay) / length;
  const double mid = 0.5 * (from + to);
  world->addBox(name, ax + ux * mid, ay + uy * mid, std::atan2(uy, ux), to - from, walls_.thickness,
                walls_.height);
}

double BlockLayout::wallWithDoor(const std::string& name, double ax, double ay, double bx,
                                 double by, double door_width, double end_margin, World* world) {
  const double length = std::hypot(bx - ax, by - ay);
  const double centre =
      uniform(0.5 * door_width + end_margin, length - 0.5 * door_width - end_margin);
  wall(name + "_a", ax, ay, bx, by, 0.0, centre - 0.5 * door_width, world);
  wall(name + "_b", ax, ay, bx, by, centre + 0.5 * door_width, length, world);
  return centre;
}

void BlockLayout::outerWalls(World* world) const {
  const double t = walls_.thickness;
  const double sx = size_x_;
  const double sy = size_y_;
  wall("outer_south", -t, -0.5 * t, sx + t, -0.5 * t, 0.0, sx + 2 * t, world);
  wall("outer_north", -t, sy + 0.5 * t, sx + t, sy + 0.5 * t, 0.0, sx + 2 * t, world);
  wall("outer_west", -0.5 * t, 0.0, -0.5 * t, sy, 0.0, sy, world);
  wall("outer_east", sx + 0.5 * t, 0.0, sx + 0.5 * t, sy, 0.0, sy, world);
}

void BlockLayout::corridorPeople(int count, World* world) const {
  for (int i = 0; i < count && !corridors_.empty(); ++i) {
    const std::size_t first = corridors_.size() > 1 ? 1 : 0;
    const std::size_t index = first + static_cast<std::size_t>(i) % (corridors_.size() - first);
    const Rect& c = corridors_[index];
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

Pose2 BlockLayout::startInFirstCorridor() {
  const Rect first = corridors_.empty() ? Rect{0.0, 0.0, size_x_, size_y_} : corridors_.front();
  return Pose2{0.5 * (first.x0 + first.x1), 0.5 * (first.y0 + first.y1), uniform(-M_PI, M_PI)};
}

void BlockLayout::centreOnOrigin(World* world) const {
  const Eigen::Vector3d shift(-0.5 * size_x_, -0.5 * size_y_, 0.0);
  for (WorldShape& shape : world->shapes) {
    if (shape.type != ShapeType::kPlane) shape.pose.pretranslate(shift);
  }
  if (world->start) {
    world->start->x += shift.x();
    world->start->y += shift.y();
  }
  for (PedestrianRoute& route : world->pedestrians) {
    for (Eigen::Vector2d& p : route.waypoints) p += shift.head<2>();
  }
  for (Ramp& ramp : world->ramps) {
    ramp.x += shift.x();
    ramp.y += shift.y();
  }
}

}  // namespace lidar_active_slam::sim
