#pragma once

#include <array>
#include <string>

#include "lidar_active_slam/encoding/depth_image.hpp"
#include "lidar_active_slam/encoding/depth_image_view.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam::ros_conversions {

/// How depth_image_node takes the sweep's own motion out before encoding (lio::deskewWithImu).
struct DepthDeskewParams {
  /// "none": the cloud is encoded as it comes (already de-skewed, or a raw sweep left smeared);
  /// "imu": the raw sweep is de-skewed with the gyro (and the odometry's velocity) on arrival.
  std::string mode = "none";
  std::string imu_topic = "/imu/data";
  /// nav_msgs/Odometry whose twist (base frame) gives the translation; "" = rotation only.
  std::string odometry_topic;
  double odometry_max_age = 0.5;  ///< s between the odometry's stamp and the sweep; older: unused
  double max_imu_gap = 0.05;      ///< s, see lio::ImuDeskewConfig
  double imu_buffer = 1.0;        ///< s of IMU readings kept
  std::array<double, 3> lidar_in_imu_xyz{0.0, 0.0, 0.0};  ///< m
  std::array<double, 3> lidar_in_imu_rpy{0.0, 0.0, 0.0};  ///< rad
  std::array<double, 3> imu_in_base_rpy{0.0, 0.0, 0.0};   ///< rad, turns the odometry's velocity
  bool enabled() const { return mode == "imu"; }
};

/// Everything depth_image_node reads from its parameters.
struct DepthImageNodeConfig {
  std::string input_topic = "/velodyne_points";
  std::string output_topic = "/active_slam/depth_image";
  /// mono8 picture of the image for people (rviz); "" = not published.
  std::string view_topic = "/active_slam/depth_image_view";
  encoding::DepthViewConfig view;
  double input_silence_warning = 3.0;  ///< s without a cloud before the node says so
  encoding::DepthImageConfig encoder;
  CloudConversionConfig cloud;
  DepthDeskewParams deskew;
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
DepthImageNodeConfig loadDepthImageNodeConfig(const ParamReader& params);

}  // namespace lidar_active_slam::ros_conversions
