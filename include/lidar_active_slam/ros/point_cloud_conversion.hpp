#pragma once

#include <string>

#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/common/lidar_scan.hpp"

namespace lidar_active_slam::ros_conversions {

/// How to read clouds whose driver gives no per-point time.
struct CloudConversionConfig {
  double scan_period = 0.1;  ///< s per revolution, for azimuth-derived point times
  bool clockwise = true;     ///< Velodyne and most spinning LiDARs turn clockwise seen from above
};

/// Where the point times of a converted cloud came from.
enum class TimeSource {
  kRelativeSeconds,      ///< velodyne_pointcloud: "time" float32/float64, s from the scan stamp
  kAbsoluteSeconds,      ///< rslidar: "timestamp" float64, absolute s, made relative to the stamp
  kRelativeNanoseconds,  ///< ouster: "t" uint32, ns from the scan stamp
  kAzimuth,              ///< no time field: the fraction of a revolution since the first point
};

/// What fromPointCloud2 did: ok, or a sentence saying why the message was refused.
struct CloudConversionResult {
  bool ok = false;
  std::string error;
  /// Points left out whose x, y, z or time is NaN or infinite as a float (a FLOAT64 beyond float
  /// range included).
  std::size_t dropped_nonfinite = 0;
  /// Points kept whose intensity was NaN or infinite as a float: their intensity is 0.
  std::size_t invalid_intensity = 0;
  TimeSource time_source = TimeSource::kAzimuth;
};

/// Reads any PointCloud2 with float x, y, z (any point step, padding, endianness, organised or not)
/// into scan. Optional fields: intensity (any numeric type), ring (any integer type), and one of
/// the time layouts of TimeSource. On error scan is left empty and result.error says why.
CloudConversionResult fromPointCloud2(const sensor_msgs::PointCloud2& msg,
                                      const CloudConversionConfig& config, common::LidarScan* scan);

/// The velodyne_pointcloud layout: x y z intensity (float32), ring (uint16), time (float32 s).
sensor_msgs::PointCloud2 toPointCloud2(const common::LidarScan& scan);

}  // namespace lidar_active_slam::ros_conversions
