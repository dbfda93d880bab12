#include "lidar_active_slam/lio/feature_extractor.hpp"

#include <algorithm>
#include <cmath>

namespace lidar_active_slam::lio {

namespace {
constexpr int kHalfWindow = 5;

double range(const common::LidarPoint& p) {
  return std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
}
double squaredGap(const common::LidarPoint& a, const common::LidarPoint& b) {
  const double dx = double(a.x) - b.x;
  const double dy = double(a.y) - b.y;
  const double dz = double(a.z) - b.z;
  return dx * dx + dy * dy + dz * dz;
}
}  // namespace

FeatureExtractor::FeatureExtractor(const LioConfig& config) : config_(config) {}

ScanFeatures FeatureExtractor::extract(const std::vector<common::LidarPoint>& points) const {
  std::vector<std::vector<std::size_t>> rings;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t ring = points[i].ring;
    if (ring >= rings.size()) rings.resize(ring + 1);
    rings[ring].push_back(i);
  }
  ScanFeatures features;
  for (std::vector<std::size_t>& ring : rings) {
    // Firing order within a ring is time order (drivers usually deliver it so already).
    const auto earlier = [&points](std::size_t a, std::size_t b) {
      return points[a].time < points[b].time;
    };
    if (!std::is_sorted(ring.begin(), ring.end(), earlier))
      std::stable_sort(ring.begin(), ring.end(), earlier);
    extractRing(points, ring, &features);
  }
  return features;
}

void FeatureExtractor::extractRing(const std::vector<common::LidarPoint>& points,
                                   const std::vector<std::size_t>& ring,
                                   ScanFeatures* features) const {
  const int n = static_cast<int>(ring.size());
  if (n < 2 * kHalfWindow + 2) return;
  std::vector<double> curvature(n, 0.0);
  std::vector<char> blocked(n, 0);
  for (int i = kHalfWindow; i < n - kHalfWindow; ++i) {
    const common::LidarPoint& p = points[ring[i]];
    double dx = 0.0, dy = 0.0, dz = 0.0;
    for (int j = -kHalfWindow; j <= kHalfWindow; ++j) {
      if (j == 0) continue;
      const common::LidarPoint& q = points[ring[i + j]];
      dx += double(q.x) - p.x;
      dy += double(q.y) - p.y;
      dz += double(q.z) - p.z;
    }
    curvature[i] = dx * dx + dy * dy + dz * dz;
  }
  for (int i = 0; i < kHalfWindow; ++i) blocked[i] = blocked[n - 1 - i] = 1;
  // LOAM's guards: the far side of a depth jump is occluded; a point whose neighbours are both far
  // away lies on a surface nearly parallel to the beam.
  for (int i = kHalfWindow; i < n - kHalfWindow - 1; ++i) {
    const common::LidarPoint& a = points[ring[i]];
    const common::LidarPoint& b = points[ring[i + 1]];
    const double ra = range(a);
    const double rb = range(b);
    if (squaredGap(a, b) > 0.1) {
      if (ra > rb + 0.3) {
        for (int k = 0; k <= kHalfWindow; ++k) blocked[i - k] = 1;
      } else if (rb > ra + 0.3) {
        for (int k = 1; k <= kHalfWindow + 1; ++k) blocked[i + k] = 1;
      }
    }
    const double before = squaredGap(points[ring[i - 1]], a);
    const double after = squaredGap(a, b);
    if (before > 0.0002 * ra * ra && after > 0.0002 * ra * ra) blocked[i] = 1;
  }

  const int usable = n - 2 * kHalfWindow;
  // Only the edge candidates of a sector are ordered (sharpest first), not the whole sector: the
  // same picks as sorting it all, in less time. Planar points are every unblocked point below
  // plane_curvature, in ring order.
  const auto sharper = [&curvature](int a, int b) {
    return curvature[a] > curvature[b] || (curvature[a] == curvature[b] && a < b);
  };
  std::vector<int> edge_candidates;
  for (int s = 0; s < config_.sectors; ++s) {
    const int begin = kHalfWindow + usable * s / config_.sectors;
    const int end = kHalfWindow + usable * (s + 1) / config_.sectors;
    if (end <= begin) continue;
    edge_candidates.clear();
    for (int i = begin; i < end; ++i) {
      if (curvature[i] >= config_.edge_curvature) edge_candidates.push_back(i);
    }
    std::sort(edge_candidates.begin(), edge_candidates.end(), sharper);
    int picked = 0;
    for (int i : edge_candidates) {
      if (picked >= config_.edges_per_sector) break;
      if (blocked[i]) continue;
      features->edges.push_back(ring[i]);
      ++picked;
      for (int k = -kHalfWindow; k <= kHalfWindow; ++k) blocked[i + k] = 1;
    }
    for (int i = begin; i < end; ++i) {
      if (curvature[i] < config_.plane_curvature && !blocked[i])
        features->planes.push_back(ring[i]);
    }
  }
}

}  // namespace lidar_active_slam::lio
