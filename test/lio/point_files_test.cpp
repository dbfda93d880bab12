// KITTI .bin and PLY files: the real registration pair converts to KITTI scans and back, and bad
// files are refused with the file's name and the reason.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/testing/shared_data.hpp"
#include "lidar_active_slam/lio/point_files.hpp"

namespace lidar_active_slam::lio {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("las_point_files_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PointFiles, RealPairRoundTripsThroughKittiBin) {
  LAS_SKIP_WITHOUT_SHARED("data/registration/source.ply");
  const std::string dir = common::testing::sharedDataDir() + "/data/registration/";
  const std::vector<common::LidarPoint> source = readPly(dir + "source.ply");
  ASSERT_EQ(source.size(), 69792U);  // the header's vertex count
  bool some_intensity = false;
  for (const auto& p : source) some_intensity = some_intensity || p.intensity != 0.0F;
  EXPECT_TRUE(some_intensity);
  const std::string bin = tempPath("source.bin");
  writeKittiBin(bin, source);
  EXPECT_EQ(std::filesystem::file_size(bin), 16U * source.size());
  const common::LidarScan scan = readKittiBin(bin, 12.5);
  EXPECT_EQ(scan.stamp, 12.5);
  EXPECT_FALSE(scan.has_ring);
  EXPECT_FALSE(scan.has_time);
  ASSERT_EQ(scan.points.size(), source.size());
  for (std::size_t i = 0; i < source.size(); ++i) {
    ASSERT_EQ(scan.points[i].x, source[i].x);
    ASSERT_EQ(scan.points[i].y, source[i].y);
    ASSERT_EQ(scan.points[i].z, source[i].z);
    ASSERT_EQ(scan.points[i].intensity, source[i].intensity);
  }
  std::filesystem::remove(bin);
}

TEST(PointFiles, BadFilesAreRefusedWithTheReason) {
  EXPECT_NE(refusal([] { readKittiBin("/nonexistent/0.bin", 0.0); }).find("cannot be read"),
            std::string::npos);
  const std::string bin = tempPath("bad.bin");
  writeText(bin, std::string(20, '\0'));  // one point and 4 stray bytes
  EXPECT_NE(refusal([&] { readKittiBin(bin, 0.0); }).find("whole number"), std::string::npos);
  writeText(bin, "");
  EXPECT_TRUE(readKittiBin(bin, 0.0).points.empty());  // an empty scan is a valid file
  std::filesystem::remove(bin);

  const std::string ply = tempPath("bad.ply");
  const auto plyRefusal = [&](const std::string& text) {
    writeText(ply, text);
    return refusal([&] { readPly(ply); });
  };
  EXPECT_NE(plyRefusal("not a ply\n").find("not a PLY"), std::string::npos);
  EXPECT_NE(plyRefusal("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty "
                       "float y\nproperty float z\nend_header\n1 2 3\n")
                .find("binary_little_endian"),
            std::string::npos);
  EXPECT_NE(plyRefusal("ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty "
                       "double x\nend_header\n")
                .find("only float"),
            std::string::npos);
  EXPECT_NE(plyRefusal("ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty "
                       "float y\nproperty float x\nproperty float z\nend_header\n")
                .find("x, y, z"),
            std::string::npos);
  EXPECT_NE(plyRefusal("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty "
                       "float x\nproperty float y\nproperty float z\nend_header\n" +
                       std::string(12, '\0'))
                .find("ends after 1 of 3"),
            std::string::npos);
  EXPECT_NE(plyRefusal("ply\nformat binary_little_endian 1.0\n").find("end_header"),
            std::string::npos);
  std::filesystem::remove(ply);
}

}  // namespace
}  // namespace lidar_active_slam::lio
