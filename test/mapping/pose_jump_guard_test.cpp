#include "lidar_active_slam/mapping/pose_jump_guard.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace lidar_active_slam::mapping {
namespace {

using Verdict = PoseJumpGuard::Verdict;

TEST(PoseJumpGuard, MotionIsAcceptedAndASingleJumpRefused) {
  PoseJumpGuard guard(PoseJumpConfig{});
  EXPECT_EQ(guard.check({0.0, 0.0, 0.0, 0.0}), Verdict::kAccepted);
  EXPECT_EQ(guard.check({0.1, 0.0, 0.0, 0.05}), Verdict::kAccepted);
  EXPECT_EQ(guard.check({50.0, 0.0, 0.0, 0.05}), Verdict::kJumpRefused);
  EXPECT_EQ(guard.check({0.2, 0.0, 0.0, 0.1}), Verdict::kAccepted);
  EXPECT_EQ(guard.check({0.2, 0.0, 0.0, 2.0}), Verdict::kJumpRefused);            // 1.9 rad turn
  EXPECT_EQ(guard.check({0.3, 0.0, 0.0, 0.1 - 2.0 * M_PI}), Verdict::kAccepted);  // wraps
}

TEST(PoseJumpGuard, AConsistentNewPlaceIsARelocalisation) {
  PoseJumpConfig config;
  config.confirm_scans = 3;
  PoseJumpGuard guard(config);
  EXPECT_EQ(guard.check({0.0, 0.0, 0.0, 0.0}), Verdict::kAccepted);
  EXPECT_EQ(guard.check({30.0, 0.0, 0.0, 0.0}), Verdict::kJumpRefused);
  EXPECT_EQ(guard.check({30.1, 0.0, 0.0, 0.0}), Verdict::kJumpRefused);
  EXPECT_EQ(guard.check({30.2, 0.0, 0.0, 0.0}), Verdict::kJumpRefused);
  EXPECT_EQ(guard.check({30.3, 0.0, 0.0, 0.0}), Verdict::kRelocalised);
  EXPECT_EQ(guard.check({30.4, 0.0, 0.0, 0.0}), Verdict::kAccepted);
}

TEST(PoseJumpGuard, ConfigErrorsNameTheField) {
  PoseJumpConfig config;
  EXPECT_EQ(config.validate(), "");
  config.max_translation = 0.0;
  EXPECT_NE(config.validate().find("max_pose_jump"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
