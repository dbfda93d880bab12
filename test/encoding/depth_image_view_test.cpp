#include "lidar_active_slam/encoding/depth_image_view.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace lidar_active_slam::encoding {
namespace {

DepthImage image(int height, int width, float value) {
  DepthImage out;
  out.height = height;
  out.width = width;
  out.range.assign(static_cast<std::size_t>(height * width), value);
  return out;
}

TEST(DepthView, NearIsBrightFarIsDarkNoReturnIsBlack) {
  DepthImage in = image(2, 5, 80.0f);
  in.range[0] = 0.4f;   // nearest: white
  in.range[1] = 10.2f;  // half way between 0.4 and 20
  in.range[2] = 20.0f;  // far: darkest grey
  in.range[3] = 50.0f;  // beyond far_range but a return: darkest grey, not black
  in.range[4] = std::numeric_limits<float>::quiet_NaN();
  DepthViewConfig config;
  config.row_scale = 1;
  const auto out = drawDepthView(in, 80.0, config);
  ASSERT_EQ(out.size(), 10u);
  EXPECT_EQ(out[0], 255);
  EXPECT_EQ(out[1], std::lround(255.0 - 0.5 * 215.0));
  EXPECT_EQ(out[2], 40);
  EXPECT_EQ(out[3], 40);
  EXPECT_EQ(out[4], 0);
  for (int col = 0; col < 5; ++col) EXPECT_EQ(out[5 + col], 0) << "no return at column " << col;
}

TEST(DepthView, OrderOfRangesIsKept) {
  DepthImage in = image(1, 64, 0.0f);
  for (int col = 0; col < 64; ++col) in.range[col] = 0.4f + 0.3f * static_cast<float>(col);
  DepthViewConfig config;
  config.row_scale = 1;
  const auto out = drawDepthView(in, 80.0, config);
  for (int col = 1; col < 64; ++col) EXPECT_LE(out[col], out[col - 1]) << col;
  EXPECT_GT(out[0], out[63]);
}

TEST(DepthView, RowsAreRepeated) {
  DepthImage in = image(3, 4, 5.0f);
  in.range[4] = 1.0f;  // row 1, column 0
  DepthViewConfig config;
  config.row_scale = 4;
  const auto out = drawDepthView(in, 80.0, config);
  ASSERT_EQ(out.size(), 3u * 4u * 4u);
  for (int row = 0; row < 12; ++row) {
    const bool in_row_1 = row / 4 == 1;
    EXPECT_EQ(out[static_cast<std::size_t>(row * 4)] > out[static_cast<std::size_t>(row * 4 + 1)],
              in_row_1)
        << row;
  }
}

TEST(DepthView, ValidateNamesTheField) {
  DepthViewConfig config;
  EXPECT_EQ(config.validate(), "");
  config.far_range = 0.1;
  EXPECT_NE(config.validate().find("view_far_range"), std::string::npos);
  config = DepthViewConfig();
  config.row_scale = 0;
  EXPECT_NE(config.validate().find("view_row_scale"), std::string::npos);
  config = DepthViewConfig();
  config.near_range = -1.0;
  EXPECT_NE(config.validate().find("view_near_range"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::encoding
