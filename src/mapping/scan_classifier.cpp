#include "lidar_active_slam/mapping/scan_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/mapping/ray_line.hpp"

namespace lidar_active_slam::mapping {

namespace {

using common::badValue;

constexpr float kEmpty = std::numeric_limits<float>::infinity();

}  // namespace

std::string ProjectionConfig::validate() const {
  if (!std::isfinite(min_range) || min_range < 0.0) {
    return badValue("min_range", min_range, "must be >= 0 m");
  }
  if (!std::isfinite(max_range) || max_range <= min_range || max_range > 1000.0) {
    return badValue("max_range", max_range, "must be in (min_range, 1000] m");
  }
  if (!std::isfinite(ground_tolerance) || ground_tolerance < 0.0) {
    return badValue("ground_tolerance", ground_tolerance, "must be >= 0 m");
  }
  if (!std::isfinite(obstacle_max_height) || obstacle_max_height <= ground_tolerance) {
    return badValue("obstacle_max_height", obstacle_max_height, "must be > ground_tolerance");
  }
  if (!std::isfinite(ground_cell_size) || ground_cell_size < 0.05 ||
      max_range / ground_cell_size > 1000.0) {
    return badValue("ground_cell_size", ground_cell_size,
                    "must be >= 0.05 m and >= max_range / 1000");
  }
  if (!std::isfinite(max_ground_slope) || max_ground_slope < 0.0 || max_ground_slope > 1.0) {
    return badValue("max_ground_slope", max_ground_slope, "must be in [0, 1]");
  }
  if (!std::isfinite(ray_merge_angle) || ray_merge_angle < 0.0 || ray_merge_angle > 0.1) {
    return badValue("ray_merge_angle", ray_merge_angle, "must be in [0, 0.1] rad");
  }
  if (!std::isfinite(protected_tail_fraction) || protected_tail_fraction < 0.0 ||
      protected_tail_fraction > 1.0) {
    return badValue("protected_tail_fraction", protected_tail_fraction, "must be in [0, 1]");
  }
  if (!std::isfinite(protected_tail_min) || protected_tail_min < 0.0 ||
      protected_tail_min > max_range) {
    return badValue("protected_tail_min", protected_tail_min, "must be in [0, max_range] m");
  }
  if (!std::isfinite(max_coordinate) || max_coordinate <= max_range || max_coordinate > 1.0e7) {
    return badValue("max_coordinate", max_coordinate, "must be in (max_range, 1e7] m");
  }
  return "";
}

ScanClassifier::ScanClassifier(const ProjectionConfig& config) : config_(config) {
  half_ = static_cast<int>(std::ceil(config.max_range / config.ground_cell_size)) + 2;
  side_ = 2 * half_ + 1;
  lowest_.assign(static_cast<std::size_t>(side_) * side_, kEmpty);
  local_min_.assign(lowest_.size(), kEmpty);
}

void ScanClassifier::classify(const std::vector<common::LidarPoint>& points,
                              const SensorOrigin& origin, std::vector<ClassifiedPoint>* out,
                              InsertStats* stats) {
  out->clear();
  kept_.clear();
  point_cell_.clear();
  stats->points += points.size();
  std::size_t nonfinite = 0;
  std::size_t too_close = 0;
  std::size_t too_far = 0;
  const double min_range2 = config_.min_range * config_.min_range;
  const double max_range2 = config_.max_range * config_.max_range;
  const double inverse_cell = 1.0 / config_.ground_cell_size;
  // Pass 1: drop bad returns and find the lowest return of every ground cell.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const common::LidarPoint& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++nonfinite;
      continue;
    }
    const double dx = p.x - origin.x;
    const double dy = p.y - origin.y;
    const double dz = p.z - origin.z;
    const double range2 = dx * dx + dy * dy + dz * dz;
    if (range2 < min_range2) {
      ++too_close;
      continue;
    }
    if (range2 > max_range2) {
      ++too_far;
      continue;
    }
    const int gx = floorToInt(dx * inverse_cell) + half_;
    const int gy = floorToInt(dy * inverse_cell) + half_;
    const int cell = gy * side_ + gx;
    float& lowest = lowest_[static_cast<std::size_t>(cell)];
    if (lowest == kEmpty) touched_.push_back(cell);
    lowest = std::min(lowest, p.z);
    kept_.push_back(i);
    point_cell_.push_back(cell);
  }
  stats->nonfinite += nonfinite;
  stats->too_close += too_close;
  stats->too_far += too_far;
  // The 3 x 3 minimum lets floor returns beside a wall's foot define the ground under it.
  for (const int cell : touched_) {
    float m = kEmpty;
    for (int oy = -side_; oy <= side_; oy += side_) {
      for (int ox = -1; ox <= 1; ++ox) {
        m = std::min(m, lowest_[static_cast<std::size_t>(cell + oy + ox)]);
      }
    }
    local_min_[static_cast<std::size_t>(cell)] = m;
  }
  // Pass 2: height above the local ground decides the kind and the end of the free ray.
  out->reserve(kept_.size());
  for (std::size_t k = 0; k < kept_.size(); ++k) {
    const common::LidarPoint& p = points[kept_[k]];
    ClassifiedPoint c;
    c.dx = p.x - origin.x;
    c.dy = p.y - origin.y;
    const double distance = std::sqrt(c.dx * c.dx + c.dy * c.dy);
    const double spread = config_.max_ground_slope * distance;
    const double ground =
        std::clamp(static_cast<double>(local_min_[static_cast<std::size_t>(point_cell_[k])]),
                   origin.ground_z - spread, origin.ground_z + spread);
    const double height = p.z - ground;
    c.free_dx = c.dx;
    c.free_dy = c.dy;
    if (height < config_.ground_tolerance) {
      c.kind = PointKind::kGround;
      ++stats->ground;
    } else if (height <= config_.obstacle_max_height) {
      c.kind = PointKind::kObstacle;
      ++stats->obstacle;
    } else {
      c.kind = PointKind::kOverhead;
      ++stats->overhead;
    }
    // A beam proves a cell free only where it runs inside the band: what it passes over is
    // unknown (a 0.6 m box under the +1 deg beam at 30 m). The top is taken over the lower of the
    // two grounds the ray joins, so that a ground estimate raised by the slope allowance far out
    // never lifts the band under the whole ray.
    const double top = std::min(origin.ground_z, ground) + config_.obstacle_max_height;
    if (p.z > top) {
      const double fraction = origin.z >= top ? 0.0 : (top - origin.z) / (p.z - origin.z);
      c.free_dx = c.dx * fraction;
      c.free_dy = c.dy * fraction;
    }
    out->push_back(c);
  }
  for (const int cell : touched_) {
    lowest_[static_cast<std::size_t>(cell)] = kEmpty;
    local_min_[static_cast<std::size_t>(cell)] = kEmpty;
  }
  touched_.clear();
}

}  // namespace lidar_active_slam::mapping
