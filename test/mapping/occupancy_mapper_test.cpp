#include "lidar_active_slam/mapping/occupancy_mapper.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "room_scan.hpp"

namespace lidar_active_slam::mapping {
namespace {

OccupancyMapperConfig smallConfig() {
  OccupancyMapperConfig config;
  config.octomap.max_range = 15.0;
  config.explorable_area = 240.0;  // the 20 m x 12 m room
  EXPECT_EQ(config.finalise(), "");
  return config;
}

TEST(OccupancyMapper, PoolingFollowsTheLocalMapResolution) {
  OccupancyMapperConfig config;
  EXPECT_EQ(config.finalise(), "");
  EXPECT_EQ(config.grid.pooling, 2);  // 0.4 m pixels over 0.2 m cells
  config.grid.resolution = 0.05;
  EXPECT_EQ(config.finalise(), "");
  EXPECT_EQ(config.grid.pooling, 8);
  config.grid.resolution = 0.3;
  EXPECT_EQ(config.finalise(), "");
  EXPECT_EQ(config.grid.pooling, 1);
  config.octomap_every_n_scans = 0;
  EXPECT_NE(config.finalise().find("octomap_every_n_scans"), std::string::npos);
  config = OccupancyMapperConfig{};
  config.grid.resolution = 0.01;  // 80 m / 0.01 m: a 16,000-cell byte window per side
  EXPECT_NE(config.finalise().find("max_range"), std::string::npos);
}

TEST(OccupancyMapper, DrivingThroughTheRoomExploresItAndRefusesAPoseJump) {
  const common::BoxRoom room;
  OccupancyMapper smooth(smallConfig());
  double last_entropy = smooth.exploration().entropy;
  EXPECT_DOUBLE_EQ(last_entropy, 240.0 / 0.04);  // nothing seen: one bit per cell
  for (int i = 0; i < 20; ++i) {
    const RobotPose robot{-6.0 + 0.6 * i, 0.0, 0.2, 0.0};
    const ScanUpdate update = smooth.insertScan(testing::roomScanInMap(room, robot.x, 0.0, 0.5),
                                                robot.x, 0.0, 0.5, robot);
    ASSERT_EQ(update.pose, PoseJumpGuard::Verdict::kAccepted);
    ASSERT_TRUE(update.grid.accepted);
    if (i == 0) {
      EXPECT_GT(update.octomap_points, 0U);
    }
    const double entropy = smooth.exploration().entropy;
    EXPECT_LE(entropy, last_entropy + 1e-9) << "scan " << i;
    last_entropy = entropy;
  }
  EXPECT_NEAR(smooth.trajectoryLength(), 19 * 0.6, 1e-9);
  const ExplorationStats stats = smooth.exploration();
  // The whole floor is seen (walls land on either side of the boundary, so allow 5 %).
  EXPECT_GT(stats.explored_ratio, 0.95);
  EXPECT_GT(stats.explored_area, 0.95 * 240.0);

  // A pose jump (odometry blunder) changes nothing.
  const std::int64_t information = smooth.grid().informationFixed();
  const RobotPose jumped{400.0, 80.0, 0.2, 0.0};
  const ScanUpdate update = smooth.insertScan(testing::roomScanInMap(room, 5.0, 0.0, 0.5), jumped.x,
                                              jumped.y, 0.5, jumped);
  EXPECT_EQ(update.pose, PoseJumpGuard::Verdict::kJumpRefused);
  EXPECT_FALSE(update.grid.accepted);
  EXPECT_EQ(smooth.grid().informationFixed(), information);
  EXPECT_NEAR(smooth.trajectoryLength(), 19 * 0.6, 1e-9);

  // The local map of a robot at the east end facing west sees the west wall ahead (18 m = 45 px).
  LocalMap local;
  smooth.localMap({5.4, 0.0, 0.2, M_PI}, &local);
  EXPECT_EQ(local.at(127, 127), kLocalMapFree);
  int occupied_ahead = 0;
  for (int row = 127 - 48; row <= 127 - 36; ++row) occupied_ahead += local.at(row, 127) == 1.0F;
  EXPECT_GT(occupied_ahead, 0);
  EXPECT_EQ(local.at(127 - 60, 127), kLocalMapUnknown);  // behind the wall
}

TEST(OccupancyMapper, NonFinitePosesAreRefused) {
  OccupancyMapper mapper(smallConfig());
  const RobotPose bad{std::nan(""), 0.0, 0.0, 0.0};
  const ScanUpdate update = mapper.insertScan(
      testing::roomScanInMap(common::BoxRoom{}, 0.0, 0.0, 0.5), 0.0, 0.0, 0.5, bad);
  EXPECT_FALSE(update.grid.accepted);
  EXPECT_EQ(mapper.grid().tileCount(), 0U);
}

TEST(OccupancyMapper, ResetForgetsTheEpisode) {
  const common::BoxRoom room;
  OccupancyMapper mapper(smallConfig());
  for (int i = 0; i < 3; ++i) {
    const RobotPose robot{-6.0 + 0.6 * i, 0.0, 0.2, 0.0};
    mapper.insertScan(testing::roomScanInMap(room, robot.x, 0.0, 0.5), robot.x, 0.0, 0.5, robot);
  }
  ASSERT_GT(mapper.exploration().explored_area, 10.0);
  ASSERT_GT(mapper.trajectoryLength(), 1.0);
  mapper.reset();
  EXPECT_EQ(mapper.grid().knownCells(), 0U);
  EXPECT_EQ(mapper.grid().tileCount(), 0U);
  EXPECT_DOUBLE_EQ(mapper.exploration().explored_area, 0.0);
  EXPECT_DOUBLE_EQ(mapper.trajectoryLength(), 0.0);
  EXPECT_EQ(mapper.octomap()->occupiedVoxels().size(), 0U);
  // The next episode may start anywhere: no pose jump from the old one.
  const RobotPose elsewhere{300.0, -40.0, 0.2, 1.0};
  const ScanUpdate update = mapper.insertScan(testing::roomScanInMap(room, 0.0, 0.0, 0.5),
                                              elsewhere.x, elsewhere.y, 0.5, elsewhere);
  EXPECT_EQ(update.pose, PoseJumpGuard::Verdict::kAccepted);
  EXPECT_TRUE(update.grid.accepted);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
