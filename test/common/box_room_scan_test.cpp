#include "lidar_active_slam/common/box_room_scan.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/fast_math.hpp"

namespace lidar_active_slam::common {
namespace {

TEST(BoxRoomScan, HorizontalBeamHitsTheWallAhead) {
  const BoxRoom room;  // x in [-10, 10], y in [-6, 6]
  EXPECT_NEAR(boxRoomRange(room, 0.0, 0.0, 1.0, 0.0, 0.0), 10.0, 1e-12);
  EXPECT_NEAR(boxRoomRange(room, 0.0, 0.0, 1.0, M_PI / 2, 0.0), 6.0, 1e-12);
  EXPECT_NEAR(boxRoomRange(room, 2.0, 0.0, 1.0, M_PI, 0.0), 12.0, 1e-12);
  // Straight down from 1 m hits the floor at 1 m.
  EXPECT_NEAR(boxRoomRange(room, 0.0, 0.0, 1.0, 0.0, -M_PI / 2), 1.0, 1e-12);
}

TEST(BoxRoomScan, Vlp16PatternHasEveryBeamAndTime) {
  const SpinningLidarPattern pattern;
  const LidarScan scan = scanBoxRoom(BoxRoom{}, pattern, 0.0, 0.0, 0.5);
  ASSERT_EQ(scan.points.size(), 16U * 1800U);
  EXPECT_TRUE(scan.has_ring);
  for (const LidarPoint& p : scan.points) {
    ASSERT_LT(p.ring, 16);
    ASSERT_GE(p.time, 0.0F);
    ASSERT_LT(p.time, 0.1F);
    const double elevation = std::atan2(p.z, std::hypot(p.x, p.y));
    EXPECT_NEAR(elevation, (-15.0 + 2.0 * p.ring) * M_PI / 180.0, 1e-5);
  }
}

TEST(FastMath, Atan2MatchesTheLibraryEverywhere) {
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double angle = -M_PI + 2.0 * M_PI * i / 100000.0;
    for (const double radius : {1e-3, 1.0, 250.0}) {
      const auto x = static_cast<float>(radius * std::cos(angle));
      const auto y = static_cast<float>(radius * std::sin(angle));
      worst =
          std::max(worst, std::fabs(double{fastAtan2(y, x)} - std::atan2(double{y}, double{x})));
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(fastAtan2(0.0F, 0.0F), 0.0F);
  EXPECT_NEAR(fastAtan2(0.0F, -1.0F), M_PI, 1e-6);
}

}  // namespace
}  // namespace lidar_active_slam::common
