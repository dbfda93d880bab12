#include "lidar_active_slam/encoding/depth_image_encoder.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/box_room_scan.hpp"

namespace lidar_active_slam::encoding {
namespace {

constexpr double kDeg = M_PI / 180.0;

common::LidarPoint pointAt(double range, double azimuth, double elevation, int ring = -1) {
  common::LidarPoint p;
  p.x = static_cast<float>(range * std::cos(elevation) * std::cos(azimuth));
  p.y = static_cast<float>(range * std::cos(elevation) * std::sin(azimuth));
  p.z = static_cast<float>(range * std::sin(elevation));
  p.ring = ring < 0 ? common::kNoRing : static_cast<std::uint16_t>(ring);
  return p;
}

DepthImage encode(const DepthImageConfig& config, const common::LidarScan& scan) {
  DepthImageEncoder encoder(config);
  DepthImage image;
  encoder.encode(scan, &image);
  return image;
}

TEST(DepthImageEncoder, PointsLandInTheirPixels) {
  DepthImageConfig config;
  config.row_source = RowSource::kElevation;
  common::LidarScan scan;
  // Straight ahead on the top beam: row 0, column W/2.
  scan.points.push_back(pointAt(5.0, 0.0 + 0.5 * 2 * M_PI / 256, 15.0 * kDeg));
  // 90 deg to the left on the lowest beam: row 15, column W/4 (columns grow clockwise).
  scan.points.push_back(pointAt(7.0, M_PI / 2 - 0.01, -15.0 * kDeg));
  // Just behind, to the right: the first column.
  scan.points.push_back(pointAt(9.0, -M_PI + 0.001, 1.0 * kDeg));
  const DepthImage image = encode(config, scan);
  ASSERT_EQ(image.height, 16);
  ASSERT_EQ(image.width, 256);
  EXPECT_NEAR(image.at(0, 127), 5.0F, 1e-5);  // azimuth just left of +x
  EXPECT_NEAR(image.at(15, 64), 7.0F, 1e-5);
  EXPECT_NEAR(image.at(7, 255), 9.0F, 1e-5);  // elevation +1 deg is the row of the +1 deg beam
  int filled = 0;
  for (const float value : image.range) filled += value != 80.0F;
  EXPECT_EQ(filled, 3);
}

TEST(DepthImageEncoder, CountsThePixelsAReturnFellInto) {
  DepthImageConfig config;
  config.row_source = RowSource::kElevation;
  DepthImageEncoder encoder(config);
  DepthImage image;
  common::LidarScan scan;
  EXPECT_EQ(encoder.encode(scan, &image), 0U) << "an empty scan is blind";
  EXPECT_EQ(image.range.size(), 16U * 256U);
  // Every return too near, too far or not a number: still blind.
  scan.points.push_back(pointAt(0.1, 0.0, 0.0));
  scan.points.push_back(pointAt(120.0, 1.0, 0.0));
  common::LidarPoint nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  scan.points.push_back(nan);
  EXPECT_EQ(encoder.encode(scan, &image), 0U);
  // Two returns in one pixel and one in another: two pixels.
  scan.points.push_back(pointAt(5.0, 0.01, 0.0));
  scan.points.push_back(pointAt(6.0, 0.01, 0.0));
  scan.points.push_back(pointAt(7.0, 2.0, 0.0));
  EXPECT_EQ(encoder.encode(scan, &image), 2U);
  // The count is the number of pixels the reference fills.
  const common::LidarScan room =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.0, 0.0, 0.5);
  const std::size_t returns = encoder.encode(room, &image);
  const DepthImage reference = encodeDepthImageReference(config, room);
  std::size_t filled = 0;
  for (const float value : reference.range) filled += value != 80.0F ? 1U : 0U;
  EXPECT_EQ(returns, filled);
  EXPECT_GT(returns, 0U);
}

TEST(DepthImageEncoder, AzimuthAndElevationConventions) {
  DepthImageEncoder encoder{DepthImageConfig{}};
  EXPECT_EQ(encoder.columnOfAzimuth(-0.001), 128);
  EXPECT_EQ(encoder.columnOfAzimuth(0.001), 127);
  EXPECT_EQ(encoder.columnOfAzimuth(M_PI), 0);
  EXPECT_EQ(encoder.columnOfAzimuth(-M_PI + 1e-9), 255);
  for (int ring = 0; ring < 16; ++ring) {
    const double elevation = (-15.0 + 2.0 * ring) * kDeg;
    EXPECT_EQ(encoder.rowOfElevation(elevation), 15 - ring);
    EXPECT_EQ(encoder.rowOfElevation(elevation + 0.9 * kDeg), 15 - ring);
    EXPECT_EQ(encoder.rowOfElevation(elevation - 0.9 * kDeg), 15 - ring);
  }
  EXPECT_EQ(encoder.rowOfElevation(40 * kDeg), 0);
  EXPECT_EQ(encoder.rowOfElevation(-40 * kDeg), 15);
}

TEST(DepthImageEncoder, NearestPointWins) {
  common::LidarScan scan;
  scan.points.push_back(pointAt(12.0, 0.3, 3.0 * kDeg));
  scan.points.push_back(pointAt(4.0, 0.3 + 1e-4, 3.0 * kDeg + 1e-4));
  scan.points.push_back(pointAt(8.0, 0.3 - 1e-4, 3.0 * kDeg));
  const DepthImage image = encode(DepthImageConfig{}, scan);
  DepthImageEncoder geometry{DepthImageConfig{}};
  EXPECT_NEAR(image.at(geometry.rowOfElevation(3.0 * kDeg), geometry.columnOfAzimuth(0.3)), 4.0F,
              1e-5);
}

TEST(DepthImageEncoder, RangeLimitsAndNoReturnValue) {
  DepthImageConfig config;
  config.no_return_value = -1.0;
  common::LidarScan scan;
  scan.points.push_back(pointAt(0.2, 0.0, 0.0));    // inside min_range: the robot itself
  scan.points.push_back(pointAt(120.0, 1.0, 0.0));  // beyond max_range
  const DepthImage image = encode(config, scan);
  for (const float value : image.range) EXPECT_EQ(value, -1.0F);
}

TEST(DepthImageEncoder, EmptyAndAllNanClouds) {
  const DepthImage empty = encode(DepthImageConfig{}, common::LidarScan{});
  ASSERT_EQ(empty.range.size(), 16U * 256U);
  for (const float value : empty.range) EXPECT_EQ(value, 80.0F);
  common::LidarScan nan_scan;
  common::LidarPoint nan_point;
  nan_point.x = nan_point.y = nan_point.z = std::numeric_limits<float>::quiet_NaN();
  nan_scan.points.assign(100, nan_point);
  const DepthImage from_nan = encode(DepthImageConfig{}, nan_scan);
  for (const float value : from_nan.range) EXPECT_EQ(value, 80.0F);
}

// A NaN or infinite coordinate gives a NaN azimuth or elevation; its conversion to a pixel index
// was undefined behaviour (make test SANITIZE=1 stopped here). Both row paths drop such points,
// and a finite point beside them still lands in its pixel.
TEST(DepthImageEncoder, NonFinitePointsAreDroppedOnBothRowPaths) {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  common::LidarScan scan;
  scan.has_ring = true;
  for (const float bad : {kNan, kInf, -kInf}) {
    for (int axis = 0; axis < 3; ++axis) {
      common::LidarPoint p = pointAt(5.0, 0.5, 1.0 * kDeg, 8);
      (axis == 0 ? p.x : axis == 1 ? p.y : p.z) = bad;
      scan.points.push_back(p);
    }
    common::LidarPoint all = pointAt(5.0, 0.5, 1.0 * kDeg, 8);
    all.x = all.y = all.z = bad;
    scan.points.push_back(all);
  }
  scan.points.push_back(pointAt(5.0, 0.5, 1.0 * kDeg, 8));
  for (const RowSource source : {RowSource::kElevation, RowSource::kRing}) {
    DepthImageConfig config;
    config.row_source = source;
    DepthImageEncoder encoder(config);
    DepthImage image;
    EXPECT_EQ(encoder.encode(scan, &image), 1U);
    EXPECT_FLOAT_EQ(image.at(encoder.rowOfElevation(1.0 * kDeg), encoder.columnOfAzimuth(0.5)),
                    5.0F);
  }
}

TEST(DepthImageEncoder, RingAndElevationPathsAgreeOnAVlp16Scan) {
  common::LidarScan scan =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.3, -0.7, 0.45);
  // A real VLP-16 has 3 cm range noise and beams a few tenths of a degree off their nominal
  // elevation; both must leave every point in its beam's row.
  std::mt19937 rng(7);
  std::normal_distribution<double> range_noise(0.0, 0.03);
  std::normal_distribution<double> elevation_noise(0.0, 0.2 * kDeg);
  for (common::LidarPoint& p : scan.points) {
    const double range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    const double azimuth = std::atan2(p.y, p.x);
    const double elevation = (-15.0 + 2.0 * p.ring) * kDeg + elevation_noise(rng);
    p = pointAt(range + range_noise(rng), azimuth, elevation, p.ring);
  }
  DepthImageConfig by_ring;
  by_ring.row_source = RowSource::kRing;
  DepthImageConfig by_elevation;
  by_elevation.row_source = RowSource::kElevation;
  const DepthImage a = encode(by_ring, scan);
  const DepthImage b = encode(by_elevation, scan);
  ASSERT_EQ(a.range.size(), b.range.size());
  for (std::size_t i = 0; i < a.range.size(); ++i) EXPECT_EQ(a.range[i], b.range[i]) << i;
  // Auto picks the ring path for a scan with rings.
  const DepthImage c = encode(DepthImageConfig{}, scan);
  EXPECT_EQ(a.range, c.range);
}

TEST(DepthImageEncoder, EveryPixelOfABoxRoomMatchesGeometry) {
  const common::BoxRoom room;
  const common::LidarScan scan =
      common::scanBoxRoom(room, common::SpinningLidarPattern{}, 0.0, 0.0, 0.5);
  const DepthImage image = encode(DepthImageConfig{}, scan);
  DepthImageEncoder geometry{DepthImageConfig{}};
  // 1800 firings over 256 columns: each pixel holds the nearest of about 7 firings of its beam. A
  // firing that lies exactly on a column edge (every 32nd edge) may go to either column.
  const double column_width = 2.0 * M_PI / 256.0;
  for (int column = 0; column < 256; ++column) {
    for (int ring = 0; ring < 16; ++ring) {
      const double elevation = (-15.0 + 2.0 * ring) * kDeg;
      double strict = std::numeric_limits<double>::infinity();
      double loose = strict;
      for (int firing = 0; firing < 1800; ++firing) {
        const double azimuth = -2.0 * M_PI * firing / 1800.0;
        const double wrapped = std::atan2(std::sin(azimuth), std::cos(azimuth));
        const double edge_distance = std::fabs(std::remainder(wrapped + M_PI, column_width));
        const bool on_edge = edge_distance < 1e-6;
        const int home = geometry.columnOfAzimuth(wrapped);
        const bool here = home == column;
        const bool beside = on_edge && (home + 1) % 256 == column;
        if (!here && !beside) continue;
        const double range = common::boxRoomRange(room, 0, 0, 0.5, azimuth, elevation);
        loose = std::min(loose, range);
        if (here && !on_edge) strict = std::min(strict, range);
      }
      EXPECT_GE(image.at(15 - ring, column), loose - 1e-3) << ring << " " << column;
      EXPECT_LE(image.at(15 - ring, column), strict + 1e-3) << ring << " " << column;
    }
  }
}

TEST(DepthImageEncoder, FastKernelMatchesReferenceOnRandomClouds) {
  for (const int seed : {1, 2, 3}) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const RowSource source : {RowSource::kRing, RowSource::kElevation}) {
      DepthImageConfig config;
      config.height = 16 * seed;
      config.width = 256 + 100 * seed;
      config.fov_up = 0.3;
      config.fov_down = -0.4;
      config.row_source = source;
      DepthImageEncoder geometry(config);
      const double row_height = 0.7 / (config.height - 1);
      common::LidarScan scan;
      scan.has_ring = true;
      for (int i = 0; i < 30000; ++i) {
        // Keep points 1e-4 rad away from pixel edges, where float and double may round apart.
        const double column = std::floor(unit(rng) * config.width) + 0.01 + 0.98 * unit(rng);
        const double azimuth = M_PI * (1.0 - 2.0 * column / config.width);
        const int ring = static_cast<int>(unit(rng) * config.height);
        const double elevation =
            config.fov_down + ring * row_height + (unit(rng) - 0.5) * 0.98 * row_height;
        scan.points.push_back(pointAt(0.1 + 90.0 * unit(rng), azimuth, elevation, ring));
      }
      const DepthImage reference = encodeDepthImageReference(config, scan);
      const DepthImage fast = encode(config, scan);
      ASSERT_EQ(fast.range.size(), reference.range.size());
      for (std::size_t i = 0; i < fast.range.size(); ++i) {
        ASSERT_NEAR(fast.range[i], reference.range[i], 1e-4F) << "pixel " << i << " seed " << seed;
      }
    }
  }
}

TEST(DepthImageEncoder, ConfigValidationNamesTheBadValue) {
  DepthImageConfig config;
  EXPECT_EQ(config.validate(), "");
  config.height = 0;
  EXPECT_NE(config.validate().find("height = 0"), std::string::npos);
  config = DepthImageConfig{};
  config.fov_up = -0.5;
  EXPECT_NE(config.validate().find("fov_up"), std::string::npos);
  config = DepthImageConfig{};
  config.max_range = 0.1;
  EXPECT_NE(config.validate().find("max_range"), std::string::npos);
  EXPECT_THROW(DepthImageEncoder{config}, std::invalid_argument);
  EXPECT_THROW(parseRowSource("rings"), std::invalid_argument);
  EXPECT_EQ(parseRowSource("elevation"), RowSource::kElevation);
}

}  // namespace
}  // namespace lidar_active_slam::encoding
