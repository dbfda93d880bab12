#include "lidar_active_slam/lio/lio_config.hpp"

#include <cmath>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::lio {

namespace {
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }
}  // namespace

std::string LioConfig::validate() const {
  using common::badValue;
  if (!(min_range >= 0.0)) return badValue("min_range", min_range, "must be >= 0");
  if (!(max_range > min_range)) return badValue("max_range", max_range, "must exceed min_range");
  if (!(scan_period > 0.0 && scan_period <= 1.0))
    return badValue("scan_period", scan_period, "must be in (0, 1] s");
  if (rings < 1 || rings > 256) return badValue("rings", rings, "must be in 1 .. 256");
  if (!(highest_elevation > lowest_elevation) || std::abs(lowest_elevation) > M_PI_2 ||
      std::abs(highest_elevation) > M_PI_2)
    return badValue("highest_elevation", highest_elevation,
                    "must exceed lowest_elevation, both within +-pi/2");
  if (!(plane_voxel_size > 0.0))
    return badValue("plane_voxel_size", plane_voxel_size, "must be > 0");
  if (!(edge_voxel_size > 0.0)) return badValue("edge_voxel_size", edge_voxel_size, "must be > 0");
  if (sectors < 1 || sectors > 64) return badValue("sectors", sectors, "must be in 1 .. 64");
  if (edges_per_sector < 0) return badValue("edges_per_sector", edges_per_sector, "must be >= 0");
  if (!(edge_curvature > plane_curvature && plane_curvature > 0.0))
    return badValue("edge_curvature", edge_curvature,
                    "must exceed plane_curvature, which must be > 0");
  if (!finite(lidar_in_imu_xyz) || !finite(lidar_in_imu_rpy) || !finite(imu_in_base_xyz) ||
      !finite(imu_in_base_rpy))
    return "extrinsics: every value must be finite";
  if (!(imu_noise.accel_noise_density > 0.0))
    return badValue("accel_noise_density", imu_noise.accel_noise_density, "must be > 0");
  if (!(imu_noise.gyro_noise_density > 0.0))
    return badValue("gyro_noise_density", imu_noise.gyro_noise_density, "must be > 0");
  if (!(imu_noise.accel_bias_random_walk > 0.0))
    return badValue("accel_bias_random_walk", imu_noise.accel_bias_random_walk, "must be > 0");
  if (!(imu_noise.gyro_bias_random_walk > 0.0))
    return badValue("gyro_bias_random_walk", imu_noise.gyro_bias_random_walk, "must be > 0");
  if (!(gravity > 9.0 && gravity < 10.5)) return badValue("gravity", gravity, "must be 9 .. 10.5");
  if (!(max_imu_gap > 0.0)) return badValue("max_imu_gap", max_imu_gap, "must be > 0");
  if (!(init_duration > 0.0 && init_duration <= 10.0))
    return badValue("init_duration", init_duration, "must be in (0, 10] s");
  if (!(init_max_gyro > 0.0)) return badValue("init_max_gyro", init_max_gyro, "must be > 0");
  if (!(init_max_accel_stddev > 0.0))
    return badValue("init_max_accel_stddev", init_max_accel_stddev, "must be > 0");
  if (!(reintegrate_accel_bias > 0.0))
    return badValue("reintegrate_accel_bias", reintegrate_accel_bias, "must be > 0");
  if (!(reintegrate_gyro_bias > 0.0))
    return badValue("reintegrate_gyro_bias", reintegrate_gyro_bias, "must be > 0");
  if (window_size < 2 || window_size > 20)
    return badValue("window_size", window_size, "must be in 2 .. 20");
  if (!(prior_velocity_sigma > 0.0))
    return badValue("prior_velocity_sigma", prior_velocity_sigma, "must be > 0");
  if (!(prior_accel_bias_sigma > 0.0))
    return badValue("prior_accel_bias_sigma", prior_accel_bias_sigma, "must be > 0");
  if (!(prior_gyro_bias_sigma > 0.0))
    return badValue("prior_gyro_bias_sigma", prior_gyro_bias_sigma, "must be > 0");
  if (old_frame_matches < 10)
    return badValue("old_frame_matches", old_frame_matches, "must be >= 10");
  if (solver_iterations < 1)
    return badValue("solver_iterations", solver_iterations, "must be >= 1");
  if (association_rounds < 1)
    return badValue("association_rounds", association_rounds, "must be >= 1");
  if (!(huber_loss > 0.0)) return badValue("huber_loss", huber_loss, "must be > 0");
  if (!(max_plane_distance > 0.0))
    return badValue("max_plane_distance", max_plane_distance, "must be > 0");
  if (!(max_plane_residual > 0.0))
    return badValue("max_plane_residual", max_plane_residual, "must be > 0");
  if (!(plane_thickness > 0.0)) return badValue("plane_thickness", plane_thickness, "must be > 0");
  if (neighbours < 3 || neighbours > 20)
    return badValue("neighbours", neighbours, "must be in 3 .. 20");
  if (!(lidar_sigma > 0.0)) return badValue("lidar_sigma", lidar_sigma, "must be > 0");
  if (!(ground_height_sigma > 0.0))
    return badValue("ground_height_sigma", ground_height_sigma, "must be > 0");
  if (!(ground_tilt_sigma > 0.0))
    return badValue("ground_tilt_sigma", ground_tilt_sigma, "must be > 0");
  if (!(degeneracy_eigenvalue >= 0.0))
    return badValue("degeneracy_eigenvalue", degeneracy_eigenvalue, "must be >= 0");
  if (!(max_speed > 0.0)) return badValue("max_speed", max_speed, "must be > 0");
  if (!(max_accel_bias > 0.0)) return badValue("max_accel_bias", max_accel_bias, "must be > 0");
  if (!(max_gyro_bias > 0.0)) return badValue("max_gyro_bias", max_gyro_bias, "must be > 0");
  if (!(map_voxel_size > 0.0)) return badValue("map_voxel_size", map_voxel_size, "must be > 0");
  if (map_points_per_voxel < 1)
    return badValue("map_points_per_voxel", map_points_per_voxel, "must be >= 1");
  if (!(map_radius > 0.0)) return badValue("map_radius", map_radius, "must be > 0");
  if (!(global_map_voxel_size > 0.0))
    return badValue("global_map_voxel_size", global_map_voxel_size, "must be > 0");
  return "";
}

}  // namespace lidar_active_slam::lio
