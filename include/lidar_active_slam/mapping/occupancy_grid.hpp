#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "lidar_active_slam/common/map_server_io.hpp"
#include "lidar_active_slam/mapping/cell_entropy.hpp"

namespace lidar_active_slam::mapping {

/// What a cell is (the same three states as a map_server map's).
using common::CellState;

/// The state of a pooled block from two of its cells: occupied beats free beats unknown, so that a
/// wall never vanishes from a coarser view and a block partly seen free counts as seen.
inline CellState pooledOf(CellState a, CellState b) {
  if (a == CellState::kOccupied || b == CellState::kOccupied) return CellState::kOccupied;
  if (a == CellState::kFree || b == CellState::kFree) return CellState::kFree;
  return CellState::kUnknown;
}

/// Parameters of the global log-odds grid.
struct OccupancyGridConfig {
  double resolution = 0.2;          ///< m per cell side
  double hit_probability = 0.7;     ///< p(occupied | a return in the cell)
  double miss_probability = 0.4;    ///< p(occupied | a ray through the cell)
  double min_probability = 0.12;    ///< clamp: a free cell can still turn occupied quickly
  double max_probability = 0.97;    ///< clamp: an occupied cell can still be cleared
  double occupied_threshold = 0.6;  ///< p >= this: occupied
  double free_threshold = 0.45;     ///< p <= this: free; in between: unknown
  int pooling = 2;  ///< cells per side of the pooled (local-map) level; must divide 64
  /// Empty when valid, else a sentence naming the bad field and value.
  std::string validate() const;
};

/// Integer cell coordinates: cell (i, j) covers [i r, (i+1) r) x [j r, (j+1) r) in the map frame.
struct CellIndex {
  std::int32_t x = 0;
  std::int32_t y = 0;
  bool operator==(const CellIndex& other) const { return x == other.x && y == other.y; }
};

/// The cells that count for the explored ratio and H(m) (eq. 12-13): the ground truth's explorable
/// area on the grid's lattice. Cell (min_x + i, min_y + j) is cells[j * width + i].
struct ExplorableRegion {
  std::int32_t min_x = 0;
  std::int32_t min_y = 0;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> cells;  ///< 1 = explorable
  std::size_t count = 0;            ///< cells set to 1
  bool contains(const CellIndex& cell) const {
    const std::int64_t i = static_cast<std::int64_t>(cell.x) - min_x;
    const std::int64_t j = static_cast<std::int64_t>(cell.y) - min_y;
    return i >= 0 && j >= 0 && i < width && j < height &&
           cells[static_cast<std::size_t>(j * width + i)] != 0;
  }
};

/// A global 2D occupancy grid in log-odds that grows with the explored area: 64 x 64-cell tiles in
/// a hash map, so a 1 km site costs memory only where the robot has been. It maintains the map's
/// information sum (for H(m) of eq. 12) and the count of known cells incrementally, from each cell
/// whose value changes, and a pooled state level for the local map.
class OccupancyGrid2D {
 public:
  static constexpr int kTileBits = 6;
  static constexpr int kTileSize = 1 << kTileBits;
  static constexpr int kTileCells = kTileSize * kTileSize;

  struct Tile {
    std::int32_t tile_x = 0;
    std::int32_t tile_y = 0;
    std::array<float, kTileCells> log_odds{};  ///< row-major: index = local_y * 64 + local_x
    std::vector<CellState> pooled;             ///< pooledOf() over each pooling x pooling block
  };

  explicit OccupancyGrid2D(const OccupancyGridConfig& config);

  const OccupancyGridConfig& config() const { return config_; }
  double resolution() const { return config_.resolution; }
  float hitLogOdds() const { return hit_; }
  float missLogOdds() const { return miss_; }

  CellIndex cellOf(double x, double y) const;
  /// Log-odds of a cell; 0 (p = 0.5) where nothing was ever observed.
  float logOdds(const CellIndex& cell) const;
  CellState state(const CellIndex& cell) const { return stateOf(logOdds(cell)); }
  CellState stateOf(float log_odds) const {
    return log_odds >= occupied_l_ ? CellState::kOccupied
                                   : (log_odds <= free_l_ ? CellState::kFree : CellState::kUnknown);
  }
  /// State of a block of the pooled level (block (i, j) covers cells [i p, (i+1) p) x ...).
  CellState pooledState(std::int32_t block_x, std::int32_t block_y) const;

  /// One observation of a cell: a hit adds the hit log-odds, a miss the miss log-odds (clamped).
  void update(const CellIndex& cell, bool hit);
  /// Sets a cell's log-odds (clamped), e.g. when loading a saved map.
  void setLogOdds(const CellIndex& cell, float log_odds);
  /// Adds delta to cell `index` of an allocated tile (clamped), keeping the sums up to date.
  void addToCell(Tile* tile, int index, float delta) {
    float& cell = tile->log_odds[static_cast<std::size_t>(index)];
    const float old = cell;
    float updated = old + delta;
    updated = updated < min_l_ ? min_l_ : (updated > max_l_ ? max_l_ : updated);
    if (updated == old) return;
    cell = updated;
    recordChange(tile, index, old, updated);
  }

  /// The bulk path of ScanInserter: eight consecutive cells from `index` (a multiple of 8), one
  /// flag byte each in `flags` (0: untouched, bit 1 set: hit, else bit 0: miss, else bit 2: a miss
  /// unless the cell is occupied now). The eight clamped sums are computed branch-free; only cells
  /// whose value changed pay for the bookkeeping, and in a mapped area most cells already sit at a
  /// clamp.
  void applyFlags8(Tile* tile, int index, std::uint64_t flags) {
    float* cells = tile->log_odds.data() + index;
    float updated[8];
    int changed = 0;
    for (int j = 0; j < 8; ++j) {
      const auto flag = static_cast<std::uint8_t>(flags >> (8 * j));
      const bool miss = (flag & 1) != 0 || ((flag & 4) != 0 && cells[j] < occupied_l_);
      const float delta = (flag & 2) != 0 ? hit_ : (miss ? miss_ : 0.0F);
      float u = cells[j] + delta;
      u = u < min_l_ ? min_l_ : (u > max_l_ ? max_l_ : u);
      updated[j] = u;
      changed |= static_cast<int>(u != cells[j]) << j;
    }
    while (changed != 0) {
      const int j = __builtin_ctz(static_cast<unsigned>(changed));
      changed &= changed - 1;
      const float old = cells[j];
      cells[j] = updated[j];
      recordChange(tile, index + j, old, updated[j]);
    }
  }

  /// The tile with these tile coordinates, allocated (all unknown) when missing.
  Tile* tile(std::int32_t tile_x, std::int32_t tile_y);
  const Tile* findTile(std::int32_t tile_x, std::int32_t tile_y) const;
  template <typename F>
  void forEachTile(F&& visit) const {
    for (const auto& entry : tiles_) visit(*entry.second);
  }

  /// Sum over all cells of 1 - H(cell) in bits (eq. 12): H(m) = cells of the explorable area -
  /// this.
  double informationBits() const;
  std::int64_t informationFixed() const { return information_; }
  std::size_t knownCells() const { return known_cells_; }
  double knownArea() const;
  /// Restricts the exploration counts to a region (nullptr: none); recounts the known cells in it.
  void setExplorableRegion(std::shared_ptr<const ExplorableRegion> region);
  const ExplorableRegion* explorableRegion() const { return region_.get(); }
  /// Known (free or occupied) cells inside the explorable region; 0 without one.
  std::size_t knownExplorableCells() const { return known_explorable_cells_; }
  std::size_t recomputeKnownExplorableCells() const;
  /// Full rescans, for tests: they must equal the incremental values exactly.
  std::int64_t recomputeInformationFixed() const;
  std::size_t recomputeKnownCells() const;

  std::size_t tileCount() const { return tiles_.size(); }
  /// Bytes held by the tiles and the hash table.
  std::size_t memoryBytes() const;
  /// Cell range [min, max] covered by allocated tiles; false when the map is empty.
  bool bounds(CellIndex* min_cell, CellIndex* max_cell) const;
  void clear();

  static std::uint64_t tileKey(std::int32_t tile_x, std::int32_t tile_y) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tile_x)) << 32) |
           static_cast<std::uint32_t>(tile_y);
  }

 private:
  void recordChange(Tile* tile, int index, float old, float updated) {
    information_ += information_table_.information(updated) - information_table_.information(old);
    if (stateOf(old) != stateOf(updated)) onStateChange(tile, index, old, updated);
  }
  void onStateChange(Tile* tile, int index, float old, float updated);
  void refreshPooled(Tile* tile, int index);

  OccupancyGridConfig config_;
  float hit_;
  float miss_;
  float min_l_;
  float max_l_;
  float occupied_l_;
  float free_l_;
  int pooled_side_;  ///< blocks per tile side
  CellInformationTable information_table_;
  std::unordered_map<std::uint64_t, std::unique_ptr<Tile>> tiles_;
  std::int64_t information_ = 0;
  std::size_t known_cells_ = 0;
  std::shared_ptr<const ExplorableRegion> region_;
  std::size_t known_explorable_cells_ = 0;
};

/// log(p / (1 - p)).
float logOddsOf(double probability);
/// 1 / (1 + exp(-l)).
double probabilityOf(float log_odds);

}  // namespace lidar_active_slam::mapping
