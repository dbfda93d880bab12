#include "lidar_active_slam/mapping/octomap_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <future>
#include <memory>
#include <thread>

#include <gtest/gtest.h>

#include "room_scan.hpp"

namespace lidar_active_slam::mapping {
namespace {

OctoMapConfig smallConfig() {
  OctoMapConfig config;
  config.max_range = 8.0;
  return config;
}

double eastWall(const OctoMapWorker& worker) {
  // The +1 deg beam meets the wall x = 10 at z ~ 0.66 from the sensor at (3, 0.5, 0.5).
  return std::max(worker.occupancyAt(9.9, 0.5, 0.7), worker.occupancyAt(10.1, 0.5, 0.7));
}

TEST(OctoMapWorker, ForegroundInsertsAtOnce) {
  OctoMapWorker worker(smallConfig(), false);
  const auto points = testing::roomScanInMap(common::BoxRoom{}, 3.0, 0.5, 0.5);
  EXPECT_EQ(worker.submit(points, 3.0, 0.5, 0.5, 0.5), points.size());
  EXPECT_EQ(worker.inserted(), 1U);
  EXPECT_GT(eastWall(worker), 0.5);
}

TEST(OctoMapWorker, BackgroundInsertsTheLatestScanAndCountsTheRest) {
  OctoMapWorker worker(smallConfig(), true);
  const auto points = testing::roomScanInMap(common::BoxRoom{}, 3.0, 0.5, 0.5);
  for (int i = 0; i < 6; ++i) worker.submit(points, 3.0, 0.5, 0.5, 0.5);
  worker.waitIdle();
  EXPECT_EQ(worker.inserted() + worker.dropped(), 6U);
  EXPECT_GE(worker.inserted(), 1U);
  EXPECT_GT(eastWall(worker), 0.5);
  std::vector<std::array<float, 3>> voxels;
  EXPECT_TRUE(worker.tryOccupiedVoxels(&voxels));  // idle: the lock is free
  EXPECT_EQ(voxels.size(), worker.occupiedVoxels().size());
  EXPECT_GT(voxels.size(), 100U);
}

TEST(OctoMapWorker, StopsWithWorkPending) {
  const auto points = testing::roomScanInMap(common::BoxRoom{}, 3.0, 0.5, 0.5);
  auto worker = std::make_unique<OctoMapWorker>(smallConfig(), true);
  worker->submit(points, 3.0, 0.5, 0.5, 0.5);
  worker->submit(points, 3.0, 0.5, 0.5, 0.5);
  // The destructor runs on its own thread: it must finish the insertion in progress, drop the
  // waiting scan and join within seconds (one insertion of this room takes milliseconds).
  std::promise<void> stopped;
  std::future<void> done = stopped.get_future();
  std::thread([&worker, &stopped] {
    worker.reset();
    stopped.set_value();
  }).detach();
  if (done.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
    ADD_FAILURE() << "~OctoMapWorker hung with a scan pending";
    std::_Exit(1);  // the hung thread would keep the test binary alive
  }
  EXPECT_EQ(worker, nullptr);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
