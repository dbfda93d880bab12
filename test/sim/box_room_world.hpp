#pragma once

#include <memory>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim::testing {

/// The common::BoxRoom as six boxes whose inner faces are the room's floor, ceiling and walls.
inline std::shared_ptr<World> boxRoomWorld(const common::BoxRoom& room) {
  auto world = std::make_shared<World>();
  const double t = 0.5;
  const double cx = 0.5 * (room.min_x + room.max_x);
  const double cy = 0.5 * (room.min_y + room.max_y);
  const double sx = room.max_x - room.min_x + 2 * t;
  const double sy = room.max_y - room.min_y + 2 * t;
  world->addBox("floor", cx, cy, 0.0, sx, sy, t, -t);
  world->addBox("ceiling", cx, cy, 0.0, sx, sy, t, room.height);
  world->addBox("wall_west", room.min_x - 0.5 * t, cy, 0.0, t, sy, room.height + 2 * t, -t);
  world->addBox("wall_east", room.max_x + 0.5 * t, cy, 0.0, t, sy, room.height + 2 * t, -t);
  world->addBox("wall_south", cx, room.min_y - 0.5 * t, 0.0, sx, t, room.height + 2 * t, -t);
  world->addBox("wall_north", cx, room.max_y + 0.5 * t, 0.0, sx, t, room.height + 2 * t, -t);
  return world;
}

}  // namespace lidar_active_slam::sim::testing
