#include "lidar_active_slam/common/box_room_scan.hpp"

#include <cmath>
#include <limits>

namespace lidar_active_slam::common {

double boxRoomRange(const BoxRoom& room, double sensor_x, double sensor_y, double sensor_z,
                    double azimuth, double elevation) {
  const double dx = std::cos(elevation) * std::cos(azimuth);
  const double dy = std::cos(elevation) * std::sin(azimuth);
  const double dz = std::sin(elevation);
  double range = std::numeric_limits<double>::infinity();
  // The sensor is inside the box, so the exit distance is the smallest positive slab distance.
  const auto exit_distance = [&range](double origin, double direction, double low, double high) {
    if (direction > 1e-12) {
      range = std::min(range, (high - origin) / direction);
    } else if (direction < -1e-12) {
      range = std::min(range, (low - origin) / direction);
    }
  };
  exit_distance(sensor_x, dx, room.min_x, room.max_x);
  exit_distance(sensor_y, dy, room.min_y, room.max_y);
  exit_distance(sensor_z, dz, 0.0, room.height);
  return range;
}

LidarScan scanBoxRoom(const BoxRoom& room, const SpinningLidarPattern& pattern, double sensor_x,
                      double sensor_y, double sensor_z) {
  LidarScan scan;
  scan.frame_id = "velodyne";
  scan.has_ring = true;
  scan.has_time = true;
  scan.points.reserve(static_cast<std::size_t>(pattern.rings * pattern.firings_per_revolution));
  const double ring_step =
      pattern.rings > 1
          ? (pattern.highest_elevation - pattern.lowest_elevation) / (pattern.rings - 1)
          : 0.0;
  for (int firing = 0; firing < pattern.firings_per_revolution; ++firing) {
    const double fraction = static_cast<double>(firing) / pattern.firings_per_revolution;
    const double azimuth = -2.0 * M_PI * fraction;  // clockwise seen from above
    for (int ring = 0; ring < pattern.rings; ++ring) {
      const double elevation = pattern.lowest_elevation + ring * ring_step;
      const double range = boxRoomRange(room, sensor_x, sensor_y, sensor_z, azimuth, elevation);
      if (!(range <= pattern.max_range)) {
        continue;
      }
      LidarPoint point;
      point.x = static_cast<float>(range * std::cos(elevation) * std::cos(azimuth));
      point.y = static_cast<float>(range * std::cos(elevation) * std::sin(azimuth));
      point.z = static_cast<float>(range * std::sin(elevation));
      point.intensity = 100.0F;
      point.time = static_cast<float>(fraction * pattern.period);
      point.ring = static_cast<std::uint16_t>(ring);
      scan.points.push_back(point);
    }
  }
  return scan;
}

}  // namespace lidar_active_slam::common
