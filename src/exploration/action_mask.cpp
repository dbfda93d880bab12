#include "lidar_active_slam/exploration/action_mask.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::exploration {

namespace {

/// Below this a speed is no motion (m/s or rad/s), as in SafetyFilter.
constexpr double kStill = 1e-3;

/// Metres (or radians) to stop from `speed` after `reaction` s, braking at `deceleration`.
double stoppingDistance(double speed, double deceleration, double reaction) {
  return reaction * speed + speed * speed / (2.0 * deceleration);
}

}  // namespace

std::string ActionMaskConfig::validate() const {
  using common::badValue;
  const std::string why = filter.validate();
  if (!why.empty()) return "filter: " + why;
  if (!std::isfinite(min_lookahead) || min_lookahead < 0.0) {
    return badValue("min_lookahead", min_lookahead, "must be >= 0 m");
  }
  if (!std::isfinite(map_radius) || map_radius <= 0.0 || map_radius > 20.0) {
    return badValue("map_radius", map_radius, "must be in (0, 20] m");
  }
  if (cell_samples < 1 || cell_samples > 8) {
    return badValue("cell_samples", cell_samples, "must be in [1, 8]");
  }
  if (recent_scans < 1 || recent_scans > 100) {
    return badValue("recent_scans", recent_scans, "must be in [1, 100]");
  }
  if (!std::isfinite(memory_resolution) || memory_resolution < 0.005 || memory_resolution > 0.5) {
    return badValue("memory_resolution", memory_resolution, "must be in [0.005, 0.5] m");
  }
  if (!std::isfinite(trapped_margin) || trapped_margin < 0.0 ||
      trapped_margin > filter.stop_margin) {
    return badValue("trapped_margin", trapped_margin, "must be in [0, filter.stop_margin] m");
  }
  return "";
}

ActionMasker::ActionMasker(const ActionMaskConfig& config, std::vector<double> linear_actions,
                           std::vector<double> angular_actions)
    : config_(config),
      filter_([&config] {
        const std::string why = config.validate();
        if (!why.empty()) throw std::invalid_argument("action mask: " + why);
        return config.filter;
      }()),
      bare_([&config] {
        SafetyFilterConfig bare = config.filter;
        bare.stop_margin = config.trapped_margin;
        return bare;
      }()),
      linear_(std::move(linear_actions)),
      angular_(std::move(angular_actions)) {
  if (linear_.empty() || angular_.empty()) {
    throw std::invalid_argument("action mask: an action table is empty");
  }
  for (std::size_t i = 0; i < linear_.size(); ++i) {
    if (std::abs(linear_[i]) < std::abs(linear_[static_cast<std::size_t>(stop_linear_)])) {
      stop_linear_ = static_cast<int>(i);
    }
  }
  for (std::size_t j = 0; j < angular_.size(); ++j) {
    if (std::abs(angular_[j]) < std::abs(angular_[static_cast<std::size_t>(stop_angular_)])) {
      stop_angular_ = static_cast<int>(j);
    }
  }
}

void ActionMasker::takeScan(const std::vector<float>& scan_xy) {
  const double radius = config_.map_radius;
  points_.clear();
  for (std::size_t i = 0; i + 1 < scan_xy.size(); i += 2) {
    const double px = scan_xy[i];
    const double py = scan_xy[i + 1];
    if (px * px + py * py > radius * radius) continue;
    points_.push_back(scan_xy[i]);
    points_.push_back(scan_xy[i + 1]);
  }
}

void ActionMasker::addCell(double x, double y, double side, double c, double s) {
  // (x, y): the cell's centre relative to the robot in the map's axes; (c, s) rotate into
  // base_link.
  const int n = config_.cell_samples;
  const double radius = config_.map_radius;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const double dx = x + ((a + 0.5) / n - 0.5) * side;
      const double dy = y + ((b + 0.5) / n - 0.5) * side;
      if (dx * dx + dy * dy > radius * radius) continue;
      points_.push_back(static_cast<float>(c * dx + s * dy));
      points_.push_back(static_cast<float>(-s * dx + c * dy));
    }
  }
}

void ActionMasker::setObstacles(const mapping::OccupancyGrid2D& grid, double x, double y,
                                double yaw, const std::vector<float>& scan_xy) {
  takeScan(scan_xy);
  const double res = grid.resolution();
  const double radius = config_.map_radius;
  const mapping::CellIndex low = grid.cellOf(x - radius, y - radius);
  const mapping::CellIndex high = grid.cellOf(x + radius, y + radius);
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  for (std::int32_t cy = low.y; cy <= high.y; ++cy) {
    for (std::int32_t cx = low.x; cx <= high.x; ++cx) {
      if (grid.state(mapping::CellIndex{cx, cy}) != mapping::CellState::kOccupied) continue;
      addCell((cx + 0.5) * res - x, (cy + 0.5) * res - y, res, c, s);
    }
  }
  // The remembered returns near the robot, merged on memory_resolution cells (a point per cell).
  const double q = config_.memory_resolution;
  keys_.clear();
  for (const std::vector<float>& scan : memory_) {
    for (std::size_t i = 0; i + 1 < scan.size(); i += 2) {
      const double dx = scan[i] - x;
      const double dy = scan[i + 1] - y;
      if (dx * dx + dy * dy > radius * radius) continue;
      const auto kx =
          static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(scan[i] / q)));
      const auto ky =
          static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(scan[i + 1] / q)));
      keys_.push_back((std::uint64_t{kx} << 32U) | ky);
    }
  }
  std::sort(keys_.begin(), keys_.end());
  keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
  for (const std::uint64_t key : keys_) {
    const auto kx = static_cast<std::int32_t>(static_cast<std::uint32_t>(key >> 32U));
    const auto ky = static_cast<std::int32_t>(static_cast<std::uint32_t>(key & 0xFFFFFFFFU));
    const double dx = (kx + 0.5) * q - x;
    const double dy = (ky + 0.5) * q - y;
    points_.push_back(static_cast<float>(c * dx + s * dy));
    points_.push_back(static_cast<float>(-s * dx + c * dy));
  }
  filter_.setObstacles(points_);
  if (relax_when_trapped_) bare_.setObstacles(points_);
}

void ActionMasker::rememberReturns(const std::vector<float>& world_xy) {
  const auto capacity = static_cast<std::size_t>(config_.recent_scans);
  if (memory_.size() < capacity) {
    memory_.push_back(world_xy);
    return;
  }
  memory_[memory_next_] = world_xy;
  memory_next_ = (memory_next_ + 1) % capacity;
}

void ActionMasker::forgetReturns() {
  memory_.clear();
  memory_next_ = 0;
}

void ActionMasker::setObstaclesFromLocalMap(const std::vector<float>& cells, int size,
                                            double resolution, const std::vector<float>& scan_xy) {
  if (size <= 0 || cells.size() != static_cast<std::size_t>(size) * size || !(resolution > 0.0)) {
    throw std::invalid_argument("action mask: a local map of " + std::to_string(cells.size()) +
                                " cells is not " + std::to_string(size) + " x " +
                                std::to_string(size) + " at a positive resolution");
  }
  takeScan(scan_xy);
  const double half = (size / 2.0 - 0.5) * resolution;
  const int reach = static_cast<int>(std::ceil(config_.map_radius / resolution)) + 1;
  const int centre = size / 2;
  const int lo = std::max(0, centre - reach);
  const int hi = std::min(size - 1, centre + reach);
  for (int row = lo; row <= hi; ++row) {
    for (int col = lo; col <= hi; ++col) {
      if (!(cells[static_cast<std::size_t>(row) * size + col] >= 0.75F)) continue;
      // Row 0 is ahead, column 0 to the left (mapping::LocalMap): base_link axes directly.
      addCell(half - row * resolution, half - col * resolution, resolution, 1.0, 0.0);
    }
  }
  filter_.setObstacles(points_);
  if (relax_when_trapped_) bare_.setObstacles(points_);
}

void ActionMasker::setObstacles(std::vector<float> xy) {
  if (relax_when_trapped_) bare_.setObstacles(xy);
  filter_.setObstacles(std::move(xy));
}

bool ActionMasker::isFree(double linear, double angular, double speed) const {
  return isFreeWith(filter_, linear, angular, speed);
}

bool ActionMasker::isFreeWith(const SafetyFilter& filter, double linear, double angular,
                              double speed) const {
  const ActionMaskConfig& m = config_;
  const SafetyFilterConfig& f = m.filter;
  const double infinity = std::numeric_limits<double>::infinity();
  const double driven = std::max(std::abs(linear), std::max(speed, 0.0));
  if (driven >= kStill) {
    // The drive keeps at least `driven` for the period, then brakes; the arc keeps the command's
    // curvature (a turn on the spot commanded while still rolling: the rolling speed's arc).
    const double need =
        std::max(stoppingDistance(driven, f.linear_deceleration, f.reaction_time), m.min_lookahead);
    const double curvature_speed = std::abs(linear) >= kStill ? std::abs(linear) : driven;
    const double w = angular * driven / curvature_speed;
    if (filter.freeTravel(driven, w, need + f.path_step) < infinity) return false;
  }
  if (std::abs(linear) < kStill && std::abs(angular) >= kStill) {
    const double need =
        std::max(stoppingDistance(std::abs(angular), f.angular_deceleration, f.reaction_time),
                 m.min_lookahead);
    if (filter.freeTravel(0.0, angular, need) < infinity) return false;
  }
  return true;
}

std::vector<std::uint8_t> ActionMasker::allowed(double speed) const {
  std::vector<std::uint8_t> out(linear_.size() * angular_.size(), 1);
  for (std::size_t i = 0; i < linear_.size(); ++i) {
    for (std::size_t j = 0; j < angular_.size(); ++j) {
      out[i * angular_.size() + j] = isFree(linear_[i], angular_[j], speed) ? 1 : 0;
    }
  }
  if (!relax_when_trapped_ || speed >= kStill) return out;
  for (std::size_t i = 0; i < linear_.size(); ++i) {
    if (std::abs(linear_[i]) < kStill) continue;
    for (std::size_t j = 0; j < angular_.size(); ++j) {
      if (out[i * angular_.size() + j] != 0) return out;  // it can drive: not trapped
    }
  }
  for (std::size_t i = 0; i < linear_.size(); ++i) {
    for (std::size_t j = 0; j < angular_.size(); ++j) {
      out[i * angular_.size() + j] = isFreeWith(bare_, linear_[i], angular_[j], speed) ? 1 : 0;
    }
  }
  return out;
}

int maskWhatTheFilterLimits(const SafetyFilter& filter, const std::vector<double>& linear,
                            const std::vector<double>& angular, double min_scale,
                            std::vector<std::uint8_t>* allowed) {
  if (allowed->size() != linear.size() * angular.size()) {
    throw std::invalid_argument("the action mask has " + std::to_string(allowed->size()) +
                                " entries, not " + std::to_string(linear.size()) + " x " +
                                std::to_string(angular.size()));
  }
  if (!(min_scale >= 0.0 && min_scale <= 1.0)) {
    throw std::invalid_argument("min_scale = " + std::to_string(min_scale) + ": must be in [0, 1]");
  }
  if (!filter.config().enabled) return 0;
  int masked = 0;
  for (std::size_t i = 0; i < linear.size(); ++i) {
    for (std::size_t j = 0; j < angular.size(); ++j) {
      std::uint8_t& entry = (*allowed)[i * angular.size() + j];
      if (entry == 0) continue;
      if (!filter.keepsAtLeast(linear[i], angular[j], min_scale)) {
        entry = 0;
        ++masked;
      }
    }
  }
  return masked;
}

void appendObstaclePoints(const std::vector<common::LidarPoint>& points,
                          const SafetyFilterConfig& filter, double sensor_x, double sensor_y,
                          double sensor_z, std::vector<float>* out) {
  for (const common::LidarPoint& p : points) {
    const double x = double{p.x} + sensor_x;
    const double y = double{p.y} + sensor_y;
    const double height = double{p.z} + sensor_z + filter.base_link_height;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(height)) continue;
    if (height < filter.min_obstacle_height || height > filter.max_obstacle_height) continue;
    out->push_back(static_cast<float>(x));
    out->push_back(static_cast<float>(y));
  }
}

}  // namespace lidar_active_slam::exploration
