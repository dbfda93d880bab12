#include "lidar_active_slam/mapping/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::mapping {

namespace {

using common::badValue;

bool isProbability(double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; }

}  // namespace

float logOddsOf(double probability) {
  return static_cast<float>(std::log(probability / (1.0 - probability)));
}

double probabilityOf(float log_odds) {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds)));
}

std::string OccupancyGridConfig::validate() const {
  if (!std::isfinite(resolution) || resolution <= 0.0 || resolution > 10.0) {
    return badValue("resolution", resolution, "must be in (0, 10] m");
  }
  if (!isProbability(hit_probability) || hit_probability <= 0.5) {
    return badValue("hit_probability", hit_probability, "must be in (0.5, 1)");
  }
  if (!isProbability(miss_probability) || miss_probability >= 0.5) {
    return badValue("miss_probability", miss_probability, "must be in (0, 0.5)");
  }
  if (!isProbability(min_probability) || min_probability >= 0.5) {
    return badValue("min_probability", min_probability, "must be in (0, 0.5)");
  }
  if (!isProbability(max_probability) || max_probability <= 0.5) {
    return badValue("max_probability", max_probability, "must be in (0.5, 1)");
  }
  if (!isProbability(occupied_threshold) || occupied_threshold <= 0.5 ||
      occupied_threshold > max_probability) {
    return badValue("occupied_threshold", occupied_threshold, "must be in (0.5, max_probability]");
  }
  if (!isProbability(free_threshold) || free_threshold >= 0.5 || free_threshold < min_probability) {
    return badValue("free_threshold", free_threshold, "must be in [min_probability, 0.5)");
  }
  if (pooling < 1 || pooling > OccupancyGrid2D::kTileSize || (pooling & (pooling - 1)) != 0) {
    return badValue("pooling", pooling, "must be a power of two from 1 to 64");
  }
  return "";
}

OccupancyGrid2D::OccupancyGrid2D(const OccupancyGridConfig& config)
    : config_(config),
      hit_(logOddsOf(config.hit_probability)),
      miss_(logOddsOf(config.miss_probability)),
      min_l_(logOddsOf(config.min_probability)),
      max_l_(logOddsOf(config.max_probability)),
      occupied_l_(logOddsOf(config.occupied_threshold)),
      free_l_(logOddsOf(config.free_threshold)),
      pooled_side_(kTileSize / std::max(config.pooling, 1)),
      information_table_(min_l_, max_l_) {}

CellIndex OccupancyGrid2D::cellOf(double x, double y) const {
  return {static_cast<std::int32_t>(std::floor(x / config_.resolution)),
          static_cast<std::int32_t>(std::floor(y / config_.resolution))};
}

const OccupancyGrid2D::Tile* OccupancyGrid2D::findTile(std::int32_t tile_x,
                                                       std::int32_t tile_y) const {
  const auto found = tiles_.find(tileKey(tile_x, tile_y));
  return found == tiles_.end() ? nullptr : found->second.get();
}

OccupancyGrid2D::Tile* OccupancyGrid2D::tile(std::int32_t tile_x, std::int32_t tile_y) {
  std::unique_ptr<Tile>& slot = tiles_[tileKey(tile_x, tile_y)];
  if (!slot) {
    slot = std::make_unique<Tile>();
    slot->tile_x = tile_x;
    slot->tile_y = tile_y;
    slot->pooled.assign(static_cast<std::size_t>(pooled_side_ * pooled_side_), CellState::kUnknown);
  }
  return slot.get();
}

float OccupancyGrid2D::logOdds(const CellIndex& cell) const {
  const Tile* found = findTile(cell.x >> kTileBits, cell.y >> kTileBits);
  if (found == nullptr) return 0.0F;
  return found->log_odds[static_cast<std::size_t>(((cell.y & (kTileSize - 1)) << kTileBits) |
                                                  (cell.x & (kTileSize - 1)))];
}

CellState OccupancyGrid2D::pooledState(std::int32_t block_x, std::int32_t block_y) const {
  const std::int32_t cell_x = block_x * config_.pooling;
  const std::int32_t cell_y = block_y * config_.pooling;
  const Tile* found = findTile(cell_x >> kTileBits, cell_y >> kTileBits);
  if (found == nullptr) return CellState::kUnknown;
  const int bx = (cell_x & (kTileSize - 1)) / config_.pooling;
  const int by = (cell_y & (kTileSize - 1)) / config_.pooling;
  return found->pooled[static_cast<std::size_t>(by * pooled_side_ + bx)];
}

void OccupancyGrid2D::update(const CellIndex& cell, bool hit) {
  Tile* t = tile(cell.x >> kTileBits, cell.y >> kTileBits);
  addToCell(t, ((cell.y & (kTileSize - 1)) << kTileBits) | (cell.x & (kTileSize - 1)),
            hit ? hit_ : miss_);
}

void OccupancyGrid2D::setLogOdds(const CellIndex& cell, float log_odds) {
  Tile* t = tile(cell.x >> kTileBits, cell.y >> kTileBits);
  const int index = ((cell.y & (kTileSize - 1)) << kTileBits) | (cell.x & (kTileSize - 1));
  addToCell(t, index, log_odds - t->log_odds[static_cast<std::size_t>(index)]);
}

void OccupancyGrid2D::onStateChange(Tile* t, int index, float old, float updated) {
  const bool was_known = stateOf(old) != CellState::kUnknown;
  const bool is_known = stateOf(updated) != CellState::kUnknown;
  known_cells_ += is_known;
  known_cells_ -= was_known;
  if (region_ && was_known != is_known &&
      region_->contains({t->tile_x * kTileSize + (index & (kTileSize - 1)),
                         t->tile_y * kTileSize + (index >> kTileBits)})) {
    known_explorable_cells_ += is_known;
    known_explorable_cells_ -= was_known;
  }
  refreshPooled(t, index);
}

void OccupancyGrid2D::setExplorableRegion(std::shared_ptr<const ExplorableRegion> region) {
  region_ = std::move(region);
  known_explorable_cells_ = recomputeKnownExplorableCells();
}

std::size_t OccupancyGrid2D::recomputeKnownExplorableCells() const {
  if (!region_) return 0;
  std::size_t known = 0;
  for (const auto& entry : tiles_) {
    const Tile& t = *entry.second;
    for (int index = 0; index < kTileCells; ++index) {
      if (stateOf(t.log_odds[static_cast<std::size_t>(index)]) == CellState::kUnknown) continue;
      known += region_->contains({t.tile_x * kTileSize + (index & (kTileSize - 1)),
                                  t.tile_y * kTileSize + (index >> kTileBits)});
    }
  }
  return known;
}

void OccupancyGrid2D::refreshPooled(Tile* t, int index) {
  const int p = config_.pooling;
  const int bx = (index & (kTileSize - 1)) / p;
  const int by = (index >> kTileBits) / p;
  CellState pooled = CellState::kUnknown;
  for (int y = by * p; y < (by + 1) * p; ++y) {
    for (int x = bx * p; x < (bx + 1) * p; ++x) {
      pooled = pooledOf(pooled, stateOf(t->log_odds[static_cast<std::size_t>(y * kTileSize + x)]));
    }
  }
  t->pooled[static_cast<std::size_t>(by * pooled_side_ + bx)] = pooled;
}

double OccupancyGrid2D::informationBits() const {
  return static_cast<double>(information_) /
         static_cast<double>(CellInformationTable::kInformationOne);
}

double OccupancyGrid2D::knownArea() const {
  return static_cast<double>(known_cells_) * config_.resolution * config_.resolution;
}

std::int64_t OccupancyGrid2D::recomputeInformationFixed() const {
  std::int64_t sum = 0;
  for (const auto& entry : tiles_) {
    for (const float l : entry.second->log_odds) sum += information_table_.information(l);
  }
  return sum;
}

std::size_t OccupancyGrid2D::recomputeKnownCells() const {
  std::size_t known = 0;
  for (const auto& entry : tiles_) {
    for (const float l : entry.second->log_odds) known += stateOf(l) != CellState::kUnknown;
  }
  return known;
}

std::size_t OccupancyGrid2D::memoryBytes() const {
  const std::size_t per_tile =
      sizeof(Tile) + sizeof(CellState) * static_cast<std::size_t>(pooled_side_ * pooled_side_) +
      sizeof(std::unique_ptr<Tile>) + sizeof(std::uint64_t) + 2 * sizeof(void*);
  return tiles_.size() * per_tile + tiles_.bucket_count() * sizeof(void*) + sizeof(*this);
}

bool OccupancyGrid2D::bounds(CellIndex* min_cell, CellIndex* max_cell) const {
  if (tiles_.empty()) return false;
  std::int32_t min_tx = std::numeric_limits<std::int32_t>::max();
  std::int32_t min_ty = min_tx;
  std::int32_t max_tx = std::numeric_limits<std::int32_t>::min();
  std::int32_t max_ty = max_tx;
  for (const auto& entry : tiles_) {
    min_tx = std::min(min_tx, entry.second->tile_x);
    min_ty = std::min(min_ty, entry.second->tile_y);
    max_tx = std::max(max_tx, entry.second->tile_x);
    max_ty = std::max(max_ty, entry.second->tile_y);
  }
  *min_cell = {min_tx * kTileSize, min_ty * kTileSize};
  *max_cell = {max_tx * kTileSize + kTileSize - 1, max_ty * kTileSize + kTileSize - 1};
  return true;
}

void OccupancyGrid2D::clear() {
  tiles_.clear();
  information_ = 0;
  known_cells_ = 0;
  known_explorable_cells_ = 0;
}

}  // namespace lidar_active_slam::mapping
