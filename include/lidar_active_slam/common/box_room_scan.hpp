#pragma once

#include "lidar_active_slam/common/lidar_scan.hpp"

namespace lidar_active_slam::common {

/// An axis-aligned box room (floor z = 0, walls, ceiling) around a static sensor.
struct BoxRoom {
  double min_x = -10.0;
  double max_x = 10.0;
  double min_y = -6.0;
  double max_y = 6.0;
  double height = 3.0;
};

/// Beam pattern of a spinning LiDAR; the defaults are a VLP-16 at 10 Hz.
struct SpinningLidarPattern {
  int rings = 16;
  double lowest_elevation = -0.261799387799;  ///< rad, -15 deg
  double highest_elevation = 0.261799387799;  ///< rad, +15 deg
  int firings_per_revolution = 1800;          ///< 0.2 deg at 10 Hz
  double period = 0.1;                        ///< s per revolution
  double max_range = 100.0;
};

/// The exact (noise-free) scan of a sensor at (x, y, z) in a box room, computed analytically. Used
/// by the demo and the tests as ground truth for anything that consumes scans; points come ordered
/// by firing, clockwise from +x as a Velodyne spins, with ring and time filled in.
LidarScan scanBoxRoom(const BoxRoom& room, const SpinningLidarPattern& pattern, double sensor_x,
                      double sensor_y, double sensor_z);

/// Range of one ray from the sensor to the room's surfaces, or +inf when it leaves the room.
double boxRoomRange(const BoxRoom& room, double sensor_x, double sensor_y, double sensor_z,
                    double azimuth, double elevation);

}  // namespace lidar_active_slam::common
