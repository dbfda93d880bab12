#include "lidar_active_slam/ros/sim_params.hpp"

#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::ros_conversions {

namespace {

void readVector(const ParamReader& params, const std::string& prefix, Eigen::Vector3d* value) {
  params.get(prefix + "_x", &value->x());
  params.get(prefix + "_y", &value->y());
  params.get(prefix + "_z", &value->z());
}

}  // namespace

SimNodeConfig loadSimNodeConfig(const ParamReader& params) {
  SimNodeConfig config;
  sim::SimConfig& s = config.sim;
  params.get("physics_rate", &s.physics_rate);
  params.get("cylinder_segments", &s.cylinder_segments);
  params.get("add_ground_plane", &s.add_ground_plane);

  sim::DriveConfig& d = s.drive;
  params.get("max_linear_speed", &d.max_linear_speed);
  params.get("max_angular_speed", &d.max_angular_speed);
  params.get("max_linear_acceleration", &d.max_linear_acceleration);
  params.get("max_angular_acceleration", &d.max_angular_acceleration);
  params.get("max_wheel_speed", &d.max_wheel_speed);
  params.get("track_width", &d.track_width);
  params.get("skid_factor", &d.skid_factor);
  params.get("command_timeout", &d.command_timeout);

  sim::LidarConfig& l = s.lidar;
  params.get("lidar_rings", &l.rings);
  params.get("lidar_lowest_elevation", &l.lowest_elevation);
  params.get("lidar_highest_elevation", &l.highest_elevation);
  params.get("lidar_firings_per_revolution", &l.firings_per_revolution);
  params.get("lidar_rate", &l.rate);
  params.get("lidar_min_range", &l.min_range);
  params.get("lidar_max_range", &l.max_range);
  params.get("lidar_range_noise_stddev", &l.range_noise_stddev);
  readVector(params, "lidar_mount", &l.mount_xyz);
  params.get("lidar_body_occlusion", &l.body_occlusion);

  sim::ChassisConfig& c = s.chassis;
  params.get("chassis_motion", &c.enabled);
  params.get("chassis_vibration_roll", &c.vibration_roll);
  params.get("chassis_vibration_pitch", &c.vibration_pitch);
  params.get("chassis_vibration_heave", &c.vibration_heave);
  params.get("chassis_vibration_speed", &c.vibration_speed);
  params.get("chassis_bump_spacing", &c.bump_spacing);
  params.get("chassis_bump_height", &c.bump_height);
  params.get("chassis_bump_radius", &c.bump_radius);

  sim::ImuConfig& i = s.imu;
  params.get("imu_rate", &i.rate);
  params.get("imu_accel_noise_density", &i.accel_noise_density);
  params.get("imu_gyro_noise_density", &i.gyro_noise_density);
  params.get("imu_accel_bias_random_walk", &i.accel_bias_random_walk);
  params.get("imu_gyro_bias_random_walk", &i.gyro_bias_random_walk);
  params.get("imu_accel_bias_initial_stddev", &i.accel_bias_initial_stddev);
  params.get("imu_gyro_bias_initial_stddev", &i.gyro_bias_initial_stddev);
  params.get("imu_gravity", &i.gravity);
  readVector(params, "imu_mount", &i.mount_xyz);
  params.get("imu_mount_roll", &i.mount_rpy.x());
  params.get("imu_mount_pitch", &i.mount_rpy.y());
  params.get("imu_mount_yaw", &i.mount_rpy.z());

  sim::WorldSource& w = config.world;
  params.get("world_type", &w.type);
  params.get("world_file", &w.file);
  params.get("model_path", &w.model_path);
  params.get("wall_height", &w.wall_height);
  params.get("pedestrians_file", &w.pedestrians_file);
  sim::ProceduralWorldConfig& p = w.procedural;
  params.get("procedural_size_x", &p.size_x);
  params.get("procedural_size_y", &p.size_y);
  int procedural_seed = static_cast<int>(p.seed);
  params.get("procedural_seed", &procedural_seed);
  params.get("procedural_open_fraction", &p.open_fraction);
  params.get("procedural_room_clutter", &p.room_clutter);
  params.get("procedural_open_clutter", &p.open_clutter);
  params.get("procedural_pedestrians", &p.pedestrians);
  params.get("procedural_ramps", &p.ramps);
  params.get("procedural_ramp_height", &p.ramp_height);

  params.get("use_world_start", &config.use_world_start);
  params.get("start_x", &config.start.x);
  params.get("start_y", &config.start.y);
  params.get("start_yaw", &config.start.yaw);
  int seed = static_cast<int>(config.seed);
  params.get("seed", &seed);
  params.get("real_time_factor", &config.real_time_factor);
  params.get("odom_rate", &config.odom_rate);
  params.get("world_frame", &config.world_frame);
  params.get("base_frame", &config.base_frame);
  params.get("lidar_frame", &config.lidar_frame);
  params.get("imu_frame", &config.imu_frame);
  params.get("ground_truth_stem", &config.ground_truth_stem);
  params.get("publish_tf", &config.publish_tf);

  if (procedural_seed < 0) throw std::invalid_argument("procedural_seed must be >= 0");
  if (seed < 0) throw std::invalid_argument("seed must be >= 0");
  p.seed = static_cast<std::uint64_t>(procedural_seed);
  config.seed = static_cast<std::uint64_t>(seed);
  for (const std::string& why : {s.validate(), w.validate()}) {
    if (!why.empty()) throw std::invalid_argument(why);
  }
  if (!std::isfinite(config.real_time_factor) || config.real_time_factor < 0.0) {
    throw std::invalid_argument(common::badValue("real_time_factor", config.real_time_factor,
                                                 "must be >= 0 (0 = as fast as possible)"));
  }
  const double ticks_per_odom = s.physics_rate / config.odom_rate;
  if (!(config.odom_rate > 0.0) || std::fabs(ticks_per_odom - std::round(ticks_per_odom)) > 1e-9) {
    throw std::invalid_argument(
        common::badValue("odom_rate", config.odom_rate, "must divide physics_rate"));
  }
  if (!std::isfinite(config.start.x) || !std::isfinite(config.start.y) ||
      !std::isfinite(config.start.yaw)) {
    throw std::invalid_argument("start_x, start_y, start_yaw must be finite");
  }
  for (const std::string* frame :
       {&config.world_frame, &config.base_frame, &config.lidar_frame, &config.imu_frame}) {
    if (frame->empty()) throw std::invalid_argument("a frame id parameter is empty");
  }
  if (config.world_frame == config.base_frame) {
    throw std::invalid_argument("world_frame and base_frame are both '" + config.world_frame +
                                "': a transform needs two frames");
  }
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
