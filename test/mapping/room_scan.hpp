// A VLP-16 scan of a box room moved into the map frame, for the mapping tests.
#pragma once

#include <vector>

#include "lidar_active_slam/common/box_room_scan.hpp"

namespace lidar_active_slam::mapping::testing {

inline std::vector<common::LidarPoint> roomScanInMap(const common::BoxRoom& room, double x,
                                                     double y, double z) {
  std::vector<common::LidarPoint> points =
      common::scanBoxRoom(room, common::SpinningLidarPattern{}, x, y, z).points;
  for (common::LidarPoint& p : points) {
    p.x = static_cast<float>(p.x + x);
    p.y = static_cast<float>(p.y + y);
    p.z = static_cast<float>(p.z + z);
  }
  return points;
}

}  // namespace lidar_active_slam::mapping::testing
