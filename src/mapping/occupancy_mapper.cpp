#include "lidar_active_slam/mapping/occupancy_mapper.hpp"

#include "lidar_active_slam/common/config_error.hpp"

#include <cmath>
#include <sstream>

namespace lidar_active_slam::mapping {

std::string OccupancyMapperConfig::finalise() {
  std::string why = local_map.validate();
  if (!why.empty()) return "local_map_" + why;
  if (std::isfinite(grid.resolution) && grid.resolution > 0.0) {
    // Largest power of two cells per local-map pixel, so a pooled block never exceeds a pixel.
    const double ratio = local_map.resolution / grid.resolution;
    int pooling = 1;
    while (pooling * 2 <= OccupancyGrid2D::kTileSize && pooling * 2 <= ratio + 1e-9) pooling *= 2;
    grid.pooling = pooling;
  }
  why = grid.validate();
  if (why.empty()) why = projection.validate();
  if (why.empty() && projection.max_range / grid.resolution > 4096.0) {
    // ScanInserter's byte window spans 2 max_range: keep it under 64 MiB.
    why = common::badValue("max_range", projection.max_range,
                           "must be at most 4096 cells of the grid's resolution");
  }
  if (why.empty() && octomap.enabled) why = octomap.validate();
  if (why.empty()) why = pose_jump.validate();
  if (why.empty() && (octomap_every_n_scans < 1 || octomap_every_n_scans > 1000)) {
    why = common::badValue("octomap_every_n_scans", octomap_every_n_scans, "must be in [1, 1000]");
  }
  if (why.empty() && (!std::isfinite(base_link_height) || std::fabs(base_link_height) > 10.0)) {
    why = common::badValue("base_link_height", base_link_height, "must be in [-10, 10] m");
  }
  if (why.empty() && !std::isfinite(explorable_area)) {
    why = common::badValue("explorable_area", explorable_area, "must be finite (<= 0: unknown)");
  }
  return why;
}

OccupancyMapper::OccupancyMapper(const OccupancyMapperConfig& config)
    : config_(config),
      grid_(config.grid),
      inserter_(config.projection, config.grid.resolution),
      guard_(config.pose_jump),
      explorable_area_(config.explorable_area) {
  if (config.octomap.enabled) {
    octomap_ = std::make_unique<OctoMapWorker>(config.octomap, config.octomap_background);
  }
}

ScanUpdate OccupancyMapper::insertScan(const std::vector<common::LidarPoint>& points,
                                       double sensor_x, double sensor_y, double sensor_z,
                                       const RobotPose& robot) {
  ScanUpdate update;
  const SensorOrigin origin{sensor_x, sensor_y, sensor_z, robot.z - config_.base_link_height};
  update.grid.rejection = checkOrigin(config_.projection, origin);
  if (!update.grid.rejection.empty() || !std::isfinite(robot.x) || !std::isfinite(robot.y) ||
      !std::isfinite(robot.yaw)) {
    update.grid.accepted = false;
    if (update.grid.rejection.empty()) update.grid.rejection = "the robot pose is not finite";
    return update;
  }
  update.pose = guard_.check(robot);
  if (update.pose == PoseJumpGuard::Verdict::kJumpRefused) {
    update.grid.accepted = false;
    update.grid.rejection = "the pose jumped from the last accepted one";
    return update;
  }
  if (has_pose_ && update.pose == PoseJumpGuard::Verdict::kAccepted) {
    trajectory_length_ += std::hypot(robot.x - last_pose_.x, robot.y - last_pose_.y);
  }
  has_pose_ = true;
  last_pose_ = robot;
  update.grid = inserter_.insert(points, origin, &grid_);
  if (octomap_ && scans_ % config_.octomap_every_n_scans == 0 && update.grid.accepted) {
    update.octomap_points =
        octomap_->submit(points, sensor_x, sensor_y, sensor_z, config_.projection.min_range);
  }
  ++scans_;
  return update;
}

void OccupancyMapper::reset() {
  grid_.clear();
  guard_.reset();
  if (octomap_) {
    octomap_->waitIdle();
    octomap_ = std::make_unique<OctoMapWorker>(config_.octomap, config_.octomap_background);
  }
  has_pose_ = false;
  last_pose_ = RobotPose{};
  trajectory_length_ = 0.0;
  scans_ = 0;
}

void OccupancyMapper::localMap(const RobotPose& robot, LocalMap* out) const {
  extractLocalMap(grid_, robot, config_.local_map, out);
}

}  // namespace lidar_active_slam::mapping
