#include "lidar_active_slam/common/input_watch.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::common {
namespace {

TEST(InputWatch, QuietWhileMessagesArrive) {
  InputWatch watch(3.0, 10.0);
  watch.watch("/velodyne_points", "a PointCloud2", 0.0);
  for (double t = 0.1; t < 20.0; t += 0.1) {
    watch.arrived("/velodyne_points", t);
    EXPECT_TRUE(watch.due(t).empty()) << "at " << t;
  }
}

TEST(InputWatch, NamesTopicAndWhatItWaitsFor) {
  InputWatch watch(3.0, 10.0);
  watch.watch("/lio/odometry", "nav_msgs/Odometry in frame odom", 0.0);
  EXPECT_TRUE(watch.due(2.9).empty());
  const auto due = watch.due(3.5);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_NE(due[0].find("/lio/odometry"), std::string::npos) << due[0];
  EXPECT_NE(due[0].find("frame odom"), std::string::npos) << due[0];
  EXPECT_NE(due[0].find("no message"), std::string::npos) << due[0];
  EXPECT_NE(due[0].find("3.5 s"), std::string::npos) << due[0];
}

TEST(InputWatch, RepeatsOnlyAfterThePeriod) {
  InputWatch watch(3.0, 10.0);
  watch.watch("/a", "A", 0.0);
  EXPECT_EQ(watch.due(4.0).size(), 1u);
  EXPECT_TRUE(watch.due(5.0).empty());
  EXPECT_TRUE(watch.due(13.9).empty());
  EXPECT_EQ(watch.due(14.0).size(), 1u);
}

TEST(InputWatch, InputThatStopsIsReportedAsStoppedAndAgainAfterRecovery) {
  InputWatch watch(3.0, 10.0);
  watch.watch("/a", "A", 0.0);
  watch.watch("/b", "B", 0.0);
  watch.arrived("/a", 1.0);
  watch.arrived("/b", 1.0);
  watch.arrived("/b", 4.5);
  auto due = watch.due(4.5);  // /a silent 3.5 s, /b fresh
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].rfind("nothing on /a for 3.5 s", 0), 0u) << due[0];
  watch.arrived("/a", 5.0);
  EXPECT_TRUE(watch.due(6.0).empty());
  due = watch.due(8.5);  // silent again: reported at once, not after repeat_after
  ASSERT_EQ(due.size(), 2u);
  EXPECT_DOUBLE_EQ(watch.silentFor("/a", 8.5), 3.5);
  EXPECT_DOUBLE_EQ(watch.silentFor("/unknown", 8.5), -1.0);
}

TEST(InputWatch, UnknownTopicsAreIgnoredAndRewatchingKeepsOneEntry) {
  InputWatch watch(1.0, 1.0);
  watch.arrived("/nobody", 0.5);
  EXPECT_TRUE(watch.due(5.0).empty());
  watch.watch("/a", "A", 0.0);
  watch.watch("/a", "A in frame map", 0.0);
  const auto due = watch.due(2.0);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_NE(due[0].find("frame map"), std::string::npos);
}

TEST(InputWatch, RefusesBadPeriods) {
  EXPECT_THROW(InputWatch(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(InputWatch(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(InputWatch(std::nan(""), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::common
