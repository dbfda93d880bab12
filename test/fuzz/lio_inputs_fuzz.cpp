// LIO inputs as lio_node receives them: IMU messages and clouds in any order, stamps that repeat,
// go back or leap ahead, non-finite or huge readings, clouds with corrupted points and point
// times, all through the node's own conversions (fromImuMessage, fromPointCloud2 with the node's
// shipped settings) into the estimator. Every input must be refused (counted) or processed.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/lio/lio_estimator.hpp"
#include "lidar_active_slam/ros/lio_params.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace {

using lidar_active_slam::common::LidarScan;

// A sparse VLP-16 sweep (16 x 180 points) of a box room: real structure at a fuzzing speed.
const LidarScan& roomScan() {
  static const LidarScan scan = [] {
    lidar_active_slam::common::SpinningLidarPattern pattern;
    pattern.firings_per_revolution = 180;
    return lidar_active_slam::common::scanBoxRoom(lidar_active_slam::common::BoxRoom{}, pattern,
                                                  0.5, -0.3, 0.4);
  }();
  return scan;
}

double value(FuzzedDataProvider& in, double usual) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return in.ConsumeFloatingPoint<double>();
    case 3:
      return usual + in.ConsumeFloatingPointInRange<double>(-50.0, 50.0);
    default:
      return usual + in.ConsumeFloatingPointInRange<double>(-0.05, 0.05);
  }
}

// The next stamp: mostly 5 ms (IMU) or 0.1 s (sweep) on, sometimes repeated, back or far ahead;
// whatever a uint32 sec / nsec pair of a message can hold.
ros::Time nextStamp(FuzzedDataProvider& in, double* t, double usual_step) {
  switch (in.ConsumeIntegralInRange<int>(0, 9)) {
    case 0:
      break;  // the same stamp again
    case 1:
      *t -= in.ConsumeFloatingPointInRange<double>(0.0, 50.0);
      break;
    case 2:
      *t += in.ConsumeFloatingPointInRange<double>(0.0, 1e6);
      break;
    case 3: {
      ros::Time raw;  // straight from the wire: nsec may be over a second
      raw.sec = in.ConsumeIntegral<std::uint32_t>();
      raw.nsec = in.ConsumeIntegral<std::uint32_t>();
      return raw;
    }
    default:
      *t += usual_step;
  }
  *t = std::min(std::max(*t, 1.0), 4.0e9);
  return ros::Time(*t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace conv = lidar_active_slam::ros_conversions;
  FuzzedDataProvider in(data, size);
  const conv::LioNodeConfig node;  // the defaults config/lio.yaml ships
  lidar_active_slam::lio::LioEstimator estimator(node.lio);
  double t = 100.0;
  for (int event = 0; event < 64 && in.remaining_bytes() > 0; ++event) {
    const int kind = in.ConsumeIntegralInRange<int>(0, 15);
    if (kind == 0) {
      estimator.reset();  // an episode reset
    } else if (kind < 12) {
      // A burst of IMU readings at 200 Hz (at rest, or turning and accelerating by what the bytes
      // say), one of them (or its stamp) faulty when the bytes say so.
      const int count = in.ConsumeIntegralInRange<int>(1, 60);
      const int faulty = in.ConsumeIntegralInRange<int>(-1, count - 1);
      const double ax = in.ConsumeFloatingPointInRange<double>(-2.0, 2.0);
      const double wz = in.ConsumeFloatingPointInRange<double>(-1.0, 1.0);
      for (int i = 0; i < count; ++i) {
        sensor_msgs::Imu msg;
        const bool fault = i == faulty;
        msg.header.stamp = fault ? nextStamp(in, &t, 0.005) : ros::Time(t += 0.005);
        msg.linear_acceleration.x = fault ? value(in, ax) : ax;
        msg.linear_acceleration.y = 0.01 * std::sin(i);
        msg.linear_acceleration.z = fault ? value(in, 9.81) : 9.81;
        msg.angular_velocity.x = fault ? value(in, 0.0) : 0.0;
        msg.angular_velocity.y = 0.001 * std::cos(i);
        msg.angular_velocity.z = fault ? value(in, wz) : wz;
        estimator.addImu(conv::fromImuMessage(msg));
      }
    } else {
      LidarScan scan = roomScan();
      scan.has_time = in.ConsumeBool();
      const int corrupted = in.ConsumeIntegralInRange<int>(0, 8);
      for (int i = 0; i < corrupted; ++i) {
        auto& p = scan.points[in.ConsumeIntegralInRange<std::size_t>(0, scan.points.size() - 1)];
        p.x = static_cast<float>(value(in, p.x));
        p.y = static_cast<float>(value(in, p.y));
        p.z = static_cast<float>(value(in, p.z));
        p.time = static_cast<float>(value(in, p.time));
      }
      if (in.ConsumeIntegralInRange<int>(0, 7) == 0) {
        scan.points.resize(in.ConsumeIntegralInRange<std::size_t>(0, scan.points.size()));
      }
      sensor_msgs::PointCloud2 msg = conv::toPointCloud2(scan);
      msg.header.stamp = nextStamp(in, &t, 0.1);
      LidarScan converted;
      const conv::CloudConversionResult result = conv::fromPointCloud2(msg, node.cloud, &converted);
      if (!result.ok) {
        if (result.error.empty()) throw std::logic_error("cloud refused without a reason");
        continue;
      }
      if (converted.points.empty()) continue;  // lio_node skips it, counted
      const auto processed = estimator.processScan(converted);
      if (processed.status != lidar_active_slam::lio::ScanStatus::kInitialising &&
          processed.status != lidar_active_slam::lio::ScanStatus::kRejected &&
          !processed.base_pose.matrix().allFinite()) {
        throw std::logic_error("a non-finite pose was published");
      }
    }
  }
  return 0;
}
