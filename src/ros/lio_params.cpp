#include "lidar_active_slam/ros/lio_params.hpp"

#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/ros/cloud_conversion_params.hpp"

namespace lidar_active_slam::ros_conversions {

namespace {
void getVector(const ParamReader& params, const std::string& prefix, const char* const names[3],
               Eigen::Vector3d* v) {
  for (int i = 0; i < 3; ++i) params.get(prefix + names[i], &(*v)(i));
}
}  // namespace

void loadLioConfig(const ParamReader& params, lio::LioConfig* c) {
  params.get("min_range", &c->min_range);
  params.get("max_range", &c->max_range);
  params.get("scan_period", &c->scan_period);
  params.get("clockwise", &c->clockwise);
  params.get("rings", &c->rings);
  params.get("lowest_elevation", &c->lowest_elevation);
  params.get("highest_elevation", &c->highest_elevation);
  params.get("plane_voxel_size", &c->plane_voxel_size);
  params.get("edge_voxel_size", &c->edge_voxel_size);
  params.get("sectors", &c->sectors);
  params.get("edges_per_sector", &c->edges_per_sector);
  params.get("edge_curvature", &c->edge_curvature);
  params.get("plane_curvature", &c->plane_curvature);
  params.get("all_points_planar", &c->all_points_planar);
  static const char* const xyz[3] = {"x", "y", "z"};
  static const char* const rpy[3] = {"roll", "pitch", "yaw"};
  getVector(params, "lidar_in_imu_", xyz, &c->lidar_in_imu_xyz);
  getVector(params, "lidar_in_imu_", rpy, &c->lidar_in_imu_rpy);
  getVector(params, "imu_in_base_", xyz, &c->imu_in_base_xyz);
  getVector(params, "imu_in_base_", rpy, &c->imu_in_base_rpy);
  params.get("use_imu", &c->use_imu);
  params.get("accel_noise_density", &c->imu_noise.accel_noise_density);
  params.get("gyro_noise_density", &c->imu_noise.gyro_noise_density);
  params.get("accel_bias_random_walk", &c->imu_noise.accel_bias_random_walk);
  params.get("gyro_bias_random_walk", &c->imu_noise.gyro_bias_random_walk);
  params.get("gravity", &c->gravity);
  params.get("max_imu_gap", &c->max_imu_gap);
  params.get("init_duration", &c->init_duration);
  params.get("init_max_gyro", &c->init_max_gyro);
  params.get("init_max_accel_stddev", &c->init_max_accel_stddev);
  params.get("reintegrate_accel_bias", &c->reintegrate_accel_bias);
  params.get("reintegrate_gyro_bias", &c->reintegrate_gyro_bias);
  params.get("window_size", &c->window_size);
  params.get("prior_velocity_sigma", &c->prior_velocity_sigma);
  params.get("prior_accel_bias_sigma", &c->prior_accel_bias_sigma);
  params.get("prior_gyro_bias_sigma", &c->prior_gyro_bias_sigma);
  params.get("old_frame_matches", &c->old_frame_matches);
  params.get("solver_iterations", &c->solver_iterations);
  params.get("association_rounds", &c->association_rounds);
  params.get("huber_loss", &c->huber_loss);
  params.get("max_plane_distance", &c->max_plane_distance);
  params.get("max_plane_residual", &c->max_plane_residual);
  params.get("plane_thickness", &c->plane_thickness);
  params.get("neighbours", &c->neighbours);
  params.get("lidar_sigma", &c->lidar_sigma);
  params.get("ground_constraint", &c->ground_constraint);
  params.get("ground_height_sigma", &c->ground_height_sigma);
  params.get("ground_tilt_sigma", &c->ground_tilt_sigma);
  params.get("degeneracy_eigenvalue", &c->degeneracy_eigenvalue);
  params.get("max_speed", &c->max_speed);
  params.get("max_accel_bias", &c->max_accel_bias);
  params.get("max_gyro_bias", &c->max_gyro_bias);
  params.get("map_voxel_size", &c->map_voxel_size);
  params.get("map_points_per_voxel", &c->map_points_per_voxel);
  params.get("map_radius", &c->map_radius);
  params.get("global_map_voxel_size", &c->global_map_voxel_size);
  const std::string error = c->validate();
  if (!error.empty()) throw std::invalid_argument(error);
}

LioNodeConfig loadLioNodeConfig(const ParamReader& params) {
  LioNodeConfig config;
  params.get("cloud_topic", &config.cloud_topic);
  params.get("imu_topic", &config.imu_topic);
  params.get("reset_topic", &config.reset_topic);
  params.get("odom_frame", &config.odom_frame);
  params.get("base_frame", &config.base_frame);
  params.get("publish_tf", &config.publish_tf);
  params.get("map_publish_period", &config.map_publish_period);
  params.get("path_max_poses", &config.path_max_poses);
  params.get("imu_wait", &config.imu_wait);
  params.get("skip_when_behind", &config.skip_when_behind);
  params.get("map_save_path", &config.map_save_path);
  params.get("trajectory_path", &config.trajectory_path);
  config.cloud = loadCloudConversionConfig(params);  // scan_period, clockwise: as every node
  loadLioConfig(params, &config.lio);
  if (config.imu_topic.empty()) config.lio.use_imu = false;
  if (config.cloud_topic.empty()) throw std::invalid_argument("cloud_topic is empty");
  if (config.odom_frame.empty() || config.base_frame.empty())
    throw std::invalid_argument("odom_frame and base_frame must be set");
  if (!(config.map_publish_period > 0.0))
    throw std::invalid_argument(
        common::badValue("map_publish_period", config.map_publish_period, "must be > 0"));
  if (config.path_max_poses < 1)
    throw std::invalid_argument(
        common::badValue("path_max_poses", config.path_max_poses, "must be >= 1"));
  if (!(config.imu_wait >= 0.0 && config.imu_wait <= 1.0))
    throw std::invalid_argument(
        common::badValue("imu_wait", config.imu_wait, "must be in [0, 1] s"));
  return config;
}

lio::ImuSample fromImuMessage(const sensor_msgs::Imu& msg) {
  lio::ImuSample s;
  s.stamp = msg.header.stamp.toSec();
  s.accel = Eigen::Vector3d(msg.linear_acceleration.x, msg.linear_acceleration.y,
                            msg.linear_acceleration.z);
  s.gyro = Eigen::Vector3d(msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z);
  return s;
}

}  // namespace lidar_active_slam::ros_conversions
