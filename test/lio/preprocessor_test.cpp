#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/lio/feature_extractor.hpp"
#include "lidar_active_slam/lio/preprocessor.hpp"

namespace lidar_active_slam::lio {
namespace {

common::LidarPoint at(double x, double y, double z) {
  common::LidarPoint p;
  p.x = float(x);
  p.y = float(y);
  p.z = float(z);
  return p;
}

TEST(ScanPreprocessor, DropsBlindZoneFarAndNonFinitePoints) {
  LioConfig config;
  common::LidarScan scan;
  scan.has_ring = true;
  scan.has_time = true;
  scan.points = {at(0.3, 0, 0), at(5, 0, 0), at(200, 0, 0), at(std::nan(""), 0, 0)};
  for (auto& p : scan.points) p.ring = 3;
  scan.points[3].x = std::numeric_limits<float>::quiet_NaN();
  const PreprocessedScan out = ScanPreprocessor(config).process(scan);
  ASSERT_EQ(out.points.size(), 1U);
  EXPECT_EQ(out.dropped_range, 2U);
  EXPECT_EQ(out.dropped_nonfinite, 1U);
}

TEST(ScanPreprocessor, RingFromElevationForA64BeamFan) {
  LioConfig config;
  config.rings = 64;
  config.lowest_elevation = -24.9 * M_PI / 180.0;
  config.highest_elevation = 2.0 * M_PI / 180.0;
  common::LidarScan scan;  // no ring field
  const double step = (config.highest_elevation - config.lowest_elevation) / 63.0;
  for (int ring : {0, 10, 31, 63}) {
    const double e = config.lowest_elevation + ring * step;
    scan.points.push_back(at(10 * std::cos(e), 0.0, 10 * std::sin(e)));
  }
  scan.points.push_back(at(10, 0, 5));  // 26 degrees up: outside the fan
  const PreprocessedScan out = ScanPreprocessor(config).process(scan);
  ASSERT_EQ(out.points.size(), 4U);
  EXPECT_EQ(out.points[0].ring, 0);
  EXPECT_EQ(out.points[1].ring, 10);
  EXPECT_EQ(out.points[2].ring, 31);
  EXPECT_EQ(out.points[3].ring, 63);
  EXPECT_EQ(out.dropped_ring, 1U);
}

TEST(ScanPreprocessor, TimeFromAzimuthWhenTheCloudHasNone) {
  LioConfig config;
  common::LidarScan scan =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0, 0, 1);
  ASSERT_GT(scan.points.size(), 1000U);
  const std::vector<common::LidarPoint> truth = scan.points;
  scan.has_time = false;
  for (auto& p : scan.points) p.time = 0.0F;
  const PreprocessedScan out = ScanPreprocessor(config).process(scan);
  ASSERT_EQ(out.points.size(), truth.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, std::abs(double(out.points[i].time) - truth[i].time));
  }
  // Within a firing (0.2 deg = 56 us at 10 Hz).
  EXPECT_LT(worst, 1e-4);
  EXPECT_NEAR(out.end_time - out.stamp, 0.1, 1e-3);
}

TEST(VoxelDownsample, OnePointPerVoxel) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100; ++i) points.emplace_back(0.01 * i, 0.0, 0.0);  // 0 .. 0.99 m
  const auto out = voxelDownsample(points, 0.5);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[0].x(), 0.25, 0.011);
  EXPECT_NEAR(out[1].x(), 0.75, 0.011);
}

TEST(FeatureExtractor, FindsTheRoomCornersAsEdgesAndTheWallsAsPlanes) {
  LioConfig config;
  common::LidarScan scan =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 1, 0.5, 1);
  const PreprocessedScan pre = ScanPreprocessor(config).process(scan);
  const ScanFeatures f = FeatureExtractor(config).extract(pre.points);
  ASSERT_FALSE(f.edges.empty());
  ASSERT_GT(f.planes.size(), 1000U);
  // Edges lie near the vertical corners (x = +-10, y = +-6).
  int near_corner = 0;
  for (std::size_t i : f.edges) {
    const double x = pre.points[i].x + 1.0, y = pre.points[i].y + 0.5;
    if (std::abs(std::abs(x) - 10.0) < 0.3 && std::abs(std::abs(y) - 6.0) < 0.3) ++near_corner;
  }
  EXPECT_GT(near_corner, static_cast<int>(f.edges.size()) / 2);
}

// The plain twin of FeatureExtractor: every ring time-sorted, every sector sorted whole by
// curvature (the extractor orders only the edge candidates).
ScanFeatures naiveFeatures(const LioConfig& config, const std::vector<common::LidarPoint>& pts) {
  constexpr int h = 5;
  ScanFeatures out;
  std::vector<std::vector<std::size_t>> rings;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].ring >= rings.size()) rings.resize(pts[i].ring + 1);
    rings[pts[i].ring].push_back(i);
  }
  const auto gap = [&pts](std::size_t a, std::size_t b) {
    const double dx = double(pts[a].x) - pts[b].x, dy = double(pts[a].y) - pts[b].y,
                 dz = double(pts[a].z) - pts[b].z;
    return dx * dx + dy * dy + dz * dz;
  };
  const auto range = [&pts](std::size_t a) {
    return std::sqrt(double(pts[a].x) * pts[a].x + double(pts[a].y) * pts[a].y +
                     double(pts[a].z) * pts[a].z);
  };
  for (std::vector<std::size_t>& ring : rings) {
    std::stable_sort(ring.begin(), ring.end(),
                     [&pts](std::size_t a, std::size_t b) { return pts[a].time < pts[b].time; });
    const int n = static_cast<int>(ring.size());
    if (n < 2 * h + 2) continue;
    std::vector<double> c(n, 0.0);
    std::vector<char> blocked(n, 0);
    for (int i = h; i < n - h; ++i) {
      double dx = 0.0, dy = 0.0, dz = 0.0;
      for (int j = i - h; j <= i + h; ++j) {
        dx += double(pts[ring[j]].x) - pts[ring[i]].x;
        dy += double(pts[ring[j]].y) - pts[ring[i]].y;
        dz += double(pts[ring[j]].z) - pts[ring[i]].z;
      }
      c[i] = dx * dx + dy * dy + dz * dz;
    }
    for (int i = 0; i < h; ++i) blocked[i] = blocked[n - 1 - i] = 1;
    for (int i = h; i < n - h - 1; ++i) {
      const double ra = range(ring[i]), rb = range(ring[i + 1]);
      if (gap(ring[i], ring[i + 1]) > 0.1) {
        if (ra > rb + 0.3) {
          for (int k = 0; k <= h; ++k) blocked[i - k] = 1;
        } else if (rb > ra + 0.3) {
          for (int k = 1; k <= h + 1; ++k) blocked[i + k] = 1;
        }
      }
      if (gap(ring[i - 1], ring[i]) > 0.0002 * ra * ra &&
          gap(ring[i], ring[i + 1]) > 0.0002 * ra * ra)
        blocked[i] = 1;
    }
    const int usable = n - 2 * h;
    for (int s = 0; s < config.sectors; ++s) {
      const int begin = h + usable * s / config.sectors,
                end = h + usable * (s + 1) / config.sectors;
      if (end <= begin) continue;
      std::vector<int> order(end - begin);
      std::iota(order.begin(), order.end(), begin);
      std::sort(order.begin(), order.end(),
                [&c](int a, int b) { return c[a] > c[b] || (c[a] == c[b] && a < b); });
      int picked = 0;
      for (int i : order) {
        if (picked >= config.edges_per_sector || c[i] < config.edge_curvature) break;
        if (blocked[i]) continue;
        out.edges.push_back(ring[i]);
        ++picked;
        for (int k = -h; k <= h; ++k) blocked[i + k] = 1;
      }
      for (auto it = order.rbegin(); it != order.rend() && c[*it] < config.plane_curvature; ++it)
        if (!blocked[*it]) out.planes.push_back(ring[*it]);
    }
  }
  return out;
}

TEST(FeatureExtractor, MatchesTheNaiveTwin) {
  LioConfig config;
  for (int seed = 1; seed <= 3; ++seed) {
    // A room seen from three places off its centre: corners, walls, floor and ceiling.
    const common::LidarScan scan =
        common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.7 * seed,
                            -0.4 * seed, 1.0 + 0.3 * seed);
    const PreprocessedScan pre = ScanPreprocessor(config).process(scan);
    const ScanFeatures fast = FeatureExtractor(config).extract(pre.points);
    ScanFeatures naive = naiveFeatures(config, pre.points);
    EXPECT_EQ(fast.edges, naive.edges);
    std::vector<std::size_t> planes = fast.planes;
    std::sort(planes.begin(), planes.end());
    std::sort(naive.planes.begin(), naive.planes.end());
    EXPECT_EQ(planes, naive.planes);
    EXPECT_FALSE(fast.edges.empty());
  }
}

}  // namespace
}  // namespace lidar_active_slam::lio
