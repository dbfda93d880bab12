#include "lidar_active_slam/sim/drive_route.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

namespace lidar_active_slam::sim {

namespace {
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
}  // namespace

DriveRoute::DriveRoute(const GroundTruthMap& map, const Pose2& start,
                       const DriveRouteConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {
  origin_x_ = map.origin_x;
  origin_y_ = map.origin_y;
  width_ = static_cast<int>(map.width * map.resolution / config.cell);
  height_ = static_cast<int>(map.height * map.resolution / config.cell);
  if (width_ < 3 || height_ < 3) throw std::invalid_argument("drive route: the map is too small");
  // Distance (in cells, breadth first) from every cell to the nearest blocked one.
  std::vector<int> distance(std::size_t(width_) * height_, -1);
  std::deque<int> queue;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Eigen::Vector2d c = centre(index(x, y));
      bool blocked = false;
      for (double ox : {-0.05, 0.05}) {
        for (double oy : {-0.05, 0.05}) blocked |= map.occupancyAt(c.x() + ox, c.y() + oy) != 0;
      }
      if (blocked || x == 0 || y == 0 || x == width_ - 1 || y == height_ - 1) {
        distance[index(x, y)] = 0;
        queue.push_back(index(x, y));
      }
    }
  }
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    const int x = i % width_, y = i / width_;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_ || distance[index(nx, ny)] >= 0)
        continue;
      distance[index(nx, ny)] = distance[i] + 1;
      queue.push_back(index(nx, ny));
    }
  }
  const int needed = static_cast<int>(std::ceil(config.clearance / config.cell));
  free_.assign(distance.size(), 0);
  for (std::size_t i = 0; i < distance.size(); ++i) free_[i] = distance[i] >= needed;
  int sx, sy;
  if (!cellOf(start.x, start.y, &sx, &sy) || !free_[index(sx, sy)]) {
    throw std::invalid_argument("drive route: the start has less clearance than required");
  }
  std::vector<char> seen(free_.size(), 0);
  queue.push_back(index(sx, sy));
  seen[index(sx, sy)] = 1;
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    reachable_.push_back(i);
    const int x = i % width_, y = i / width_;
    for (int k = 0; k < 4; ++k) {
      const int n = index(x + kDx[k], y + kDy[k]);
      if (free_[n] && !seen[n]) {
        seen[n] = 1;
        queue.push_back(n);
      }
    }
  }
}

bool DriveRoute::cellOf(double x, double y, int* cx, int* cy) const {
  *cx = static_cast<int>(std::floor((x - origin_x_) / config_.cell));
  *cy = static_cast<int>(std::floor((y - origin_y_) / config_.cell));
  return *cx >= 0 && *cy >= 0 && *cx < width_ && *cy < height_;
}

Eigen::Vector2d DriveRoute::centre(int i) const {
  return Eigen::Vector2d(origin_x_ + (i % width_ + 0.5) * config_.cell,
                         origin_y_ + (i / width_ + 0.5) * config_.cell);
}

bool DriveRoute::plan(const Pose2& pose) {
  int sx, sy;
  if (!cellOf(pose.x, pose.y, &sx, &sy)) return false;
  // Breadth-first from the robot's cell (it may sit just inside the clearance band).
  std::vector<int> parent(free_.size(), -2);
  std::deque<int> queue{index(sx, sy)};
  parent[index(sx, sy)] = -1;
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    const int x = i % width_, y = i / width_;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const int n = index(nx, ny);
      if (!free_[n] || parent[n] != -2) continue;
      // No diagonal through a blocked corner.
      if (k >= 4 && (!free_[index(nx, y)] || !free_[index(x, ny)])) continue;
      parent[n] = i;
      queue.push_back(n);
    }
  }
  std::uniform_int_distribution<std::size_t> pick(0, reachable_.size() - 1);
  const Eigen::Vector2d here(pose.x, pose.y);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const int goal = reachable_[pick(rng_)];
    if (parent[goal] == -2) continue;
    if ((centre(goal) - here).norm() < config_.min_goal_distance && attempt < 150) continue;
    path_.clear();
    for (int i = goal; i >= 0; i = parent[i]) path_.push_back(centre(i));
    std::reverse(path_.begin(), path_.end());
    progress_ = 0;
    ++legs_;
    return true;
  }
  return false;
}

Twist2 DriveRoute::command(const Pose2& pose) {
  const Eigen::Vector2d here(pose.x, pose.y);
  if (path_.empty() || (path_.back() - here).norm() < 1.0) {
    if (!plan(pose)) return Twist2{};
  }
  // The nearest path point ahead of the last one used, then the first one a lookahead away.
  std::size_t best = progress_;
  for (std::size_t i = progress_; i < std::min(path_.size(), progress_ + 40); ++i) {
    if ((path_[i] - here).norm() < (path_[best] - here).norm()) best = i;
  }
  progress_ = best;
  std::size_t target = best;
  while (target + 1 < path_.size() && (path_[target] - here).norm() < config_.lookahead) ++target;
  const Eigen::Vector2d d = path_[target] - here;
  const double alpha = std::remainder(std::atan2(d.y(), d.x()) - pose.yaw, 2.0 * M_PI);
  Twist2 cmd;
  if (std::abs(alpha) > 1.0) {
    cmd.linear = 0.1;
    cmd.angular = std::copysign(config_.max_turn_rate, alpha);
    return cmd;
  }
  const double curvature = 2.0 * std::sin(alpha) / std::max(d.norm(), 0.5);
  cmd.linear = config_.max_speed;
  if (std::abs(curvature) * cmd.linear > config_.max_turn_rate) {
    cmd.linear = config_.max_turn_rate / std::abs(curvature);
  }
  cmd.angular = cmd.linear * curvature;
  return cmd;
}

}  // namespace lidar_active_slam::sim
