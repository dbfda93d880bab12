// Scan-to-map registration of the real outdoor pair in shared/data/registration (small_gicp's
// data): the source scan against a map built from the target scan recovers the reference transform.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/testing/shared_data.hpp"
#include "lidar_active_slam/lio/preprocessor.hpp"
#include "lidar_active_slam/lio/scan_matcher.hpp"
#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {
namespace {

// The binary little-endian PLY of float x y z (and further float properties) that the data uses.
std::vector<Eigen::Vector3d> readPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<Eigen::Vector3d> points;
  std::string line;
  std::size_t count = 0, properties = 0;
  while (std::getline(in, line)) {
    if (line.rfind("element vertex", 0) == 0) count = std::stoul(line.substr(15));
    if (line.rfind("property float", 0) == 0) ++properties;
    if (line == "end_header") break;
  }
  if (properties < 3) return points;
  std::vector<float> row(properties);
  for (std::size_t i = 0; i < count; ++i) {
    if (!in.read(reinterpret_cast<char*>(row.data()), std::streamsize(properties * sizeof(float))))
      break;
    points.emplace_back(row[0], row[1], row[2]);
  }
  return points;
}

TEST(Registration, RealPairRecoversTheReferenceTransform) {
  LAS_SKIP_WITHOUT_SHARED("data/registration/source.ply");
  const std::string dir = common::testing::sharedDataDir() + "/data/registration/";
  const std::vector<Eigen::Vector3d> source = readPly(dir + "source.ply");
  const std::vector<Eigen::Vector3d> target = readPly(dir + "target.ply");
  ASSERT_GT(source.size(), 50000U) << dir;
  ASSERT_GT(target.size(), 50000U);
  Eigen::Matrix4d reference;
  std::ifstream t(dir + "T_target_source.txt");
  for (int i = 0; i < 16; ++i) t >> reference(i / 4, i % 4);
  ASSERT_TRUE(t);

  LioConfig config;
  config.map_voxel_size = 1.0;
  config.map_points_per_voxel = 40;
  LocalMaps maps(config);
  maps.planes.add(voxelDownsample(target, 0.1));
  const std::vector<Eigen::Vector3d> scan = voxelDownsample(source, 0.25);
  const ScanMatcher matcher(config);
  const Eigen::Isometry3d estimate =
      matcher.align(maps, scan, {}, Eigen::Isometry3d::Identity(), 8);

  const Eigen::Isometry3d truth(reference);
  const Eigen::Isometry3d error = truth.inverse() * estimate;
  const double translation_error = error.translation().norm();
  const double rotation_error_deg = logSo3(error.linear()).norm() * 180.0 / M_PI;
  EXPECT_LT(translation_error, 0.02);
  EXPECT_LT(rotation_error_deg, 0.2);
  // The identity start is 0.5 m off: registration did move it.
  EXPECT_GT(truth.translation().norm(), 0.4);
  RecordProperty("translation_error_m", std::to_string(translation_error));
  RecordProperty("rotation_error_deg", std::to_string(rotation_error_deg));
}

}  // namespace
}  // namespace lidar_active_slam::lio
