#include "lidar_active_slam/ros/image_conversion.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::ros_conversions {
namespace {

TEST(ImageConversion, RoundTripKeepsEveryPixel) {
  encoding::DepthImage image;
  image.height = 2;
  image.width = 3;
  image.range = {1.0F, 2.0F, 3.0F, 4.0F, 5.0F, 6.5F};
  const sensor_msgs::Image msg = toImageMsg(image, std_msgs::Header());
  EXPECT_EQ(msg.encoding, "32FC1");
  EXPECT_EQ(msg.step, 12U);
  const encoding::DepthImage back = fromImageMsg(msg);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.range, image.range);
}

// Regressions (fuzzing, test/fuzz/regressions/image/): an empty image made memcpy take a null
// pointer (undefined even for 0 bytes), and no columns with 4e9 rows looped over every row.
TEST(ImageConversion, EmptyImagesConvertWithoutCopying) {
  const sensor_msgs::Image empty = toImageMsg(encoding::DepthImage{}, std_msgs::Header());
  EXPECT_TRUE(empty.data.empty());
  const encoding::DepthImage back = fromImageMsg(empty);
  EXPECT_TRUE(back.range.empty());
  sensor_msgs::Image tall;
  tall.encoding = "32FC1";
  tall.height = 4000000000U;
  tall.width = 0;
  tall.step = 0;
  EXPECT_TRUE(fromImageMsg(tall).range.empty());
}

TEST(ImageConversion, RefusesOtherEncodingsAndShortData) {
  sensor_msgs::Image msg;
  msg.encoding = "mono8";
  EXPECT_THROW(fromImageMsg(msg), std::invalid_argument);
  msg.encoding = "32FC1";
  msg.height = 2;
  msg.width = 2;
  msg.step = 8;
  msg.data.resize(15);
  EXPECT_THROW(fromImageMsg(msg), std::invalid_argument);
  msg.step = 4;  // shorter than a row
  msg.data.resize(16);
  EXPECT_THROW(fromImageMsg(msg), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
