#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/box_room_scan.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

using sensor_msgs::PointField;

// Builds PointCloud2 messages of any layout, the way a driver would.
class CloudBuilder {
 public:
  CloudBuilder(std::uint32_t point_step, bool big_endian) : big_endian_(big_endian) {
    msg_.point_step = point_step;
    msg_.is_bigendian = big_endian;
    msg_.header.stamp.fromSec(1000.0);
    msg_.header.frame_id = "velodyne";
  }
  CloudBuilder& field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
    PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    msg_.fields.push_back(f);
    return *this;
  }
  // Appends one point; values are given per field in field order.
  CloudBuilder& point(const std::vector<double>& values) {
    std::vector<std::uint8_t> bytes(msg_.point_step, 0xAB);  // padding is garbage
    for (std::size_t i = 0; i < msg_.fields.size(); ++i) {
      write(msg_.fields[i], values[i], bytes.data());
    }
    msg_.data.insert(msg_.data.end(), bytes.begin(), bytes.end());
    ++count_;
    return *this;
  }
  sensor_msgs::PointCloud2 build(std::uint32_t height = 1, std::uint32_t row_padding = 0) {
    sensor_msgs::PointCloud2 msg = msg_;
    msg.height = height;
    msg.width = count_ / height;
    msg.row_step = msg.width * msg.point_step + row_padding;
    if (row_padding > 0) {
      msg.data.clear();
      for (std::uint32_t row = 0; row < height; ++row) {
        const auto begin = msg_.data.begin() + row * msg.width * msg.point_step;
        msg.data.insert(msg.data.end(), begin, begin + msg.width * msg.point_step);
        msg.data.insert(msg.data.end(), row_padding, 0);
      }
    }
    return msg;
  }

 private:
  template <typename T>
  void store(T value, std::uint8_t* out) const {
    std::uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (big_endian_) std::reverse(bytes, bytes + sizeof(T));
    std::memcpy(out, bytes, sizeof(T));
  }
  void write(const PointField& f, double v, std::uint8_t* point) const {
    std::uint8_t* out = point + f.offset;
    switch (f.datatype) {
      case PointField::UINT8:
        store(static_cast<std::uint8_t>(v), out);
        break;
      case PointField::UINT16:
        store(static_cast<std::uint16_t>(v), out);
        break;
      case PointField::UINT32:
        store(static_cast<std::uint32_t>(v), out);
        break;
      case PointField::INT32:
        store(static_cast<std::int32_t>(v), out);
        break;
      case PointField::FLOAT32:
        store(static_cast<float>(v), out);
        break;
      case PointField::FLOAT64:
        store(v, out);
        break;
      default:
        break;
    }
  }
  sensor_msgs::PointCloud2 msg_;
  bool big_endian_;
  std::uint32_t count_ = 0;
};

CloudBuilder velodyneLayout(bool big_endian = false) {
  CloudBuilder builder(32, big_endian);  // velodyne's PCL point: 16-byte xyz, padded to 32
  builder.field("x", 0, PointField::FLOAT32)
      .field("y", 4, PointField::FLOAT32)
      .field("z", 8, PointField::FLOAT32)
      .field("intensity", 16, PointField::FLOAT32)
      .field("ring", 20, PointField::UINT16)
      .field("time", 24, PointField::FLOAT32);
  return builder;
}

TEST(PointCloudConversion, VelodyneLayout) {
  const sensor_msgs::PointCloud2 msg =
      velodyneLayout().point({1, 2, 3, 40, 7, 0.05}).point({-1, 0.5, 0, 10, 15, 0.09}).build();
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok) << result.error;
  EXPECT_EQ(result.time_source, TimeSource::kRelativeSeconds);
  ASSERT_EQ(scan.points.size(), 2U);
  EXPECT_TRUE(scan.has_ring);
  EXPECT_TRUE(scan.has_time);
  EXPECT_DOUBLE_EQ(scan.stamp, 1000.0);
  EXPECT_EQ(scan.frame_id, "velodyne");
  EXPECT_FLOAT_EQ(scan.points[0].x, 1.0F);
  EXPECT_FLOAT_EQ(scan.points[0].y, 2.0F);
  EXPECT_FLOAT_EQ(scan.points[0].z, 3.0F);
  EXPECT_FLOAT_EQ(scan.points[0].intensity, 40.0F);
  EXPECT_EQ(scan.points[0].ring, 7);
  EXPECT_FLOAT_EQ(scan.points[1].time, 0.09F);
}

TEST(PointCloudConversion, BigEndianAndOrganisedWithRowPadding) {
  CloudBuilder builder = velodyneLayout(true);
  for (int i = 0; i < 6; ++i) builder.point({1.0 * i, -2.0 * i, 0.5, 3, double(i % 3), 0.01 * i});
  const sensor_msgs::PointCloud2 msg = builder.build(3, 12);
  ASSERT_EQ(msg.width, 2U);
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(scan.points.size(), 6U);
  for (int i = 0; i < 6; ++i) {
    EXPECT_FLOAT_EQ(scan.points[i].x, static_cast<float>(i));
    EXPECT_FLOAT_EQ(scan.points[i].y, -2.0F * static_cast<float>(i));
    EXPECT_EQ(scan.points[i].ring, i % 3);
    EXPECT_NEAR(scan.points[i].time, 0.01 * i, 1e-7);
  }
}

TEST(PointCloudConversion, RslidarLayoutAbsoluteTimestamps) {
  CloudBuilder builder(32, false);
  builder.field("x", 0, PointField::FLOAT32)
      .field("y", 4, PointField::FLOAT32)
      .field("z", 8, PointField::FLOAT32)
      .field("intensity", 12, PointField::FLOAT32)
      .field("ring", 16, PointField::UINT16)
      .field("timestamp", 24, PointField::FLOAT64);
  const sensor_msgs::PointCloud2 msg =
      builder.point({1, 1, 1, 5, 2, 1000.025}).point({2, 2, 2, 5, 3, 1000.075}).build();
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok) << result.error;
  EXPECT_EQ(result.time_source, TimeSource::kAbsoluteSeconds);
  EXPECT_NEAR(scan.points[0].time, 0.025, 1e-6);
  EXPECT_NEAR(scan.points[1].time, 0.075, 1e-6);
}

TEST(PointCloudConversion, OusterLayoutNanoseconds) {
  CloudBuilder builder(48, false);
  builder.field("x", 0, PointField::FLOAT32)
      .field("y", 4, PointField::FLOAT32)
      .field("z", 8, PointField::FLOAT32)
      .field("intensity", 16, PointField::FLOAT32)
      .field("t", 20, PointField::UINT32)
      .field("reflectivity", 24, PointField::UINT16)
      .field("ring", 26, PointField::UINT8)
      .field("range", 32, PointField::UINT32);
  const sensor_msgs::PointCloud2 msg = builder.point({3, 0, 0, 9, 50000000, 7, 63, 3000}).build();
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok) << result.error;
  EXPECT_EQ(result.time_source, TimeSource::kRelativeNanoseconds);
  EXPECT_NEAR(scan.points[0].time, 0.05, 1e-7);
  EXPECT_EQ(scan.points[0].ring, 63);
}

TEST(PointCloudConversion, AzimuthTimeWithoutTimeField) {
  CloudBuilder builder(16, false);
  builder.field("x", 0, PointField::FLOAT32)
      .field("y", 4, PointField::FLOAT32)
      .field("z", 8, PointField::FLOAT32);
  // Clockwise from +x: +x, -y (a quarter turn later), -x, +y.
  const sensor_msgs::PointCloud2 msg =
      builder.point({1, 0, 0}).point({0, -1, 0}).point({-1, 0, 0}).point({0, 1, 0}).build();
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok) << result.error;
  EXPECT_EQ(result.time_source, TimeSource::kAzimuth);
  EXPECT_FALSE(scan.has_time);
  EXPECT_FALSE(scan.has_ring);
  EXPECT_NEAR(scan.points[0].time, 0.0, 1e-6);
  EXPECT_NEAR(scan.points[1].time, 0.025, 1e-6);
  EXPECT_NEAR(scan.points[2].time, 0.05, 1e-6);
  EXPECT_NEAR(scan.points[3].time, 0.075, 1e-6);
  EXPECT_EQ(scan.points[0].ring, common::kNoRing);
}

TEST(PointCloudConversion, NonFinitePointsAreDroppedAndCounted) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const sensor_msgs::PointCloud2 msg = velodyneLayout()
                                           .point({1, 2, 3, 1, 0, 0})
                                           .point({nan, 2, 3, 1, 1, 0})
                                           .point({1, inf, 3, 1, 2, 0})
                                           .point({1, 2, -inf, 1, 3, 0})
                                           .build();
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok);
  EXPECT_EQ(scan.points.size(), 1U);
  EXPECT_EQ(result.dropped_nonfinite, 3U);
}

TEST(PointCloudConversion, Float64BeyondFloatRangeIsDroppedAsNonFinite) {
  // Finite as doubles, infinite as the floats of a LidarPoint (found by fuzzing).
  const sensor_msgs::PointCloud2 msg = CloudBuilder(24, false)
                                           .field("x", 0, PointField::FLOAT64)
                                           .field("y", 8, PointField::FLOAT64)
                                           .field("z", 16, PointField::FLOAT64)
                                           .point({1, 2, 3})
                                           .point({1e300, 2, 3})
                                           .point({1, -1e39, 3})
                                           .point({1, 2, 3.5e38})
                                           .build();
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(scan.points.size(), 1U);
  EXPECT_FLOAT_EQ(scan.points[0].x, 1.0F);
  EXPECT_EQ(result.dropped_nonfinite, 3U);
}

TEST(PointCloudConversion, IntensityThatIsNoFiniteFloatReadsAsZeroAndIsCounted) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const std::uint8_t type : {PointField::FLOAT32, PointField::FLOAT64}) {
    const sensor_msgs::PointCloud2 msg = CloudBuilder(32, false)
                                             .field("x", 0, PointField::FLOAT32)
                                             .field("y", 4, PointField::FLOAT32)
                                             .field("z", 8, PointField::FLOAT32)
                                             .field("intensity", 16, type)
                                             .point({1, 2, 3, 7.5})
                                             .point({1, 2, 3, nan})
                                             .point({1, 2, 3, -inf})
                                             .point({1, 2, 3, 1e300})
                                             .point({1, 2, 3, -3.5e38})
                                             .build();
    common::LidarScan scan;
    const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
    ASSERT_TRUE(result.ok) << result.error;
    ASSERT_EQ(scan.points.size(), 5U) << "a bad intensity does not cost the point";
    EXPECT_FLOAT_EQ(scan.points[0].intensity, 7.5F);
    for (std::size_t i = 1; i < scan.points.size(); ++i) {
      // As FLOAT32 the builder already makes 1e300 and -3.5e38 infinite.
      EXPECT_EQ(scan.points[i].intensity, 0.0F) << "point " << i;
    }
    EXPECT_EQ(result.invalid_intensity, 4U);
    EXPECT_EQ(result.dropped_nonfinite, 0U);
  }
}

TEST(PointCloudConversion, TimeThatIsNoFiniteFloatDropsThePointAsNonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Relative seconds, FLOAT32 and FLOAT64, and absolute FLOAT64 stamps (the scan is at 1000 s).
  struct Layout {
    const char* name;
    std::uint8_t type;
    double good;
  };
  for (const Layout& layout :
       {Layout{"time", PointField::FLOAT32, 0.05}, Layout{"time", PointField::FLOAT64, 0.05},
        Layout{"timestamp", PointField::FLOAT64, 1000.05}}) {
    const sensor_msgs::PointCloud2 msg = CloudBuilder(24, false)
                                             .field("x", 0, PointField::FLOAT32)
                                             .field("y", 4, PointField::FLOAT32)
                                             .field("z", 8, PointField::FLOAT32)
                                             .field(layout.name, 16, layout.type)
                                             .point({1, 2, 3, layout.good})
                                             .point({1, 2, 3, nan})
                                             .point({1, 2, 3, inf})
                                             .point({1, 2, 3, -1e300})
                                             .point({1, 2, 3, 1e39})
                                             .build();
    common::LidarScan scan;
    const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
    ASSERT_TRUE(result.ok) << layout.name << ": " << result.error;
    ASSERT_EQ(scan.points.size(), 1U) << layout.name;
    EXPECT_NEAR(scan.points[0].time, 0.05, 1e-4) << layout.name;
    EXPECT_EQ(result.dropped_nonfinite, 4U) << layout.name;
    EXPECT_TRUE(scan.has_time);
  }
}

TEST(PointCloudConversion, RoundTripOfTheVelodyneWriter) {
  const common::LidarScan original =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.0, 0.0, 0.5);
  common::LidarScan back;
  const CloudConversionResult result =
      fromPointCloud2(toPointCloud2(original), CloudConversionConfig{}, &back);
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(back.points.size(), original.points.size());
  for (std::size_t i = 0; i < back.points.size(); i += 97) {
    EXPECT_EQ(back.points[i].x, original.points[i].x);
    EXPECT_EQ(back.points[i].ring, original.points[i].ring);
    EXPECT_EQ(back.points[i].time, original.points[i].time);
  }
}

void expectRefused(const sensor_msgs::PointCloud2& msg, const std::string& words) {
  common::LidarScan scan;
  scan.points.resize(3);
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.error.find(words), std::string::npos) << result.error;
  EXPECT_TRUE(scan.points.empty());
}

TEST(PointCloudConversion, BadInputIsRefusedWithAReason) {
  CloudBuilder no_z(12, false);
  no_z.field("x", 0, PointField::FLOAT32).field("y", 4, PointField::FLOAT32);
  expectRefused(no_z.point({1, 2}).build(), "missing field 'z'");

  CloudBuilder int_x(12, false);
  int_x.field("x", 0, PointField::INT32)
      .field("y", 4, PointField::FLOAT32)
      .field("z", 8, PointField::FLOAT32);
  expectRefused(int_x.point({1, 2, 3}).build(), "field 'x' has datatype INT32");

  CloudBuilder float_ring = velodyneLayout();
  sensor_msgs::PointCloud2 msg = float_ring.point({1, 2, 3, 4, 5, 6}).build();
  msg.fields[4].datatype = PointField::FLOAT32;
  expectRefused(msg, "field 'ring' has datatype FLOAT32");

  msg = velodyneLayout().point({1, 2, 3, 4, 5, 6}).point({1, 2, 3, 4, 5, 6}).build();
  msg.data.resize(msg.data.size() - 1);
  expectRefused(msg, "need 64");

  msg = velodyneLayout().point({1, 2, 3, 4, 5, 6}).build();
  msg.fields[2].offset = 30;
  expectRefused(msg, "does not fit in point_step");

  msg = velodyneLayout().point({1, 2, 3, 4, 5, 6}).build();
  msg.row_step = 8;
  expectRefused(msg, "row_step 8");

  msg = velodyneLayout().point({1, 2, 3, 4, 5, 6}).build();
  msg.fields[5].datatype = PointField::UINT16;
  expectRefused(msg, "field 'time' has datatype UINT16");
}

TEST(PointCloudConversion, EmptyCloudIsValid) {
  const sensor_msgs::PointCloud2 msg = velodyneLayout().build();
  common::LidarScan scan;
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  EXPECT_TRUE(result.ok) << result.error;
  EXPECT_TRUE(scan.points.empty());
}

// Regression (fuzzing, test/fuzz/regressions/point_cloud/timeout-empty-rows): no columns but 4e9
// rows looped over every empty row for minutes.
TEST(PointCloudConversion, NoColumnsAndBillionsOfRowsIsEmptyAtOnce) {
  sensor_msgs::PointCloud2 msg = velodyneLayout().build();
  msg.width = 0;
  msg.height = 4000000000U;
  common::LidarScan scan;
  const auto start = std::chrono::steady_clock::now();
  const CloudConversionResult result = fromPointCloud2(msg, CloudConversionConfig{}, &scan);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_TRUE(result.ok) << result.error;
  EXPECT_TRUE(scan.points.empty());
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
