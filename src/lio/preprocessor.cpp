#include "lidar_active_slam/lio/preprocessor.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "lidar_active_slam/lio/voxel_key.hpp"

namespace lidar_active_slam::lio {

ScanPreprocessor::ScanPreprocessor(const LioConfig& config) : config_(config) {}

PreprocessedScan ScanPreprocessor::process(const common::LidarScan& scan) const {
  PreprocessedScan out;
  out.stamp = scan.stamp;
  out.points.reserve(scan.points.size());
  const double min_sq = config_.min_range * config_.min_range;
  const double max_sq = config_.max_range * config_.max_range;
  const double fan = config_.highest_elevation - config_.lowest_elevation;
  const double ring_step = config_.rings > 1 ? fan / (config_.rings - 1) : 1.0;
  bool have_first = false;
  double first_azimuth = 0.0;
  double last_fraction = 0.0;
  for (const common::LidarPoint& in : scan.points) {
    if (!std::isfinite(in.x) || !std::isfinite(in.y) || !std::isfinite(in.z) ||
        !std::isfinite(in.time)) {
      ++out.dropped_nonfinite;
      continue;
    }
    const double sq = double(in.x) * in.x + double(in.y) * in.y + double(in.z) * in.z;
    if (sq < min_sq || sq > max_sq) {
      ++out.dropped_range;
      continue;
    }
    common::LidarPoint p = in;
    if (!scan.has_ring || p.ring == common::kNoRing) {
      const double elevation = std::atan2(double(p.z), std::hypot(double(p.x), double(p.y)));
      const double index = (elevation - config_.lowest_elevation) / ring_step;
      const long ring = std::lround(index);
      if (ring < 0 || ring >= config_.rings) {
        ++out.dropped_ring;
        continue;
      }
      p.ring = static_cast<std::uint16_t>(ring);
    }
    if (!scan.has_time) {
      const double azimuth = std::atan2(double(p.y), double(p.x));
      if (!have_first) {
        first_azimuth = azimuth;
        have_first = true;
      }
      double swept = config_.clockwise ? first_azimuth - azimuth : azimuth - first_azimuth;
      swept = std::fmod(swept + 4.0 * M_PI, 2.0 * M_PI);
      double fraction = swept / (2.0 * M_PI);
      // Points of the last few degrees may wrap around to 0: keep time monotone at the seam.
      if (fraction < 0.1 && last_fraction > 0.9) fraction += 1.0;
      last_fraction = std::max(last_fraction, std::min(fraction, 1.0));
      p.time = static_cast<float>(std::min(fraction, 1.0) * config_.scan_period);
    }
    out.points.push_back(p);
  }
  double latest = 0.0;
  for (const common::LidarPoint& p : out.points) latest = std::max(latest, double(p.time));
  out.end_time = scan.stamp + latest;
  return out;
}

std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points,
                                             double size) {
  std::unordered_map<VoxelKey, std::size_t, VoxelKeyHash> best;
  best.reserve(points.size());
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size() / 2);
  for (const Eigen::Vector3d& p : points) {
    const VoxelKey key = voxelOf(p, size);
    const Eigen::Vector3d centre = (key.cast<double>() + Eigen::Vector3d::Constant(0.5)) * size;
    auto it = best.find(key);
    if (it == best.end()) {
      best.emplace(key, out.size());
      out.push_back(p);
    } else if ((p - centre).squaredNorm() < (out[it->second] - centre).squaredNorm()) {
      out[it->second] = p;
    }
  }
  return out;
}

}  // namespace lidar_active_slam::lio
