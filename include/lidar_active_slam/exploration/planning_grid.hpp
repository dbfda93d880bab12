#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/exploration/map_picture.hpp"
#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::exploration {

/// A point in the map frame (m).
struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// A planar robot pose in the map frame.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// An inclusive rectangle of cell indices (the mapping grid's: cell (i, j) covers
/// [i r, (i+1) r) x [j r, (j+1) r)).
struct CellRect {
  std::int32_t min_x = 0;
  std::int32_t min_y = 0;
  std::int32_t max_x = -1;
  std::int32_t max_y = -1;

  bool empty() const { return max_x < min_x || max_y < min_y; }
  void include(std::int32_t x, std::int32_t y);
  void unite(const CellRect& other);
  CellRect grown(std::int32_t cells) const;
};

/// How obstacles are grown from the robot's footprint (a costmap_2d inflation layer).
struct CostmapConfig {
  double robot_radius = 0.34;     ///< m; cells nearer an obstacle cell are lethal (Scout-mini
                                  ///< half width 0.29 m plus a margin)
  double inflation_radius = 1.2;  ///< m; the extra cost falls to zero here
  double inflation_cost = 60.0;   ///< cost units added at robot_radius (a free step costs 10)
  /// Empty when usable, else "field = value: rule".
  std::string validate() const;
};

/// The planner's view of the occupancy map: a dense window of cell states, a footprint-inflated
/// traversal cost and the frontier flags (free cells with an unknown 4-neighbour), kept up to date
/// incrementally: refresh() re-reads only the rectangle a scan touched, and the costs and flags
/// are recomputed only there (plus the inflation radius). The window grows in 64-cell tiles.
class PlanningGrid {
 public:
  enum State : std::uint8_t { kFree = 0, kUnknown = 1, kOccupied = 2 };
  static constexpr std::uint8_t kLethal = 255;
  static constexpr int kTile = 64;

  /// Throws std::invalid_argument for a bad config or resolution.
  PlanningGrid(double resolution, const CostmapConfig& config);

  /// Re-reads the cells of `rect` from the mapping grid (one hash lookup per 64 x 64 tile).
  void refresh(const mapping::OccupancyGrid2D& grid, const CellRect& rect);
  /// Re-reads every cell the mapping grid has.
  void refreshAll(const mapping::OccupancyGrid2D& grid);
  /// Takes a nav_msgs/OccupancyGrid-style picture (-1 unknown, percent otherwise; values >=
  /// occupied_percent are occupied), compares it with the stored states and re-examines only the
  /// cells that changed. Returns the changed rectangle. Throws std::invalid_argument for a picture
  /// whose resolution differs or whose origin is not on the cell lattice.
  CellRect updateFromPicture(const GridPicture& picture, int occupied_percent = 60);
  /// Sets one cell (tests, synthetic maps); costs and flags follow on the next settle().
  void setState(std::int32_t x, std::int32_t y, State state);
  /// Recomputes costs and frontier flags where setState() changed cells.
  void settle();

  double resolution() const { return resolution_; }
  const CostmapConfig& config() const { return config_; }
  mapping::CellIndex cellOf(double x, double y) const;
  Point2 centreOf(std::int32_t x, std::int32_t y) const;

  std::int32_t originX() const { return origin_x_; }  ///< cell index of column 0
  std::int32_t originY() const { return origin_y_; }
  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(std::int32_t x, std::int32_t y) const {
    return x >= origin_x_ && y >= origin_y_ && x < origin_x_ + width_ && y < origin_y_ + height_;
  }
  int indexOf(std::int32_t x, std::int32_t y) const {
    return (y - origin_y_) * width_ + (x - origin_x_);
  }
  State state(int index) const {
    return static_cast<State>(state_[static_cast<std::size_t>(index)]);
  }
  /// 0 far from obstacles, up to inflation_cost near them, kLethal within robot_radius.
  std::uint8_t cost(int index) const { return cost_[static_cast<std::size_t>(index)]; }
  /// A free cell with a 4-neighbour that is unknown and has never been known: cells that were
  /// known once and fell back to unknown (a person's trail cleared again, returns flickering
  /// in clutter) hide nothing new, and frontiers beside them sent the robot back and forth.
  bool frontier(int index) const { return frontier_[static_cast<std::size_t>(index)] != 0; }
  /// Whether the cell has ever been known (free or occupied).
  bool seen(int index) const { return seen_[static_cast<std::size_t>(index)] != 0; }
  /// State of any cell; outside the window it is unknown.
  State stateAt(std::int32_t x, std::int32_t y) const {
    return contains(x, y) ? state(indexOf(x, y)) : kUnknown;
  }
  std::size_t frontierCells() const { return frontier_count_; }
  /// Cells of the window that are known (free or occupied): what exploration has gained.
  std::size_t knownCells() const { return known_count_; }
  /// Frontier cells per 64 x 64 block of the window (row-major, width()/64 blocks a row), so a
  /// search for frontier cells skips blocks without any.
  const std::vector<std::int32_t>& frontierBlocks() const { return frontier_blocks_; }

 private:
  void ensure(const CellRect& rect);
  void recompute(const CellRect& changed);
  void setFrontier(int index, bool value);
  /// Unknown and never known (outside the window too): what a frontier borders.
  bool unseenAt(std::int32_t x, std::int32_t y) const {
    return !contains(x, y) || seen_[static_cast<std::size_t>(indexOf(x, y))] == 0;
  }
  /// Keeps known_count_ as a cell goes from state `from` to `to`.
  void countKnown(std::uint8_t from, std::uint8_t to) {
    known_count_ += static_cast<std::size_t>(to != kUnknown);
    known_count_ -= static_cast<std::size_t>(from != kUnknown);
  }

  double resolution_;
  CostmapConfig config_;
  std::int32_t origin_x_ = 0;
  std::int32_t origin_y_ = 0;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> state_;
  std::vector<std::uint8_t> cost_;
  std::vector<std::uint8_t> frontier_;
  std::vector<std::uint8_t> seen_;  ///< 1: the cell has been free or occupied
  std::vector<std::int32_t> frontier_blocks_;
  std::size_t frontier_count_ = 0;
  std::size_t known_count_ = 0;
  struct KernelCell {
    int dx;
    int dy;
    std::uint8_t cost;
  };
  std::vector<KernelCell> kernel_;  ///< the inflation disc
  int kernel_radius_ = 0;           ///< cells
  CellRect pending_;                ///< cells setState() changed
};

}  // namespace lidar_active_slam::exploration
