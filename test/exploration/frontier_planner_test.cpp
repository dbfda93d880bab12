#include "lidar_active_slam/exploration/frontier_planner.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

// No inflation: a step costs 1 (straight) or 1.4 (diagonal) cells, so answers are known.
CostmapConfig bare() {
  CostmapConfig c;
  c.robot_radius = 0.0;
  c.inflation_radius = 0.0;
  c.inflation_cost = 0.0;
  return c;
}

PlanningGrid freeSquare(int size, const CostmapConfig& c = bare()) {
  PlanningGrid g(0.2, c);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) g.setState(x, y, PlanningGrid::kFree);
  }
  g.settle();
  return g;
}

Point2 centre(const PlanningGrid& g, int x, int y) { return g.centreOf(x, y); }

TEST(AStar, StraightAndDiagonalCostsAreKnown) {
  PlanningGrid g = freeSquare(10);
  FrontierPlannerConfig config;
  SearchWorkspace ws;
  PlannedPath p = planPath(g, centre(g, 0, 0), centre(g, 9, 0), config, &ws);
  ASSERT_TRUE(p.found) << p.reason;
  EXPECT_NEAR(p.cost, 9 * 0.2, 1e-9);
  EXPECT_NEAR(p.length, 9 * 0.2, 1e-9);
  ASSERT_EQ(p.points.size(), 2U);  // a straight line keeps its ends only
  p = planPath(g, centre(g, 0, 0), centre(g, 5, 5), config, &ws);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.cost, 5 * 1.4 * 0.2, 1e-9);
  p = planPath(g, centre(g, 0, 0), centre(g, 6, 3), config, &ws);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.cost, (3 * 1.4 + 3) * 0.2, 1e-9);  // octile distance
}

TEST(AStar, GoesAroundAWallThroughItsGapAndNeverCutsCorners) {
  PlanningGrid g = freeSquare(11);
  for (int y = 0; y < 10; ++y) g.setState(5, y, PlanningGrid::kOccupied);  // gap at y = 10
  g.settle();
  FrontierPlannerConfig config;
  SearchWorkspace ws;
  const PlannedPath p = planPath(g, centre(g, 4, 0), centre(g, 6, 0), config, &ws);
  ASSERT_TRUE(p.found) << p.reason;
  // Up the wall's side, across the gap and down: (4,0)->(4,10) 10, ->(6,10) 2, ->(6,0) 10 = 22
  // straight steps; the diagonals past the wall's end would cut its corner, so none is taken.
  EXPECT_NEAR(p.cost, 22 * 0.2, 1e-9);
  for (const Point2& q : p.points) {
    const mapping::CellIndex c = g.cellOf(q.x, q.y);
    EXPECT_NE(g.stateAt(c.x, c.y), PlanningGrid::kOccupied);
  }
  g.setState(5, 10, PlanningGrid::kOccupied);  // close the gap
  g.settle();
  config.unknown_cost = 0.0;  // and the way round through unknown space
  const PlannedPath none = planPath(g, centre(g, 4, 0), centre(g, 6, 0), config, &ws);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.reason, "the goal is not reachable");
  EXPECT_FALSE(planPath(g, Point2{-50.0, 0.0}, centre(g, 6, 0), config, &ws).found);
}

// Naive Dijkstra with std::priority_queue over the same step costs (no inflation).
double naiveCost(const PlanningGrid& g, int sx, int sy, int tx, int ty, double unknown_cost) {
  const int w = g.width();
  const int h = g.height();
  std::vector<double> d(static_cast<std::size_t>(w) * h, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  const auto idx = [&](int x, int y) { return g.indexOf(x, y); };
  const auto passable = [&](int x, int y) {
    if (!g.contains(x, y)) return false;
    const auto s = g.state(idx(x, y));
    return s == PlanningGrid::kFree || (s == PlanningGrid::kUnknown && unknown_cost > 0.0);
  };
  const auto enter = [&](int x, int y) {
    return g.state(idx(x, y)) == PlanningGrid::kUnknown ? 10.0 * unknown_cost : 10.0;
  };
  d[static_cast<std::size_t>(idx(sx, sy))] = 0.0;
  q.push({0.0, idx(sx, sy)});
  while (!q.empty()) {
    const auto [c, u] = q.top();
    q.pop();
    if (c > d[static_cast<std::size_t>(u)]) continue;
    const int ux = u % w + g.originX();
    const int uy = u / w + g.originY();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int vx = ux + dx;
        const int vy = uy + dy;
        if (!passable(vx, vy)) continue;
        if (dx != 0 && dy != 0 && (!passable(ux + dx, uy) || !passable(ux, uy + dy))) continue;
        const double step =
            dx != 0 && dy != 0 ? std::floor(enter(vx, vy) * 14 / 10 + 0.5) : enter(vx, vy);
        const int v = idx(vx, vy);
        if (c + step < d[static_cast<std::size_t>(v)]) {
          d[static_cast<std::size_t>(v)] = c + step;
          q.push({c + step, v});
        }
      }
    }
  }
  return d[static_cast<std::size_t>(idx(tx, ty))] * g.resolution() / 10.0;
}

TEST(AStar, EqualsANaiveDijkstraOnRandomGrids) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(0, 29);
  std::uniform_int_distribution<int> kind(0, 9);
  for (int trial = 0; trial < 20; ++trial) {
    PlanningGrid g(0.2, bare());
    for (int y = 0; y < 30; ++y) {
      for (int x = 0; x < 30; ++x) {
        const int k = kind(rng);
        g.setState(x, y,
                   k < 2 ? PlanningGrid::kOccupied
                         : (k < 4 ? PlanningGrid::kUnknown : PlanningGrid::kFree));
      }
    }
    g.settle();
    FrontierPlannerConfig config;
    config.unknown_cost = trial % 2 == 0 ? 2.0 : 0.0;
    SearchWorkspace ws;
    for (int pair = 0; pair < 10; ++pair) {
      const int sx = cell(rng), sy = cell(rng), tx = cell(rng), ty = cell(rng);
      if (g.stateAt(sx, sy) != PlanningGrid::kFree) continue;
      const double expected = naiveCost(g, sx, sy, tx, ty, config.unknown_cost);
      const PlannedPath p = planPath(g, centre(g, sx, sy), centre(g, tx, ty), config, &ws);
      if (std::isinf(expected)) {
        EXPECT_FALSE(p.found);
      } else {
        ASSERT_TRUE(p.found) << trial << " " << pair;
        EXPECT_NEAR(p.cost, expected, 1e-9) << trial << " " << pair;
      }
    }
  }
}

TEST(FrontierClusters, GroupsConnectedCellsAndDropsSmallOnes) {
  // A known free corridor along y = 0..2, x = 0..19, closed by walls except two openings to the
  // unknown: a wide one (x = 2..7 at y = 3) and a narrow one (x = 15 at y = 3).
  PlanningGrid g(0.2, bare());
  for (int x = -1; x <= 20; ++x) {
    g.setState(x, -1, PlanningGrid::kOccupied);
    for (int y = 0; y < 3; ++y) g.setState(x, y, PlanningGrid::kFree);
    const bool wide = x >= 2 && x <= 7;
    if (!wide && x != 15) g.setState(x, 3, PlanningGrid::kOccupied);
  }
  for (int y = -1; y <= 3; ++y) {
    g.setState(-1, y, PlanningGrid::kOccupied);
    g.setState(20, y, PlanningGrid::kOccupied);
  }
  g.settle();
  SearchWorkspace ws;
  std::vector<FrontierCluster> clusters = findFrontierClusters(g, 1, {}, 1.0, &ws);
  ASSERT_EQ(clusters.size(), 2U);
  const FrontierCluster& wide = clusters[0].cells > clusters[1].cells ? clusters[0] : clusters[1];
  EXPECT_EQ(wide.cells, 6);
  EXPECT_NEAR(wide.centroid.x, (4.5 + 0.5) * 0.2, 1e-9);
  EXPECT_NEAR(wide.centroid.y, 2.5 * 0.2, 1e-9);
  clusters = findFrontierClusters(g, 3, {}, 1.0, &ws);
  ASSERT_EQ(clusters.size(), 1U);
  EXPECT_EQ(clusters[0].cells, 6);
  clusters = findFrontierClusters(g, 3, {Point2{1.0, 0.5}}, 0.3, &ws);
  ASSERT_EQ(clusters.size(), 1U);
  EXPECT_TRUE(clusters[0].blacklisted);
}

// A 40 x 40 free room walled all round, with a box of `inside` x `inside` never-seen cells in the
// middle whose outline is occupied except one cell (a gap the scans saw through as free).
PlanningGrid roomWithBox(int inside) {
  PlanningGrid g(0.2, bare());
  const int lo = 20 - inside / 2;
  const int hi = lo + inside - 1;
  for (int y = -1; y <= 40; ++y) {
    for (int x = -1; x <= 40; ++x) {
      const bool wall = x < 0 || y < 0 || x > 39 || y > 39;
      const bool box = x >= lo - 1 && x <= hi + 1 && y >= lo - 1 && y <= hi + 1;
      const bool outline = box && (x == lo - 1 || y == lo - 1 || x == hi + 1 || y == hi + 1);
      const bool gap = x == lo - 1 && y == lo + 1;
      if (box && !outline) continue;  // never seen
      g.setState(x, y, wall || (outline && !gap) ? PlanningGrid::kOccupied : PlanningGrid::kFree);
    }
  }
  g.settle();
  return g;
}

TEST(FrontierClusters, AnEnclosedUnknownPocketIsNoFrontier) {
  SearchWorkspace ws;
  // A 1.2 m box (36 unknown cells): its gap's free cell borders the inside, a frontier of 1 cell
  // plus the outline cells' free neighbours that see it diagonally.
  const PlanningGrid small = roomWithBox(6);
  const std::vector<FrontierCluster> all = findFrontierClusters(small, 1, {}, 1.0, &ws);
  ASSERT_EQ(all.size(), 1U);
  EXPECT_TRUE(findFrontierClusters(small, 1, {}, 1.0, &ws, 100).empty());
  // Larger than the pocket limit: still a frontier (it may be a room behind a door).
  const PlanningGrid large = roomWithBox(12);  // 144 cells
  EXPECT_EQ(findFrontierClusters(large, 1, {}, 1.0, &ws, 100).size(), 1U);
  EXPECT_TRUE(findFrontierClusters(large, 1, {}, 1.0, &ws, 145).empty());
  // The planner's default (4 m^2 = 100 cells here): nothing left to explore in the small room.
  FrontierPlannerConfig config;
  config.min_frontier_size = 0.2;
  const PlannedPath none = planToFrontier(small, Pose2D{1.0, 1.0, 0.0}, config, {}, &ws);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.reason, "no frontier left");
  const PlannedPath door = planToFrontier(large, Pose2D{1.0, 1.0, 0.0}, config, {}, &ws);
  EXPECT_TRUE(door.found) << door.reason;
}

class NearestFrontier : public ::testing::Test {
 protected:
  // Corridor y = 0..2 from x = 0 to 39: the narrow opening near the robot at x = 8 (2 cells) and a
  // wide one far away at x = 30..37 (8 cells).
  NearestFrontier() : g(0.2, bare()) {
    for (int x = -1; x <= 40; ++x) {
      g.setState(x, -1, PlanningGrid::kOccupied);
      for (int y = 0; y < 3; ++y) g.setState(x, y, PlanningGrid::kFree);
      const bool open = (x >= 8 && x <= 9) || (x >= 30 && x <= 37);
      if (!open) g.setState(x, 3, PlanningGrid::kOccupied);
    }
    for (int y = -1; y <= 3; ++y) {
      g.setState(-1, y, PlanningGrid::kOccupied);
      g.setState(40, y, PlanningGrid::kOccupied);
    }
    g.settle();
    config.min_frontier_size = 0.3;
    config.min_goal_distance = 0.0;
  }
  PlanningGrid g;
  FrontierPlannerConfig config;
  SearchWorkspace ws;
  Pose2D robot{0.1, 0.3, 0.0};
};

TEST_F(NearestFrontier, PicksTheNearestByPath) {
  const PlannedPath p = planToFrontier(g, robot, config, {}, &ws);
  ASSERT_TRUE(p.found) << p.reason;
  EXPECT_EQ(p.clusters, 2);
  EXPECT_EQ(p.goal_cells, 2);
  const mapping::CellIndex goal = g.cellOf(p.goal.x, p.goal.y);
  EXPECT_EQ(goal.x, 8);
  EXPECT_EQ(goal.y, 2);
  EXPECT_NEAR(p.points.front().x, 0.1, 1e-9);
}

TEST_F(NearestFrontier, FrontiersOutsideTheBoundsAreNoGoals) {
  // Bounds that leave out the near opening (x = 8..9, 1.6-2.0 m): the far one is the goal; bounds
  // around neither: nothing is left to explore (turtlebot3_house's open door to the outside).
  config.bounds_min_x = 3.0;
  PlannedPath p = planToFrontier(g, robot, config, {}, &ws);
  ASSERT_TRUE(p.found) << p.reason;
  EXPECT_EQ(p.clusters, 1);
  EXPECT_EQ(p.goal_cells, 8);
  config.bounds_max_x = 5.0;
  p = planToFrontier(g, robot, config, {}, &ws);
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.clusters, 0);
  EXPECT_EQ(p.reason, "no frontier left");
}

TEST_F(NearestFrontier, GainScaleTradesDistanceForSize) {
  // The far cluster is 4.4 m further and 1.2 m larger: gain 2 gives it 2.4 m (still the near
  // one), gain 5 gives it 6 m (now the far one).
  config.gain_scale = 2.0;
  PlannedPath p = planToFrontier(g, robot, config, {}, &ws);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 2);
  config.gain_scale = 5.0;
  p = planToFrontier(g, robot, config, {}, &ws);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 8);
}

TEST_F(NearestFrontier, BlacklistedFrontiersAreSkippedAndNoneLeftIsSaid) {
  const PlannedPath first = planToFrontier(g, robot, config, {}, &ws);
  ASSERT_TRUE(first.found);
  PlannedPath p = planToFrontier(g, robot, config, {first.goal}, &ws);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 8);
  EXPECT_EQ(p.clusters, 1);
  for (int x = 0; x < 40; ++x) g.setState(x, 3, PlanningGrid::kOccupied);
  g.settle();
  p = planToFrontier(g, robot, config, {}, &ws);
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.reason, "no frontier left");
}

TEST_F(NearestFrontier, UnreachableFrontiersAreNotGoals) {
  for (int y = 0; y < 3; ++y) g.setState(5, y, PlanningGrid::kOccupied);  // the robot is shut in
  g.settle();
  const PlannedPath p = planToFrontier(g, robot, config, {}, &ws);
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.reason, "no frontier is reachable");
}

TEST_F(NearestFrontier, KeepsTheCurrentGoalUnlessAnotherIsClearlyNearer) {
  // From x = 20 the wide cluster (x >= 30) is 2.16 m away by path, the narrow one (x = 8, 9)
  // 2.36 m: the plain nearest is the wide one.
  robot = Pose2D{20 * 0.2 + 0.1, 0.1, 0.0};
  const Point2 narrow_goal = g.centreOf(9, 2);
  PlannedPath p = planToFrontier(g, robot, config, {}, &ws);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 8);
  // Committed to the narrow one, the wide one would have to be twice as near: keep the goal.
  p = planToFrontier(g, robot, config, {}, &ws, &narrow_goal);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 2);
  EXPECT_NEAR(p.path_cost, (9 + 2 * 1.4) * 0.2, 1e-9);
  // No hysteresis: the plain nearest again.
  config.goal_hysteresis = 1.0;
  p = planToFrontier(g, robot, config, {}, &ws, &narrow_goal);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 8);
  // From x = 25 the wide cluster is 1.16 m away, the narrow one 3.36 m: more than twice as near,
  // so it wins over the commitment.
  config.goal_hysteresis = 2.0;
  robot = Pose2D{25 * 0.2 + 0.1, 0.1, 0.0};
  p = planToFrontier(g, robot, config, {}, &ws, &narrow_goal);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 8);
  // A current goal whose region holds no frontier any more commits to nothing.
  const Point2 gone = g.centreOf(20, 0);
  config.goal_commit_radius = 1.0;
  robot = Pose2D{20 * 0.2 + 0.1, 0.1, 0.0};
  p = planToFrontier(g, robot, config, {}, &ws, &gone);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.goal_cells, 8);
}

TEST(AStar, AnUnreachableGoalIsGivenUpWithinTheBound) {
  // A 60 x 60 free square; the goal is walled in by a ring of occupied cells.
  PlanningGrid g = freeSquare(60);
  for (int d = -2; d <= 2; ++d) {
    g.setState(50 + d, 48, PlanningGrid::kOccupied);
    g.setState(50 + d, 52, PlanningGrid::kOccupied);
    g.setState(48, 50 + d, PlanningGrid::kOccupied);
    g.setState(52, 50 + d, PlanningGrid::kOccupied);
  }
  g.settle();
  FrontierPlannerConfig config;
  config.unknown_cost = 0.0;  // the unknown outside the square is never entered
  SearchWorkspace ws;
  const PlannedPath flood = planPath(g, centre(g, 0, 0), centre(g, 50, 50), config, &ws);
  EXPECT_FALSE(flood.found);
  EXPECT_GT(flood.expanded, 3000U);  // the whole square but the ring
  const PlannedPath bounded = planPath(g, centre(g, 0, 0), centre(g, 50, 50), config, &ws, 3.0);
  EXPECT_FALSE(bounded.found);
  EXPECT_LT(bounded.expanded, flood.expanded / 4);
  // A bound the path fits in changes nothing.
  const PlannedPath fits = planPath(g, centre(g, 0, 0), centre(g, 40, 0), config, &ws, 8.1);
  ASSERT_TRUE(fits.found) << fits.reason;
  EXPECT_NEAR(fits.path_cost, 40 * 0.2, 1e-9);
  // A goal on an occupied cell is refused without searching.
  const PlannedPath wall = planPath(g, centre(g, 0, 0), centre(g, 48, 50), config, &ws);
  EXPECT_FALSE(wall.found);
  EXPECT_EQ(wall.expanded, 0U);
}

TEST(FrontierPlannerConfig, BadValuesAreNamed) {
  FrontierPlannerConfig c;
  c.unknown_cost = 0.5;
  EXPECT_NE(c.validate().find("unknown_cost"), std::string::npos);
  c = FrontierPlannerConfig{};
  c.potential_scale = 0.0;
  EXPECT_NE(c.validate().find("potential_scale"), std::string::npos);
  c.potential_scale = -1.0;
  EXPECT_NE(c.validate().find("potential_scale = -1"), std::string::npos);
  c = FrontierPlannerConfig{};
  c.goal_hysteresis = 0.5;
  EXPECT_NE(c.validate().find("goal_hysteresis"), std::string::npos);
  c = FrontierPlannerConfig{};
  c.goal_commit_radius = std::nan("");
  EXPECT_NE(c.validate().find("goal_commit_radius"), std::string::npos);
  c = FrontierPlannerConfig{};
  c.min_unknown_area = -1.0;
  EXPECT_NE(c.validate().find("min_unknown_area = -1"), std::string::npos);
  c = FrontierPlannerConfig{};
  c.bounds_min_y = 2.0;
  c.bounds_max_y = 1.0;
  EXPECT_NE(c.validate().find("bounds_max_y"), std::string::npos);
  EXPECT_EQ(FrontierPlannerConfig{}.validate(), "");
}

}  // namespace
}  // namespace lidar_active_slam::exploration
