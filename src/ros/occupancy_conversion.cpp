#include "lidar_active_slam/ros/occupancy_conversion.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "lidar_active_slam/ros/point_cloud_conversion.hpp"
#include "lidar_active_slam/ros/yaw_quaternion.hpp"

namespace lidar_active_slam::ros_conversions {

nav_msgs::OccupancyGrid toOccupancyGridMsg(const mapping::OccupancyGrid2D& grid,
                                           const std_msgs::Header& header) {
  nav_msgs::OccupancyGrid msg;
  msg.header = header;
  msg.info.map_load_time = header.stamp;
  msg.info.resolution = static_cast<float>(grid.resolution());
  msg.info.origin.orientation.w = 1.0;
  mapping::CellIndex min_cell;
  mapping::CellIndex max_cell;
  if (!grid.bounds(&min_cell, &max_cell)) return msg;
  const int width = max_cell.x - min_cell.x + 1;
  const int height = max_cell.y - min_cell.y + 1;
  msg.info.width = static_cast<std::uint32_t>(width);
  msg.info.height = static_cast<std::uint32_t>(height);
  msg.info.origin.position.x = min_cell.x * grid.resolution();
  msg.info.origin.position.y = min_cell.y * grid.resolution();
  msg.data.assign(static_cast<std::size_t>(width) * height, -1);
  // Values per distinct log-odds are few (clamped sums of two steps); a table would not pay here.
  constexpr int kSize = mapping::OccupancyGrid2D::kTileSize;
  grid.forEachTile([&](const mapping::OccupancyGrid2D::Tile& tile) {
    const int x0 = tile.tile_x * kSize - min_cell.x;
    const int y0 = tile.tile_y * kSize - min_cell.y;
    for (int y = 0; y < kSize; ++y) {
      std::int8_t* row = msg.data.data() + static_cast<std::size_t>(y0 + y) * width + x0;
      for (int x = 0; x < kSize; ++x) {
        const float l = tile.log_odds[static_cast<std::size_t>(y * kSize + x)];
        if (grid.stateOf(l) == mapping::CellState::kUnknown) continue;
        row[x] = static_cast<std::int8_t>(std::lround(100.0 * mapping::probabilityOf(l)));
      }
    }
  });
  return msg;
}

sensor_msgs::Image localMapToImageMsg(const mapping::LocalMap& map,
                                      const std_msgs::Header& header) {
  sensor_msgs::Image msg;
  msg.header = header;
  msg.height = static_cast<std::uint32_t>(map.size);
  msg.width = static_cast<std::uint32_t>(map.size);
  msg.encoding = "32FC1";
  msg.is_bigendian = 0;
  msg.step = msg.width * 4;
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  std::memcpy(msg.data.data(), map.cells.data(), msg.data.size());
  return msg;
}

mapping::LocalMap localMapFromImageMsg(const sensor_msgs::Image& msg, double resolution) {
  if (msg.encoding != "32FC1") {
    throw std::invalid_argument("local map encoding is '" + msg.encoding + "', not 32FC1");
  }
  if (msg.width != msg.height || msg.step != msg.width * 4 ||
      msg.data.size() != static_cast<std::size_t>(msg.step) * msg.height) {
    throw std::invalid_argument("local map image is not a square of floats");
  }
  mapping::LocalMap map;
  map.size = static_cast<int>(msg.width);
  map.resolution = resolution;
  map.cells.resize(static_cast<std::size_t>(map.size) * map.size);
  std::memcpy(map.cells.data(), msg.data.data(), msg.data.size());
  return map;
}

nav_msgs::OccupancyGrid localMapToOccupancyGridMsg(const mapping::LocalMap& map,
                                                   const mapping::RobotPose& robot,
                                                   const std_msgs::Header& header) {
  nav_msgs::OccupancyGrid msg;
  msg.header = header;
  msg.info.map_load_time = header.stamp;
  msg.info.resolution = static_cast<float>(map.resolution);
  msg.info.width = static_cast<std::uint32_t>(map.size);
  msg.info.height = static_cast<std::uint32_t>(map.size);
  // Grid x = robot forward, grid y = robot left; image (row, col) = grid (size-1-row, size-1-col).
  const double half = 0.5 * map.size * map.resolution;
  const double c = std::cos(robot.yaw);
  const double s = std::sin(robot.yaw);
  msg.info.origin.position.x = robot.x - c * half + s * half;
  msg.info.origin.position.y = robot.y - s * half - c * half;
  msg.info.origin.orientation = yawToQuaternion(robot.yaw);
  msg.data.resize(static_cast<std::size_t>(map.size) * map.size);
  for (int gy = 0; gy < map.size; ++gy) {
    for (int gx = 0; gx < map.size; ++gx) {
      const float v = map.at(map.size - 1 - gx, map.size - 1 - gy);
      msg.data[static_cast<std::size_t>(gy * map.size + gx)] =
          v == mapping::kLocalMapFree ? 0 : (v == mapping::kLocalMapOccupied ? 100 : -1);
    }
  }
  return msg;
}

sensor_msgs::PointCloud2 voxelsToPointCloud2(const std::vector<std::array<float, 3>>& voxels,
                                             const std_msgs::Header& header) {
  common::LidarScan scan;
  scan.frame_id = header.frame_id;
  scan.points.resize(voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    scan.points[i].x = voxels[i][0];
    scan.points[i].y = voxels[i][1];
    scan.points[i].z = voxels[i][2];
  }
  sensor_msgs::PointCloud2 msg = toPointCloud2(scan);
  msg.header = header;
  return msg;
}

lidar_active_slam::ExplorationStatus toExplorationMsg(const mapping::ExplorationStats& stats,
                                                      double trajectory_length, double elapsed,
                                                      const std_msgs::Header& header) {
  lidar_active_slam::ExplorationStatus msg;
  msg.header = header;
  msg.explored_area = stats.explored_area;
  msg.explorable_area = stats.explorable_area;
  msg.explored_ratio = stats.explored_ratio;
  msg.map_entropy = stats.entropy;
  msg.trajectory_length = trajectory_length;
  msg.elapsed = elapsed;
  return msg;
}

bool toRobotPose(const geometry_msgs::Pose& pose, mapping::RobotPose* out) {
  const auto& q = pose.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(pose.position.x) || !std::isfinite(pose.position.y) ||
      !std::isfinite(pose.position.z) || !std::isfinite(norm) || std::fabs(norm - 1.0) > 0.01) {
    return false;
  }
  out->x = pose.position.x;
  out->y = pose.position.y;
  out->z = pose.position.z;
  out->yaw = yawOf(q);
  return true;
}

void transformPoints(const geometry_msgs::Transform& transform,
                     std::vector<common::LidarPoint>* points) {
  const auto& q = transform.rotation;
  const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  const double r[3][3] = {{1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy)},
                          {2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx)},
                          {2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)}};
  const auto& t = transform.translation;
  for (common::LidarPoint& p : *points) {
    const double x = p.x, y = p.y, z = p.z;
    p.x = static_cast<float>(r[0][0] * x + r[0][1] * y + r[0][2] * z + t.x);
    p.y = static_cast<float>(r[1][0] * x + r[1][1] * y + r[1][2] * z + t.y);
    p.z = static_cast<float>(r[2][0] * x + r[2][1] * y + r[2][2] * z + t.z);
  }
}

}  // namespace lidar_active_slam::ros_conversions
