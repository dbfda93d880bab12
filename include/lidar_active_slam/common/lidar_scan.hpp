#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lidar_active_slam::common {

/// Ring value of a point whose sensor did not report one.
constexpr std::uint16_t kNoRing = 0xFFFF;

/// One LiDAR return in the sensor frame (metres), with its beam and its time since the scan stamp.
struct LidarPoint {
  float x = 0.0F;
  float y = 0.0F;
  float z = 0.0F;
  float intensity = 0.0F;
  float time =
      0.0F;  ///< seconds after LidarScan::stamp; may be negative for drivers that stamp late
  std::uint16_t ring = kNoRing;  ///< 0 = lowest beam, as velodyne_pointcloud numbers them
};

/// One sweep of a spinning LiDAR: the internal cloud every module consumes.
struct LidarScan {
  double stamp = 0.0;  ///< seconds (ROS time) of the scan start
  std::string frame_id;
  bool has_ring = false;  ///< every point carries its beam index
  bool has_time = false;  ///< point times came from the sensor, not from the azimuth
  std::vector<LidarPoint> points;
};

}  // namespace lidar_active_slam::common
