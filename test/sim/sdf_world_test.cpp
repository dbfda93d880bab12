// SDF worlds through libsdformat: the two shared Gazebo worlds and a synthetic one with every
// feature (include along the model path, nested models, poses, meshes, missing items).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "lidar_active_slam/common/testing/shared_data.hpp"
#include "lidar_active_slam/sim/collision_world.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"
#include "lidar_active_slam/sim/sdf_world_loader.hpp"

namespace lidar_active_slam::sim {
namespace {

namespace fs = std::filesystem;

// Counted in turtlebot3_house/model.sdf: the walls and the furniture's box collisions, and the
// four legs of its table (the cafe table's mesh is only a visual).
constexpr std::size_t kHouseBoxes = 100;
constexpr std::size_t kHouseCylinders = 4;

bool skippedMentions(const World& world, const std::string& text) {
  return std::any_of(world.skipped.begin(), world.skipped.end(),
                     [&](const std::string& s) { return s.find(text) != std::string::npos; });
}

const WorldShape* find(const World& world, const std::string& name) {
  for (const WorldShape& shape : world.shapes) {
    if (shape.name == name) return &shape;
  }
  return nullptr;
}

TEST(SdfWorldLoader, LoadsTd3WorldAndNamesTheMissingMesh) {
  LAS_SKIP_WITHOUT_SHARED("worlds/TD3.world");
  const std::string worlds = common::testing::sharedDataDir() + "/worlds";
  const World world = loadSdfWorld(worlds + "/TD3.world", {});
  // 15 walls, 7 bookshelf boards, 1 table top and 4 cardboard boxes; 4 table legs; the ground.
  EXPECT_EQ(world.count(ShapeType::kBox), 27U);
  EXPECT_EQ(world.count(ShapeType::kCylinder), 4U);
  EXPECT_EQ(world.count(ShapeType::kPlane), 1U);
  EXPECT_EQ(world.count(ShapeType::kMesh), 0U);
  ASSERT_EQ(world.skipped.size(), 1U);
  EXPECT_TRUE(skippedMentions(world, "fire_hydrant::link::collision"));
  EXPECT_TRUE(skippedMentions(world, "model://fire_hydrant/meshes/fire_hydrant.dae"));
  // A cardboard box: model at (3.96847, 0.977565, 0.15), collision at the link origin.
  const WorldShape* box = find(world, "cardboard_box_0::link::collision");
  ASSERT_NE(box, nullptr);
  EXPECT_NEAR(box->pose.translation().x(), 3.96847, 1e-9);
  EXPECT_NEAR(box->pose.translation().z(), 0.15, 1e-9);
}

TEST(SdfWorldLoader, LoadsTheTurtlebot3HouseThroughTheModelPath) {
  LAS_SKIP_WITHOUT_SHARED("worlds/turtlebot3_house.world");
  const std::string worlds = common::testing::sharedDataDir() + "/worlds";
  const World world = loadSdfWorld(worlds + "/turtlebot3_house.world", {worlds});
  EXPECT_EQ(world.count(ShapeType::kBox), kHouseBoxes);
  EXPECT_EQ(world.count(ShapeType::kCylinder), kHouseCylinders);
  EXPECT_EQ(world.count(ShapeType::kPlane), 0U) << "model://ground_plane is not on the path";
  EXPECT_TRUE(skippedMentions(world, "model://sun"));
  EXPECT_TRUE(skippedMentions(world, "model://ground_plane"));
  // Four mesh collisions whose models are not on the path, each named with its URI.
  EXPECT_EQ(world.skipped.size(), 2U + 4U);
  for (const char* mesh : {"Mailbox::link::collision: mesh model://mailbox/meshes/mailbox.dae",
                           "first_2015_trash_can::link::collision", "first_2015_trash_can_0::",
                           "table_marble::link::collision: mesh model:///table_marble"}) {
    EXPECT_TRUE(skippedMentions(world, mesh)) << mesh;
  }
  // Wall_101: link at (-0.05, 3.1, 0) turned -90 deg, collision 1.25 m up in the link.
  const WorldShape* wall = find(world, "turtlebot3_house::Wall_101::Wall_101_Collision");
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(wall->pose.translation().x(), -0.05, 1e-9);
  EXPECT_NEAR(wall->pose.translation().y(), 3.1, 1e-9);
  EXPECT_NEAR(wall->pose.translation().z(), 1.25, 1e-9);
}

class SyntheticSdf : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / "sdf_world_test";
    fs::remove_all(root_);
    fs::create_directories(root_ / "models" / "crate" / "meshes");
    std::ofstream(root_ / "models" / "crate" / "model.config")
        << "<?xml version='1.0'?><model><name>crate</name><sdf "
           "version='1.6'>model.sdf</sdf></model>";
    // A unit cube as OBJ: 8 vertices, 12 triangles.
    std::ofstream obj(root_ / "models" / "crate" / "meshes" / "crate.obj");
    obj << "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
        << "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
        << "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
        << "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
    obj.close();
    std::ofstream(root_ / "models" / "crate" / "model.sdf") << R"(<?xml version='1.0'?>
<sdf version='1.6'><model name='crate'><static>true</static>
  <link name='body'><collision name='mesh'><geometry><mesh>
    <uri>model://crate/meshes/crate.obj</uri><scale>2 1 1</scale></mesh></geometry></collision>
  </link></model></sdf>)";
    std::ofstream(root_ / "world.world") << R"(<?xml version='1.0'?>
<sdf version='1.6'><world name='synthetic'>
  <include><uri>model://crate</uri><pose>5 0 0.5 0 0 1.5707963267948966</pose></include>
  <include><uri>model://nowhere_to_be_found</uri></include>
  <model name='ground'><static>true</static><link name='l'><collision name='c'>
    <geometry><plane><normal>0 0 1</normal><size>100 100</size></plane></geometry>
  </collision></link></model>
  <model name='outer'><pose>1 2 0 0 0 1.5707963267948966</pose>
    <link name='base'><pose>1 0 0 0 0 0</pose>
      <collision name='ball'><pose>0 0 1 0 0 0</pose>
        <geometry><sphere><radius>0.25</radius></sphere></geometry></collision>
      <collision name='post'><geometry><cylinder><radius>0.1</radius><length>2</length></cylinder></geometry></collision>
      <collision name='ghost'><geometry><mesh><uri>model://ghost/meshes/ghost.stl</uri></mesh></geometry></collision>
    </link>
    <model name='inner'><pose>0 1 0 0 0 0</pose>
      <link name='l'><collision name='block'><geometry><box><size>1 2 3</size></box></geometry></collision></link>
    </model>
  </model>
  <actor name='walker'><script><loop>true</loop><trajectory id='0' type='walking'>
    <waypoint><time>0</time><pose>0 0 1 0 0 0</pose></waypoint>
    <waypoint><time>5</time><pose>3 0 1 0 0 0</pose></waypoint>
    <waypoint><time>10</time><pose>3 4 1 0 0 0</pose></waypoint>
    <waypoint><time>20</time><pose>0 0 1 0 0 0</pose></waypoint>
  </trajectory></script></actor>
  <actor name='statue'><pose>1 1 0 0 0 0</pose></actor>
</world></sdf>)";
  }

  fs::path root_;
};

TEST_F(SyntheticSdf, ComposesPosesResolvesIncludesAndMeshesAndNamesWhatIsMissing) {
  const World world = loadSdfWorld((root_ / "world.world").string(), {(root_ / "models").string()});
  EXPECT_EQ(world.name, "synthetic");
  EXPECT_TRUE(skippedMentions(world, "model://nowhere_to_be_found"));
  EXPECT_TRUE(skippedMentions(world, "outer::base::ghost: mesh model://ghost/meshes/ghost.stl"));
  EXPECT_EQ(world.count(ShapeType::kPlane), 1U);
  // The actor walks its closed 3-4-5 triangle (12 m) in 20 s.
  ASSERT_EQ(world.pedestrians.size(), 1U);
  EXPECT_EQ(world.pedestrians[0].name, "walker");
  EXPECT_EQ(world.pedestrians[0].waypoints.size(), 3U);
  EXPECT_NEAR(world.pedestrians[0].speed, 12.0 / 20.0, 1e-12);
  EXPECT_TRUE(skippedMentions(world, "statue: actor without a trajectory"));
  // outer at (1, 2) turned 90 deg; its link 1 m along the model's x, i.e. at (1, 3).
  const WorldShape* ball = find(world, "outer::base::ball");
  ASSERT_NE(ball, nullptr);
  EXPECT_EQ(ball->type, ShapeType::kSphere);
  EXPECT_TRUE(ball->pose.translation().isApprox(Eigen::Vector3d(1, 3, 1), 1e-9));
  const WorldShape* post = find(world, "outer::base::post");
  ASSERT_NE(post, nullptr);
  EXPECT_DOUBLE_EQ(post->length, 2.0);
  // The nested model sits 1 m along outer's y axis: world (0, 2).
  const WorldShape* block = find(world, "outer::inner::l::block");
  ASSERT_NE(block, nullptr);
  EXPECT_TRUE(block->pose.translation().isApprox(Eigen::Vector3d(0, 2, 0), 1e-9));
  EXPECT_TRUE(block->size.isApprox(Eigen::Vector3d(1, 2, 3)));
  const WorldShape* crate = find(world, "crate::body::mesh");
  ASSERT_NE(crate, nullptr);
  EXPECT_EQ(crate->type, ShapeType::kMesh);
  ASSERT_TRUE(crate->mesh);
  EXPECT_EQ(crate->mesh->triangles.size(), 12U);
  // The crate is 2 m long in its x (scale 2), turned 90 deg: it spans y in [-1, 1] at x = 5.
  RayScene scene(world, 32);
  EXPECT_NEAR(scene.cast({5.0F, -3.0F, 0.5F}, {0, 1, 0}, 0.0F, 10.0F), 2.0F, 1e-5F);
  EXPECT_NEAR(scene.cast({3.0F, 0.0F, 0.5F}, {1, 0, 0}, 0.0F, 10.0F), 1.5F, 1e-5F);
  // The sphere is exact in Embree: 0.25 m in front of its centre at (1, 3, 1).
  EXPECT_NEAR(scene.cast({1.0F, 0.0F, 1.0F}, {0, 1, 0}, 0.0F, 10.0F), 2.75F, 1e-5F);
  // Bullet sees the mesh as a triangle mesh: the robot's body touches it, and misses it beside.
  const CollisionWorld collision(world, DriveConfig{});
  EXPECT_EQ(collision.robotContact(Pose2{5.0, -1.2, 0.0}), "crate::body::mesh");
  EXPECT_EQ(collision.robotContact(Pose2{5.0, -1.4, 0.0}), "");
}

TEST_F(SyntheticSdf, RefusesFilesWithoutAWorld) {
  std::ofstream(root_ / "broken.world") << "<sdf version='1.6'><world name='w'><model";
  std::ofstream(root_ / "text.world") << "this is not xml";
  for (const std::string name : {"missing.world", "broken.world", "text.world"}) {
    try {
      loadSdfWorld((root_ / name).string(), {});
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
  }
}

TEST_F(SyntheticSdf, LoadsAGazeboSavedWorldWithAStateBlockQuietly) {
  // As Gazebo 11 saves a world (SDF 1.7): nested models, and a <state> whose links carry
  // velocities and wrenches, "-nan" for the nested model's massless link. sdformat refused it
  // ("Error reading element <wrench>") after urdfdom printed a stray line.
  std::ofstream(root_ / "saved.world") << R"(<?xml version='1.0'?>
<sdf version='1.7'><world name='saved'>
  <model name='outer'><static>1</static><pose>1 0 0 0 0 0</pose>
    <link name='base'><collision name='c'><geometry><box><size>1 1 1</size></box></geometry>
    </collision></link>
    <model name='inner'><pose>0 2 0 0 0 0</pose>
      <link name='l'><collision name='c'><geometry><cylinder><radius>0.2</radius>
      <length>1</length></cylinder></geometry></collision></link>
    </model>
  </model>
  <state world_name='saved'>
    <sim_time>10 0</sim_time><real_time>10 0</real_time><wall_time>1600000000 0</wall_time>
    <iterations>10000</iterations>
    <model name='outer'><pose>1 0 0 0 -0 0</pose><scale>1 1 1</scale>
      <model name='inner'><pose>1 2 0 0 -0 0</pose><scale>1 1 1</scale>
        <link name='l'><pose>1 2 0 0 -0 0</pose><velocity>0 0 0 0 -0 0</velocity>
        <acceleration>0 0 0 0 -0 0</acceleration><wrench>-nan -nan -nan 0 -0 0</wrench></link>
      </model>
      <link name='base'><pose>1 0 0 0 -0 0</pose><velocity>0 0 0 0 -0 0</velocity>
      <acceleration>0 0 0 0 -0 0</acceleration><wrench>0 0 0 0 -0 0</wrench></link>
    </model>
  </state>
</world></sdf>)";
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const World world = loadSdfWorld((root_ / "saved.world").string(), {});
  const std::string noise =
      testing::internal::GetCapturedStderr() + testing::internal::GetCapturedStdout();
  EXPECT_EQ(noise, "");
  EXPECT_EQ(world.name, "saved");
  EXPECT_TRUE(world.skipped.empty());
  ASSERT_NE(find(world, "outer::base::c"), nullptr);
  const WorldShape* inner = find(world, "outer::inner::l::c");
  ASSERT_NE(inner, nullptr);
  EXPECT_TRUE(inner->pose.translation().isApprox(Eigen::Vector3d(1, 2, 0), 1e-9));
}

TEST(SdfWorldLoader, DropsStateElementsOnly) {
  EXPECT_EQ(withoutStateBlocks("<a><state x='1'><b/></state><statement/><state/></a>"),
            "<a><statement/></a>");
  EXPECT_EQ(withoutStateBlocks("<a>no state here</a>"), "<a>no state here</a>");
}

TEST(SdfWorldLoader, SplitsModelPaths) {
  EXPECT_EQ(splitModelPath("/a:/b::/c:"), (std::vector<std::string>{"/a", "/b", "/c"}));
  EXPECT_TRUE(splitModelPath("").empty());
}

}  // namespace
}  // namespace lidar_active_slam::sim
