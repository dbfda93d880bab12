#include "lidar_active_slam/ros/occupancy_params.hpp"

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/ros/cloud_conversion_params.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace lidar_active_slam::ros_conversions {

namespace {

void requireNonEmpty(const std::string& name, const std::string& value) {
  if (value.empty()) throw std::invalid_argument(name + " is empty");
}

void requirePositive(const std::string& name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(common::badValue(name.c_str(), value, "must be > 0"));
  }
}

}  // namespace

OccupancyNodeConfig loadOccupancyNodeConfig(const ParamReader& params) {
  OccupancyNodeConfig config;
  params.get("cloud_topic", &config.cloud_topic);
  params.get("odometry_topic", &config.odometry_topic);
  params.get("episode_reset_topic", &config.episode_reset_topic);
  params.get("pose_source", &config.pose_source);
  params.get("map_frame", &config.map_frame);
  params.get("base_frame", &config.base_frame);
  params.get("map_topic", &config.map_topic);
  params.get("local_map_topic", &config.local_map_topic);
  params.get("local_map_grid_topic", &config.local_map_grid_topic);
  params.get("exploration_topic", &config.exploration_topic);
  params.get("octomap_cloud_topic", &config.octomap_cloud_topic);
  params.get("map_publish_period", &config.map_publish_period);
  params.get("octomap_publish_period", &config.octomap_publish_period);
  params.get("max_odometry_age", &config.max_odometry_age);
  params.get("tf_timeout", &config.tf_timeout);
  params.get("sensor_offset_x", &config.sensor_offset_x);
  params.get("sensor_offset_y", &config.sensor_offset_y);
  params.get("sensor_offset_z", &config.sensor_offset_z);
  params.get("map_save_path", &config.map_save_path);
  params.get("octomap_save_path", &config.octomap_save_path);
  params.get("save_on_shutdown", &config.save_on_shutdown);
  params.get("autosave_period", &config.autosave_period);
  params.get("resume_after_respawn", &config.resume_after_respawn);
  if (!std::isfinite(config.autosave_period) || config.autosave_period < 0.0) {
    throw std::invalid_argument(common::badValue("autosave_period", config.autosave_period,
                                                 "must be >= 0 s (0 = no autosave)"));
  }
  params.get("explorable_area_param", &config.explorable_area_param);
  params.get("explorable_map", &config.explorable_map);

  mapping::OccupancyMapperConfig& m = config.mapper;
  params.get("resolution", &m.grid.resolution);
  params.get("hit_probability", &m.grid.hit_probability);
  params.get("miss_probability", &m.grid.miss_probability);
  params.get("min_probability", &m.grid.min_probability);
  params.get("max_probability", &m.grid.max_probability);
  params.get("occupied_threshold", &m.grid.occupied_threshold);
  params.get("free_threshold", &m.grid.free_threshold);
  params.get("min_range", &m.projection.min_range);
  params.get("max_range", &m.projection.max_range);
  params.get("ground_tolerance", &m.projection.ground_tolerance);
  params.get("obstacle_max_height", &m.projection.obstacle_max_height);
  params.get("ground_cell_size", &m.projection.ground_cell_size);
  params.get("max_ground_slope", &m.projection.max_ground_slope);
  params.get("ray_merge_angle", &m.projection.ray_merge_angle);
  params.get("protected_tail_fraction", &m.projection.protected_tail_fraction);
  params.get("protected_tail_min", &m.projection.protected_tail_min);
  params.get("max_coordinate", &m.projection.max_coordinate);
  params.get("local_map_size", &m.local_map.size);
  params.get("local_map_resolution", &m.local_map.resolution);
  params.get("octomap_enabled", &m.octomap.enabled);
  params.get("octomap_resolution", &m.octomap.resolution);
  params.get("octomap_max_range", &m.octomap.max_range);
  params.get("octomap_hit_probability", &m.octomap.hit_probability);
  params.get("octomap_miss_probability", &m.octomap.miss_probability);
  params.get("octomap_every_n_scans", &m.octomap_every_n_scans);
  params.get("octomap_background", &m.octomap_background);
  params.get("max_pose_jump", &m.pose_jump.max_translation);
  params.get("max_pose_rotation_jump", &m.pose_jump.max_rotation);
  params.get("pose_jump_confirm_scans", &m.pose_jump.confirm_scans);
  params.get("base_link_height", &m.base_link_height);
  params.get("explorable_area", &m.explorable_area);
  config.cloud = loadCloudConversionConfig(params);

  requireNonEmpty("cloud_topic", config.cloud_topic);
  requireNonEmpty("map_frame", config.map_frame);
  requireNonEmpty("base_frame", config.base_frame);
  requireNonEmpty("map_topic", config.map_topic);
  requireNonEmpty("local_map_topic", config.local_map_topic);
  requireNonEmpty("local_map_grid_topic", config.local_map_grid_topic);
  requireNonEmpty("exploration_topic", config.exploration_topic);
  requireNonEmpty("octomap_cloud_topic", config.octomap_cloud_topic);
  if (config.pose_source != "odometry" && config.pose_source != "tf") {
    throw std::invalid_argument("pose_source = '" + config.pose_source +
                                "': must be 'odometry' or 'tf'");
  }
  if (config.pose_source == "odometry") requireNonEmpty("odometry_topic", config.odometry_topic);
  requirePositive("map_publish_period", config.map_publish_period);
  requirePositive("octomap_publish_period", config.octomap_publish_period);
  requirePositive("max_odometry_age", config.max_odometry_age);
  requirePositive("tf_timeout", config.tf_timeout);
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"sensor_offset_x", config.sensor_offset_x},
        {"sensor_offset_y", config.sensor_offset_y},
        {"sensor_offset_z", config.sensor_offset_z}}) {
    if (!std::isfinite(value) || std::fabs(value) > 10.0) {
      throw std::invalid_argument(
          common::badValue(name, value, "must be within 10 m of base_frame"));
    }
  }
  const std::string why = m.finalise();
  if (!why.empty()) throw std::invalid_argument(why);
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
