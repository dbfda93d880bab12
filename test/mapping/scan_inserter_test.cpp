#include "lidar_active_slam/mapping/scan_inserter.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "room_scan.hpp"

namespace lidar_active_slam::mapping {
namespace {

using testing::roomScanInMap;

common::LidarPoint point(double x, double y, double z) {
  common::LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  return p;
}

CellState stateAt(const OccupancyGrid2D& grid, double x, double y) {
  return grid.state(grid.cellOf(x, y));
}

// Whether any cell within `radius` cells of (x, y) is occupied (walls fall on either side of a
// cell border when they lie exactly on one).
bool occupiedNear(const OccupancyGrid2D& grid, double x, double y, int radius = 1) {
  const CellIndex c = grid.cellOf(x, y);
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      if (grid.state({c.x + dx, c.y + dy}) == CellState::kOccupied) return true;
    }
  }
  return false;
}

TEST(ScanInserter, RoomGivesOccupiedWallsFreeInteriorUnknownOutside) {
  const common::BoxRoom room;  // x in [-10, 10], y in [-6, 6], 3 m high
  OccupancyGrid2D grid(OccupancyGridConfig{});
  ScanInserter inserter(ProjectionConfig{}, grid.resolution());
  const InsertStats stats =
      inserter.insert(roomScanInMap(room, 1.0, 0.5, 0.5), {1.0, 0.5, 0.5, 0.0}, &grid);
  ASSERT_TRUE(stats.accepted);
  EXPECT_EQ(stats.points, 28800U);
  EXPECT_GT(stats.ground, 5000U);
  EXPECT_GT(stats.obstacle, 1000U);
  for (double t = -5.0; t <= 5.0; t += 0.5) {
    EXPECT_TRUE(occupiedNear(grid, 10.0, t)) << "east wall at y = " << t;
    EXPECT_TRUE(occupiedNear(grid, -10.0, t)) << "west wall at y = " << t;
  }
  for (double t = -9.0; t <= 9.0; t += 0.5) {
    EXPECT_TRUE(occupiedNear(grid, t, 6.0)) << "north wall at x = " << t;
    EXPECT_TRUE(occupiedNear(grid, t, -6.0)) << "south wall at x = " << t;
  }
  for (double y = -5.5; y <= 5.5; y += 0.2) {
    for (double x = -9.5; x <= 9.5; x += 0.2) {
      ASSERT_EQ(stateAt(grid, x, y), CellState::kFree) << "interior " << x << ", " << y;
    }
  }
  for (double t = -12.0; t <= 12.0; t += 0.5) {
    EXPECT_EQ(stateAt(grid, 10.7, t), CellState::kUnknown) << "outside east at " << t;
    EXPECT_EQ(stateAt(grid, t, -6.7), CellState::kUnknown) << "outside south at " << t;
  }
}

TEST(ScanInserter, FastPathEqualsTheReferenceBitForBit) {
  ProjectionConfig config;
  config.ray_merge_angle = 0.0;  // one ray per return, as the reference traces them
  OccupancyGridConfig grid_config;
  OccupancyGrid2D fast(grid_config);
  OccupancyGrid2D reference(grid_config);
  ScanInserter inserter(config, grid_config.resolution);
  common::BoxRoom room;
  room.min_x = -25.0;
  room.max_x = 14.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const double xs[] = {0.0, -7.3, 5.1, -15.2};
  for (const double x : xs) {
    std::vector<common::LidarPoint> points = roomScanInMap(room, x, 1.3, 0.6);
    for (common::LidarPoint& p : points) p.z += static_cast<float>(jitter(rng));  // clutter
    const SensorOrigin origin{x, 1.3, 0.6, 0.0};
    const InsertStats a = inserter.insert(points, origin, &fast);
    const InsertStats b = insertScanReference(config, points, origin, &reference);
    EXPECT_EQ(a.free_cells, b.free_cells);
    EXPECT_EQ(a.occupied_cells, b.occupied_cells);
  }
  ASSERT_EQ(fast.tileCount(), reference.tileCount());
  std::size_t compared = 0;
  fast.forEachTile([&](const OccupancyGrid2D::Tile& tile) {
    const OccupancyGrid2D::Tile* twin = reference.findTile(tile.tile_x, tile.tile_y);
    ASSERT_NE(twin, nullptr);
    for (std::size_t i = 0; i < tile.log_odds.size(); ++i) {
      ASSERT_EQ(tile.log_odds[i], twin->log_odds[i]);
      ++compared;
    }
  });
  EXPECT_GT(compared, 0U);
  EXPECT_EQ(fast.informationFixed(), reference.informationFixed());
  EXPECT_EQ(fast.knownCells(), reference.knownCells());
}

TEST(ScanInserter, SharedAzimuthRaysAgreeWithPerPointRays) {
  OccupancyGridConfig grid_config;
  OccupancyGrid2D binned(grid_config);
  OccupancyGrid2D reference(grid_config);
  ProjectionConfig config;
  ScanInserter inserter(config, grid_config.resolution);
  common::BoxRoom room{-40.0, 30.0, -20.0, 25.0, 6.0};
  const std::vector<common::LidarPoint> points = roomScanInMap(room, 2.0, -1.0, 0.5);
  inserter.insert(points, {2.0, -1.0, 0.5, 0.0}, &binned);
  ProjectionConfig per_point = config;
  per_point.ray_merge_angle = 0.0;
  insertScanReference(per_point, points, {2.0, -1.0, 0.5, 0.0}, &reference);
  std::size_t known = 0;
  std::size_t disagree = 0;
  reference.forEachTile([&](const OccupancyGrid2D::Tile& tile) {
    for (int i = 0; i < OccupancyGrid2D::kTileCells; ++i) {
      const CellIndex cell{tile.tile_x * 64 + (i & 63), tile.tile_y * 64 + (i >> 6)};
      const CellState expected = reference.stateOf(tile.log_odds[static_cast<std::size_t>(i)]);
      if (expected == CellState::kUnknown) continue;
      ++known;
      disagree += binned.state(cell) != expected;
    }
  });
  EXPECT_GT(known, 20000U);
  EXPECT_LT(static_cast<double>(disagree), 0.01 * static_cast<double>(known));
}

TEST(ScanInserter, ClassifiesGroundObstacleAndOverhead) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  ScanInserter inserter(ProjectionConfig{}, grid.resolution());
  // The VLP-16 at 0.32 m: a floor return at 4 m, a 0.3 m box at (0, 6) (in the robot's band) and
  // a table top at 0.72 m, 6 m behind (above it: the robot passes under).
  const std::vector<common::LidarPoint> points = {point(4.1, 0.1, 0.02), point(0.1, 6.1, 0.3),
                                                  point(-6.1, 0.1, 0.72)};
  const InsertStats stats = inserter.insert(points, {0.0, 0.0, 0.32, 0.0}, &grid);
  EXPECT_EQ(stats.ground, 1U);
  EXPECT_EQ(stats.obstacle, 1U);
  EXPECT_EQ(stats.overhead, 1U);
  EXPECT_EQ(stateAt(grid, 4.1, 0.1), CellState::kFree);
  EXPECT_EQ(stateAt(grid, 2.0, 0.1), CellState::kFree);
  EXPECT_EQ(stateAt(grid, 0.1, 6.1), CellState::kOccupied);
  EXPECT_EQ(stateAt(grid, 0.1, 3.0), CellState::kFree);
  // The table-top beam leaves the band (top 0.40 m over the robot's ground) after
  // (0.40 - 0.32) / 0.40 of its 6.1 m: free to 1.2 m, unknown beyond, the top itself not occupied.
  EXPECT_EQ(stateAt(grid, -1.0, 0.1), CellState::kFree);
  EXPECT_EQ(stateAt(grid, -2.0, 0.1), CellState::kUnknown);
  EXPECT_EQ(stateAt(grid, -6.1, 0.1), CellState::kUnknown);
}

TEST(ScanInserter, ABeamPassingOverAnObstacleDoesNotClearIt) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  ScanInserter inserter(ProjectionConfig{}, grid.resolution());
  // The +1 deg beam passes over a 0.6 m box 30 m out (at 0.84 m) and meets a wall 50 m away at
  // 1.19 m; the -1 deg beam of the same firing meets the floor at 18.3 m. Only the floor beam's
  // 18 m and the +1 deg beam's first 4.6 m (below the band's top) are proven free: the box's cell
  // stays unknown (it was cleared as free when the 2D projection of the whole ray was).
  const double up = std::tan(M_PI / 180.0);
  // One azimuth (y = 0.002 x), as the 16 beams of a firing.
  const std::vector<common::LidarPoint> points = {point(18.3, 0.0366, 0.32 - 18.3 * up),
                                                  point(50.1, 0.1002, 0.32 + 50.0 * up)};
  const InsertStats stats = inserter.insert(points, {0.0, 0.0, 0.32, 0.0}, &grid);
  EXPECT_EQ(stats.overhead, 1U);
  EXPECT_EQ(stateAt(grid, 10.0, 0.02), CellState::kFree);
  EXPECT_EQ(stateAt(grid, 18.0, 0.036), CellState::kFree);
  EXPECT_EQ(stateAt(grid, 30.1, 0.06), CellState::kUnknown);
  EXPECT_EQ(stateAt(grid, 50.1, 0.1), CellState::kUnknown);
  // The same with per-return rays (no shared azimuth ray).
  OccupancyGrid2D plain(OccupancyGridConfig{});
  ProjectionConfig per_return;
  per_return.ray_merge_angle = 0.0;
  insertScanReference(per_return, points, {0.0, 0.0, 0.32, 0.0}, &plain);
  EXPECT_EQ(stateAt(plain, 30.1, 0.06), CellState::kUnknown);
  EXPECT_EQ(stateAt(plain, 10.0, 0.02), CellState::kFree);
}

TEST(ScanInserter, BadPointsAreCountedAndLeaveTheMapAlone) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  ScanInserter inserter(ProjectionConfig{}, grid.resolution());
  const SensorOrigin origin{0.0, 0.0, 0.5, 0.0};
  std::vector<common::LidarPoint> points = roomScanInMap(common::BoxRoom{}, 0.0, 0.0, 0.5);
  inserter.insert(points, origin, &grid);
  const std::size_t tiles = grid.tileCount();
  const std::int64_t information = grid.informationFixed();

  // Empty scan: accepted, nothing written.
  InsertStats stats = inserter.insert({}, origin, &grid);
  EXPECT_TRUE(stats.accepted);
  EXPECT_EQ(grid.informationFixed(), information);

  // NaN, infinite, kilometres away, inside the robot.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<common::LidarPoint> bad = {point(nan, 1.0, 0.0),    point(1.0, nan, 0.0),
                                               point(1.0, 1.0, nan),    point(inf, 0.0, 0.0),
                                               point(3000.0, 0.0, 0.5), point(-2.0e6, 4.0e6, 0.0),
                                               point(0.1, 0.1, 0.4)};
  stats = inserter.insert(bad, origin, &grid);
  EXPECT_TRUE(stats.accepted);
  EXPECT_EQ(stats.nonfinite, 4U);
  EXPECT_EQ(stats.too_far, 2U);
  EXPECT_EQ(stats.too_close, 1U);
  EXPECT_EQ(stats.free_cells + stats.occupied_cells, 0U);
  EXPECT_EQ(grid.tileCount(), tiles);
  EXPECT_EQ(grid.informationFixed(), information);

  // A NaN or absurd sensor pose rejects the scan before anything is written.
  stats = inserter.insert(points, {nan, 0.0, 0.5, 0.0}, &grid);
  EXPECT_FALSE(stats.accepted);
  EXPECT_NE(stats.rejection.find("not finite"), std::string::npos);
  stats = inserter.insert(points, {5.0e7, 0.0, 0.5, 0.0}, &grid);
  EXPECT_FALSE(stats.accepted);
  EXPECT_NE(stats.rejection.find("max_coordinate"), std::string::npos);
  EXPECT_EQ(grid.tileCount(), tiles);
  EXPECT_EQ(grid.informationFixed(), information);
  EXPECT_EQ(grid.informationFixed(), grid.recomputeInformationFixed());
}

TEST(ScanInserter, ConfigErrorsNameTheField) {
  ProjectionConfig config;
  EXPECT_EQ(config.validate(), "");
  config.max_range = 0.1;
  EXPECT_NE(config.validate().find("max_range"), std::string::npos);
  config = ProjectionConfig{};
  config.obstacle_max_height = 0.1;
  EXPECT_NE(config.validate().find("obstacle_max_height"), std::string::npos);
  config = ProjectionConfig{};
  config.ray_merge_angle = -4.0;
  EXPECT_NE(config.validate().find("ray_merge_angle = -4"), std::string::npos);
  config = ProjectionConfig{};
  config.protected_tail_fraction = 1.5;
  EXPECT_NE(config.validate().find("protected_tail_fraction = 1.5"), std::string::npos);
  config = ProjectionConfig{};
  config.protected_tail_min = -0.1;
  EXPECT_NE(config.validate().find("protected_tail_min"), std::string::npos);
}

// Drives along a 2 m wide corridor, a scan every 0.5 m, and counts the columns of the wall beside
// and ahead of the robot (x in [first, last]) where no cell of the wall's two rows is occupied.
int corridorWallGaps(const ProjectionConfig& config, double first, double last,
                     int* free_wall_cells) {
  const common::BoxRoom corridor{-3.0, 90.0, -1.0, 1.0, 3.0};
  OccupancyGrid2D grid(OccupancyGridConfig{});
  ScanInserter inserter(config, grid.resolution());
  for (double x = 0.0; x <= 20.0; x += 0.5) {
    inserter.insert(roomScanInMap(corridor, x, 0.1, 0.32), {x, 0.1, 0.32, 0.0}, &grid);
  }
  int gaps = 0;
  *free_wall_cells = 0;
  for (double x = first; x <= last; x += grid.resolution()) {
    for (const double wall : {-1.0, 1.0}) {
      // The wall face lies on a cell border: its returns fall in the rows either side of it.
      const CellIndex inside = grid.cellOf(x, wall - 0.5 * wall * grid.resolution());
      const CellIndex outside = grid.cellOf(x, wall + 0.5 * wall * grid.resolution());
      const bool occupied =
          grid.state(inside) == CellState::kOccupied || grid.state(outside) == CellState::kOccupied;
      gaps += occupied ? 0 : 1;
      *free_wall_cells += grid.state(outside) == CellState::kFree ? 1 : 0;
    }
  }
  return gaps;
}

TEST(ScanInserter, GrazingRaysDoNotEraseACorridorWall) {
  // Without the protected tail, rays to far returns of a wall cross its nearer cells just before
  // their ends, more often than returns fall in those cells: the wall ahead erodes into free gaps.
  ProjectionConfig unprotected;
  unprotected.protected_tail_fraction = 0.0;
  unprotected.protected_tail_min = 0.0;
  int unprotected_free = 0;
  const int unprotected_gaps = corridorWallGaps(unprotected, 0.0, 40.0, &unprotected_free);
  int protected_free = 0;
  const int protected_gaps = corridorWallGaps(ProjectionConfig{}, 0.0, 40.0, &protected_free);
  std::printf(
      "wall columns without an occupied cell over x in [0, 40]: %d unprotected, %d "
      "protected; free cells behind the wall face: %d, %d\n",
      unprotected_gaps, protected_gaps, unprotected_free, protected_free);
  EXPECT_GT(unprotected_gaps, 20);  // the defect the tail is for, seen at this geometry
  EXPECT_LE(protected_gaps, 2);
  EXPECT_EQ(protected_free, 0);
}

TEST(ScanInserter, FastPathEqualsTheReferenceWhereTheTailProtects) {
  // Along a corridor the protected tail decides many cells (the test above): both twins must
  // decide them alike, scan after scan.
  ProjectionConfig config;
  config.ray_merge_angle = 0.0;
  ProjectionConfig unprotected = config;
  unprotected.protected_tail_fraction = 0.0;
  unprotected.protected_tail_min = 0.0;
  const common::BoxRoom corridor{-3.0, 60.0, -1.0, 1.0, 3.0};
  OccupancyGrid2D fast(OccupancyGridConfig{});
  OccupancyGrid2D reference(OccupancyGridConfig{});
  OccupancyGrid2D plain(OccupancyGridConfig{});
  ScanInserter inserter(config, fast.resolution());
  for (double x = 0.0; x <= 12.0; x += 1.5) {
    const std::vector<common::LidarPoint> points = roomScanInMap(corridor, x, -0.2, 0.32);
    const SensorOrigin origin{x, -0.2, 0.32, 0.0};
    const InsertStats a = inserter.insert(points, origin, &fast);
    const InsertStats b = insertScanReference(config, points, origin, &reference);
    insertScanReference(unprotected, points, origin, &plain);
    EXPECT_EQ(a.free_cells, b.free_cells);
    EXPECT_EQ(a.occupied_cells, b.occupied_cells);
  }
  std::size_t compared = 0;
  std::size_t protected_cells = 0;
  fast.forEachTile([&](const OccupancyGrid2D::Tile& tile) {
    const OccupancyGrid2D::Tile* twin = reference.findTile(tile.tile_x, tile.tile_y);
    ASSERT_NE(twin, nullptr);
    for (int i = 0; i < OccupancyGrid2D::kTileCells; ++i) {
      const auto k = static_cast<std::size_t>(i);
      ASSERT_EQ(tile.log_odds[k], twin->log_odds[k]);
      const CellIndex cell{tile.tile_x * 64 + (i & 63), tile.tile_y * 64 + (i >> 6)};
      protected_cells += tile.log_odds[k] != plain.logOdds(cell) ? 1 : 0;
      ++compared;
    }
  });
  EXPECT_GT(compared, 0U);
  EXPECT_GT(protected_cells, 50U);  // the tail changed the map: the comparison covers it
  EXPECT_EQ(fast.informationFixed(), reference.informationFixed());
  EXPECT_EQ(fast.knownCells(), reference.knownCells());
}

TEST(ScanInserter, ProtectedTailStillClearsWhatMoved) {
  // A cell held occupied (a person who has walked away) is cleared by rays that pass it on their
  // way to a farther return, and the tail still clears unknown cells just before a wall.
  const common::BoxRoom room;  // x in [-10, 10]
  OccupancyGrid2D grid(OccupancyGridConfig{});
  const CellIndex person = grid.cellOf(4.0, 0.3);
  for (int i = 0; i < 5; ++i) grid.update(person, true);
  ASSERT_EQ(grid.state(person), CellState::kOccupied);
  ScanInserter inserter(ProjectionConfig{}, grid.resolution());
  for (int i = 0; i < 12; ++i) {  // a clamped cell needs nine misses to turn free
    inserter.insert(roomScanInMap(room, 0.0, 0.3, 0.32), {0.0, 0.3, 0.32, 0.0}, &grid);
  }
  EXPECT_EQ(grid.state(person), CellState::kFree);
  EXPECT_EQ(stateAt(grid, 9.7, 0.3), CellState::kFree);  // just before the east wall
  EXPECT_TRUE(occupiedNear(grid, 10.0, 0.3));
}

}  // namespace
}  // namespace lidar_active_slam::mapping
