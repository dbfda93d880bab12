#include "lidar_active_slam/mapping/octomap_3d.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "room_scan.hpp"

namespace lidar_active_slam::mapping {
namespace {

TEST(OctoMap3D, RoomScanMarksWallsAndSavesAsBt) {
  OctoMapConfig config;
  config.resolution = 0.2;
  OctoMap3D map(config);
  std::vector<common::LidarPoint> points = testing::roomScanInMap(common::BoxRoom{}, 1.0, 0.5, 0.5);
  common::LidarPoint nan_point;
  nan_point.x = std::numeric_limits<float>::quiet_NaN();
  points.push_back(nan_point);
  common::LidarPoint body;  // a return off the robot itself, 0.2 m from the sensor
  body.x = 1.2F;
  body.y = 0.5F;
  body.z = 0.5F;
  points.push_back(body);
  EXPECT_EQ(map.insert(points, 1.0, 0.5, 0.5, 0.5), points.size() - 2);
  EXPECT_LT(map.occupancyAt(1.2, 0.5, 0.5), 0.5);
  // The +1 deg beam meets the east wall (x = 10) at z = 0.657, in the voxel [0.6, 0.8).
  const auto wall = [](const OctoMap3D& m) {
    return std::max(m.occupancyAt(9.9, 0.5, 0.7), m.occupancyAt(10.1, 0.5, 0.7));
  };
  EXPECT_GT(wall(map), 0.5);
  EXPECT_LT(map.occupancyAt(5.0, 0.5, 0.5), 0.5);  // air between
  EXPECT_DOUBLE_EQ(map.occupancyAt(15.0, 0.5, 0.5), 0.5);
  const auto voxels = map.occupiedVoxels();
  EXPECT_GT(voxels.size(), 1000U);
  for (const auto& v : voxels) {
    ASSERT_LT(v[0], 10.3F);
    ASSERT_GT(v[0], -10.3F);
  }

  const auto path = std::filesystem::temp_directory_path() /
                    ("las_octomap_" + std::to_string(::getpid()) + ".bt");
  std::string error;
  ASSERT_TRUE(map.save(path.string(), &error)) << error;
  // octomap itself (as octovis does) reads the file back.
  octomap::OcTree tree(path.string());
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.2);
  OctoMap3D reloaded(config);
  ASSERT_TRUE(reloaded.load(path.string(), &error)) << error;
  EXPECT_EQ(reloaded.occupiedVoxels().size(), voxels.size());
  EXPECT_GT(wall(reloaded), 0.5);
  EXPECT_LT(reloaded.occupancyAt(5.0, 0.5, 0.5), 0.5);
  std::filesystem::remove(path);

  EXPECT_FALSE(reloaded.load("/nonexistent/dir/x.bt", &error));
  EXPECT_NE(error.find("/nonexistent/dir/x.bt"), std::string::npos);
  const auto junk = std::filesystem::temp_directory_path() / "las_junk.bt";
  std::ofstream(junk) << "not an octree";
  EXPECT_FALSE(reloaded.load(junk.string(), &error));
  std::filesystem::remove(junk);
  EXPECT_GT(reloaded.occupiedVoxels().size(), 1000U) << "a failed load replaced the tree";
  EXPECT_FALSE(map.save("/nonexistent/dir/x.bt", &error));
}

TEST(OctoMap3D, ConfigErrorsNameTheField) {
  OctoMapConfig config;
  EXPECT_EQ(config.validate(), "");
  config.resolution = 0.0;
  EXPECT_NE(config.validate().find("octomap_resolution"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
