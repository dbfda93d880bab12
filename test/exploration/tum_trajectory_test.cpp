#include "lidar_active_slam/exploration/tum_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("las_tum_" + name)).string();
}

TEST(TumTrajectory, WritesWhatItReadsBack) {
  TumTrajectory trajectory;
  for (int i = 0; i < 5; ++i) {
    TumPose p;
    p.time = 100.0 + 0.1 * i;
    p.x = 1.5 * i;
    p.y = -0.25 * i;
    p.z = 0.01;
    p.qz = std::sin(0.1 * i);
    p.qw = std::cos(0.1 * i);
    ASSERT_TRUE(trajectory.add(p));
  }
  const std::string path = tempPath("round_trip.tum");
  trajectory.write(path);
  const std::vector<TumPose> back = readTum(path);
  ASSERT_EQ(back.size(), 5u);
  for (std::size_t i = 0; i < back.size(); ++i) {
    const TumPose& a = trajectory.poses()[i];
    EXPECT_NEAR(back[i].time, a.time, 1e-6);
    EXPECT_NEAR(back[i].x, a.x, 1e-6);
    EXPECT_NEAR(back[i].y, a.y, 1e-6);
    EXPECT_NEAR(back[i].qz, a.qz, 1e-9);
    EXPECT_NEAR(back[i].qw, a.qw, 1e-9);
  }
  std::remove(path.c_str());
}

TEST(TumTrajectory, RefusesBadAndOutOfOrderPoses) {
  TumTrajectory trajectory;
  TumPose p;
  p.time = 1.0;
  EXPECT_TRUE(trajectory.add(p));
  EXPECT_FALSE(trajectory.add(p)) << "same time again";
  p.time = 0.5;
  EXPECT_FALSE(trajectory.add(p)) << "older";
  p.time = 2.0;
  p.x = std::nan("");
  EXPECT_FALSE(trajectory.add(p)) << "NaN";
  p.x = 0.0;
  p.qw = 0.5;
  EXPECT_FALSE(trajectory.add(p)) << "not a unit quaternion";
  EXPECT_EQ(trajectory.poses().size(), 1u);
}

TEST(TumTrajectory, ReadNamesTheBadLine) {
  const std::string path = tempPath("bad.tum");
  {
    std::ofstream out(path);
    out << "# comment\n\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n";
  }
  try {
    readTum(path);
    FAIL() << "a seven-number line was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(":4:"), std::string::npos) << error.what();
  }
  {
    std::ofstream out(path);
    out << "1 0 0 0 0 0 0 1 9\n";
  }
  EXPECT_THROW(readTum(path), std::runtime_error);
  std::remove(path.c_str());
  EXPECT_THROW(readTum(path), std::runtime_error) << "missing file";
}

}  // namespace
}  // namespace lidar_active_slam::exploration
