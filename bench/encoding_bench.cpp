// Depth-image encoding of one full VLP-16 revolution (16 x 1800 = 28,800 points), against PCL's
// RangeImageSpherical built from the same cloud at the same resolution, in the same run.
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/range_image/range_image_spherical.h>

#include <cmath>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/encoding/depth_image_encoder.hpp"

namespace {

using lidar_active_slam::common::BoxRoom;
using lidar_active_slam::common::LidarScan;
using lidar_active_slam::common::SpinningLidarPattern;
namespace encoding = lidar_active_slam::encoding;

const LidarScan& revolution() {
  static const LidarScan scan = lidar_active_slam::common::scanBoxRoom(
      BoxRoom{-30, 45, -20, 25, 6}, SpinningLidarPattern{}, 1.0, 2.0, 0.6);
  return scan;
}

void encodeWith(benchmark::State& state, encoding::RowSource source) {
  encoding::DepthImageConfig config;
  config.row_source = source;
  encoding::DepthImageEncoder encoder(config);
  encoding::DepthImage image;
  const LidarScan& scan = revolution();
  for (auto _ : state) {
    encoder.encode(scan, &image);
    benchmark::DoNotOptimize(image.range.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * scan.points.size()));
}

void BM_DepthImageEncoderRing(benchmark::State& state) {
  encodeWith(state, encoding::RowSource::kRing);
}
void BM_DepthImageEncoderElevation(benchmark::State& state) {
  encodeWith(state, encoding::RowSource::kElevation);
}

void BM_DepthImageReference(benchmark::State& state) {
  const LidarScan& scan = revolution();
  for (auto _ : state) {
    encoding::DepthImage image =
        encoding::encodeDepthImageReference(encoding::DepthImageConfig{}, scan);
    benchmark::DoNotOptimize(image.range.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * scan.points.size()));
}

void BM_PclRangeImageSpherical(benchmark::State& state) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& p : revolution().points) cloud.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  pcl::RangeImageSpherical image;
  const float column = static_cast<float>(2.0 * M_PI / 256.0);
  const float row = static_cast<float>(2.0 * M_PI / 180.0);
  for (auto _ : state) {
    image.createFromPointCloud(cloud, column, row, static_cast<float>(2.0 * M_PI),
                               static_cast<float>(32.0 * M_PI / 180.0), Eigen::Affine3f::Identity(),
                               pcl::RangeImage::LASER_FRAME, 0.0F, 0.4F, 0);
    benchmark::DoNotOptimize(image.points.data());
  }
  state.counters["image_width"] = static_cast<double>(image.width);
  state.counters["image_height"] = static_cast<double>(image.height);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * cloud.size()));
}

}  // namespace

BENCHMARK(BM_DepthImageEncoderRing)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DepthImageEncoderElevation)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DepthImageReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PclRangeImageSpherical)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
