// PointCloud2 -> LidarScan for any field layout: the velodyne, rslidar and ouster layouts and
// whatever else the bytes describe (names, types, offsets, counts, steps, endianness, sizes).
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace {

const char* const kNames[] = {
    "x", "y", "z", "intensity", "ring", "time", "timestamp", "t", "reflectivity", "rgb", ""};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using lidar_active_slam::ros_conversions::fromPointCloud2;
  FuzzedDataProvider in(data, size);
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp.fromSec(in.ConsumeFloatingPointInRange<double>(0.0, 1e9));
  const int fields = in.ConsumeIntegralInRange<int>(0, 8);
  for (int i = 0; i < fields; ++i) {
    sensor_msgs::PointField field;
    field.name = kNames[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kNames) - 1)];
    field.datatype = in.ConsumeIntegralInRange<std::uint8_t>(0, 9);
    field.offset = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>()
                                    : in.ConsumeIntegralInRange<std::uint32_t>(0, 40);
    field.count = in.ConsumeIntegralInRange<std::uint32_t>(0, 2);
    if (in.ConsumeBool()) field.count = in.ConsumeIntegral<std::uint32_t>();
    msg.fields.push_back(field);
  }
  msg.is_bigendian = in.ConsumeBool();
  msg.is_dense = in.ConsumeBool();
  msg.point_step = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>()
                                    : in.ConsumeIntegralInRange<std::uint32_t>(0, 48);
  msg.height = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>()
                                : in.ConsumeIntegralInRange<std::uint32_t>(0, 4);
  msg.width = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>()
                               : in.ConsumeIntegralInRange<std::uint32_t>(0, 64);
  msg.row_step =
      in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>() : msg.width * msg.point_step;
  const std::vector<std::uint8_t> bytes = in.ConsumeRemainingBytes<std::uint8_t>();
  msg.data = bytes;

  lidar_active_slam::ros_conversions::CloudConversionConfig config;
  lidar_active_slam::common::LidarScan scan;
  const auto result = fromPointCloud2(msg, config, &scan);
  if (!result.ok) {
    if (result.error.empty()) throw std::logic_error("refused without a reason");
    if (!scan.points.empty()) throw std::logic_error("refused but the scan is not empty");
    return 0;
  }
  for (const auto& p : scan.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw std::logic_error("a non-finite point was let through");
    }
    if (!std::isfinite(p.intensity) || !std::isfinite(p.time)) {
      throw std::logic_error("a non-finite intensity or time was let through");
    }
  }
  // What comes out goes back in unchanged in size.
  lidar_active_slam::common::LidarScan again;
  if (!fromPointCloud2(lidar_active_slam::ros_conversions::toPointCloud2(scan), config, &again)
           .ok ||
      again.points.size() != scan.points.size()) {
    throw std::logic_error("the round trip lost points");
  }
  return 0;
}
