#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lidar_active_slam/exploration/planning_grid.hpp"

namespace lidar_active_slam::exploration {

/// The nearest-frontier choice (Yamauchi 1997, with explore_lite's names and cost:
/// potential_scale * path length - gain_scale * frontier size).
struct FrontierPlannerConfig {
  double min_frontier_size = 0.6;  ///< m (cells x resolution); smaller clusters are ignored
  /// m^2: a cluster whose unknown side is a pocket smaller than this, enclosed by known cells, is
  /// no frontier: the never-seen inside of a box or a pillar (a gap in its outline leaves free
  /// cells beside it), which no viewpoint can see; env-3's clutter made the robot visit such goals
  /// in turn until each was blacklisted. 0: every cluster counts.
  double min_unknown_area = 4.0;
  double potential_scale = 1.0;    ///< weight of the path cost (m)
  double gain_scale = 0.0;         ///< weight of the cluster size (m); 0: plain nearest frontier
  double unknown_cost = 2.0;       ///< a step into unknown space costs this many free steps;
                                   ///< 0: unknown space is never entered
  double min_goal_distance = 0.6;  ///< m of path; nearer frontier cells are not goals
  double blacklist_radius = 1.0;   ///< m around a blacklisted goal where frontiers are ignored
  /// Goal commitment: with a current goal, a frontier farther than goal_commit_radius from it is
  /// taken only when its path cost times goal_hysteresis still beats the current goal's region
  /// (1: none). Keeps the robot from dithering between frontiers in opposite directions when the
  /// nearest frontier cell flickers in clutter.
  double goal_hysteresis = 2.0;
  double goal_commit_radius = 3.0;  ///< m around the current goal that counts as its region
  /// The area to explore (m, map frame): frontier clusters whose centroid lies outside are not
  /// goals (evaluate: the world's extent; turtlebot3_house's robot left the house through a door
  /// and explored the open ground around it). Unbounded by default.
  double bounds_min_x = -std::numeric_limits<double>::infinity();
  double bounds_min_y = -std::numeric_limits<double>::infinity();
  double bounds_max_x = std::numeric_limits<double>::infinity();
  double bounds_max_y = std::numeric_limits<double>::infinity();
  /// Empty when usable, else "field = value: rule".
  std::string validate() const;
};

/// A connected group (8-neighbour) of frontier cells.
struct FrontierCluster {
  int cells = 0;
  Point2 centroid;
  bool blacklisted = false;
  bool outside = false;  ///< centroid outside the planner's bounds: not a goal
};

/// Scratch memory of the searches, kept between calls so that planning allocates nothing; it holds
/// no state that changes a result.
class SearchWorkspace {
 public:
  void prepare(std::size_t cells);
  std::vector<std::uint32_t> cost;
  std::vector<std::uint32_t> visit;  ///< == generation: cost and parent are valid
  std::vector<std::uint8_t> parent;  ///< neighbour direction we came from; bit 7: escaping
  std::vector<std::int32_t> label;   ///< cluster of a frontier cell (valid when label_visit ==
  std::vector<std::uint32_t> label_visit;  ///< generation)
  std::vector<std::vector<int>> buckets;
  std::vector<int> queue;
  std::uint32_t generation = 0;
  std::vector<std::uint32_t> pocket_visit;  ///< == pocket_generation: seen by the pocket search
  std::vector<int> pocket_queue;
  std::uint32_t pocket_generation = 0;
};

/// The clusters of frontier cells of at least min_cells; with a workspace, its labels give each
/// frontier cell's cluster index (or -1 for a cluster too small, or one whose unknown side is an
/// enclosed pocket of fewer than max_pocket_cells unknown cells; 0: no such check).
std::vector<FrontierCluster> findFrontierClusters(const PlanningGrid& grid, int min_cells,
                                                  const std::vector<Point2>& blacklist,
                                                  double blacklist_radius,
                                                  SearchWorkspace* workspace,
                                                  int max_pocket_cells = 0);

/// min_unknown_area in cells of the given size (0: no pocket check).
int maxPocketCells(const FrontierPlannerConfig& config, double resolution);

/// Whether the unknown cells 8-connected to the given frontier cells form pockets of fewer than
/// max_cells in all, enclosed by known cells (a pocket touching the grid's edge is open).
bool enclosedUnknownPocket(const PlanningGrid& grid, const std::vector<int>& frontier_cells,
                           int max_cells, SearchWorkspace* workspace);

/// A path on the planning grid, cell centres from the robot's cell to the goal's.
struct PlannedPath {
  bool found = false;
  std::string reason;  ///< why not, when !found
  std::vector<Point2> points;
  Point2 goal;
  double length = 0.0;       ///< m along the points
  double cost = 0.0;         ///< the objective (potential_scale * path cost - gain_scale * size)
  double path_cost = 0.0;    ///< m: the path's cost (a free step costs its length)
  int goal_cells = 0;        ///< cells of the goal's cluster
  int clusters = 0;          ///< clusters large enough and not blacklisted
  int blacklisted = 0;       ///< clusters large enough, inside the bounds, but blacklisted
  std::size_t expanded = 0;  ///< cells the search settled
};

/// Dijkstra from the robot over the inflated grid to the best frontier cell; a pure function of
/// the grid, the pose, the config, the blacklist and the current goal (the workspace is scratch
/// memory). A robot inside the inflated zone may leave it (through non-occupied cells); no path
/// crosses an occupied cell or cuts the corner of a lethal one. With `current_goal`, frontier
/// cells outside its goal_commit_radius pay goal_hysteresis times their path cost.
PlannedPath planToFrontier(const PlanningGrid& grid, const Pose2D& robot,
                           const FrontierPlannerConfig& config,
                           const std::vector<Point2>& blacklist, SearchWorkspace* workspace,
                           const Point2* current_goal = nullptr);

/// A* between two points on the same grid and costs (octile heuristic). `max_cost` (m of path
/// cost) bounds the search: a goal that would cost more is reported unreachable without flooding
/// the whole map (which is what an unreachable goal costs otherwise). A goal inside the lethal
/// zone is unreachable at once.
PlannedPath planPath(const PlanningGrid& grid, const Point2& start, const Point2& goal,
                     const FrontierPlannerConfig& config, SearchWorkspace* workspace,
                     double max_cost = std::numeric_limits<double>::infinity());

}  // namespace lidar_active_slam::exploration
