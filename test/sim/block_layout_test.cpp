// The block-and-corridor layout both world generators carve: blocks and corridors tile the place,
// doors are gaps of the door's width, and a seed gives one layout.
#include "lidar_active_slam/sim/block_layout.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "lidar_active_slam/sim/ray_scene.hpp"

namespace lidar_active_slam::sim {
namespace {

double area(const Rect& r) { return (r.x1 - r.x0) * (r.y1 - r.y0); }

TEST(BlockLayout, BlocksAndCorridorsTileThePlace) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    BlockLayout layout(seed, 85.0, 32.0, BlockLayout::Walls{});
    std::vector<Rect> blocks;
    layout.split(5.0, 14.0, 2.4, [&](const Rect& block) { blocks.push_back(block); });
    double total = 0.0;
    for (const Rect& b : blocks) {
      EXPECT_LE(std::max(b.x1 - b.x0, b.y1 - b.y0), 14.0 + 1e-9) << seed;
      EXPECT_GE(std::min(b.x1 - b.x0, b.y1 - b.y0), 5.0 - 1e-9) << seed;
      total += area(b);
    }
    for (const Rect& c : layout.corridors()) {
      EXPECT_NEAR(std::min(c.x1 - c.x0, c.y1 - c.y0), 2.4, 1e-9) << seed;
      total += area(c);
    }
    EXPECT_NEAR(total, 85.0 * 32.0, 1e-6) << seed;
    EXPECT_EQ(blocks.size(), layout.corridors().size() + 1) << seed;  // each cut makes one more
    // No two pieces overlap.
    std::vector<Rect> all = blocks;
    all.insert(all.end(), layout.corridors().begin(), layout.corridors().end());
    for (std::size_t i = 0; i < all.size(); ++i) {
      for (std::size_t j = i + 1; j < all.size(); ++j) {
        const double w = std::min(all[i].x1, all[j].x1) - std::max(all[i].x0, all[j].x0);
        const double h = std::min(all[i].y1, all[j].y1) - std::max(all[i].y0, all[j].y0);
        EXPECT_FALSE(w > 1e-9 && h > 1e-9) << seed << ": pieces " << i << " and " << j;
      }
    }
  }
}

// A place no longer than block_max is not split; it still gets a corridor (the start pose and the
// people were read from an empty list of corridors before: undefined behaviour, found by the
// fuzzer).
TEST(BlockLayout, APlaceTooSmallToSplitGetsACorridorStrip) {
  BlockLayout layout(1, 12.0, 10.0, BlockLayout::Walls{});
  std::vector<Rect> blocks;
  layout.split(5.0, 14.0, 2.4, [&](const Rect& block) { blocks.push_back(block); });
  ASSERT_EQ(layout.corridors().size(), 1U);
  ASSERT_EQ(blocks.size(), 1U);
  EXPECT_DOUBLE_EQ(layout.corridors()[0].y1, 2.4);
  EXPECT_DOUBLE_EQ(blocks[0].y0, 2.4);
  EXPECT_DOUBLE_EQ(area(blocks[0]) + area(layout.corridors()[0]), 120.0);
  const Pose2 start = layout.startInFirstCorridor();
  EXPECT_DOUBLE_EQ(start.y, 1.2);
  World world;
  layout.corridorPeople(2, &world);
  EXPECT_EQ(world.pedestrians.size(), 2U);
}

TEST(BlockLayout, ADoorIsAGapOfTheDoorsWidth) {
  BlockLayout layout(3, 20.0, 20.0, BlockLayout::Walls{0.2, 2.0});
  World world;
  const double centre = layout.wallWithDoor("w", 0.0, 1.0, 10.0, 1.0, 1.2, 0.8, &world);
  EXPECT_GE(centre, 0.6 + 0.8);
  EXPECT_LE(centre, 10.0 - 0.6 - 0.8);
  ASSERT_EQ(world.count(ShapeType::kBox), 2U);
  RayScene scene(world, 32);
  // Along the wall's line the ray from the door's centre meets the two parts 0.6 m away.
  EXPECT_NEAR(scene.cast({static_cast<float>(centre), 1.0F, 1.0F}, {1, 0, 0}, 0.0F, 20.0F), 0.6F,
              1e-4F);
  EXPECT_NEAR(scene.cast({static_cast<float>(centre), 1.0F, 1.0F}, {-1, 0, 0}, 0.0F, 20.0F), 0.6F,
              1e-4F);
  // Across it, through the door: nothing; beside the door: the wall.
  EXPECT_GT(scene.cast({static_cast<float>(centre), 0.0F, 1.0F}, {0, 1, 0}, 0.0F, 20.0F), 5.0F);
  EXPECT_NEAR(scene.cast({static_cast<float>(centre) + 1.0F, 0.0F, 1.0F}, {0, 1, 0}, 0.0F, 20.0F),
              0.9F, 1e-4F);
}

TEST(BlockLayout, ASeedGivesOneLayoutAndItIsCentred) {
  const auto build = [](std::uint64_t seed) {
    BlockLayout layout(seed, 40.0, 30.0, BlockLayout::Walls{});
    World world;
    layout.split(5.0, 14.0, 2.4, [&](const Rect& b) {
      layout.wallWithDoor("b", b.x0, b.y0, b.x1, b.y0, 1.2, 0.5, &world);
    });
    layout.outerWalls(&world);
    world.start = layout.startInFirstCorridor();
    layout.corridorPeople(2, &world);
    layout.centreOnOrigin(&world);
    return world;
  };
  const World a = build(7);
  const World b = build(7);
  const World c = build(8);
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    EXPECT_EQ(a.shapes[i].pose.matrix(), b.shapes[i].pose.matrix()) << i;
  }
  EXPECT_EQ(a.start->yaw, b.start->yaw);
  EXPECT_NE(a.start->yaw, c.start->yaw);
  ASSERT_EQ(a.pedestrians.size(), 2U);
  // Centred: every wall within the place's half sizes plus a wall thickness.
  for (const WorldShape& s : a.shapes) {
    EXPECT_LE(std::abs(s.pose.translation().x()), 20.0 + 0.15 + 1e-9);
    EXPECT_LE(std::abs(s.pose.translation().y()), 15.0 + 0.15 + 1e-9);
  }
  EXPECT_LE(std::abs(a.start->x), 20.0);
}

}  // namespace
}  // namespace lidar_active_slam::sim
