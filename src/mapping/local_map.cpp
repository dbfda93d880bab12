#include "lidar_active_slam/mapping/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/mapping/ray_line.hpp"

namespace lidar_active_slam::mapping {

namespace {

constexpr float kValues[3] = {kLocalMapFree, kLocalMapUnknown, kLocalMapOccupied};

// World position of the centre of pixel (row, col): both extractors use exactly this arithmetic.
struct PixelGeometry {
  double x0, y0;          // centre of pixel (0, 0)
  double row_dx, row_dy;  // one row down = one cell backwards
  double col_dx, col_dy;  // one column right = one cell to the robot's right
  PixelGeometry(const RobotPose& pose, const LocalMapConfig& config) {
    const double c = std::cos(pose.yaw);
    const double s = std::sin(pose.yaw);
    const double half = (config.size / 2.0 - 0.5) * config.resolution;
    x0 = pose.x + c * half - s * half;
    y0 = pose.y + s * half + c * half;
    row_dx = -c * config.resolution;
    row_dy = -s * config.resolution;
    col_dx = s * config.resolution;
    col_dy = -c * config.resolution;
  }
  double x(int row, int col) const { return x0 + row * row_dx + col * col_dx; }
  double y(int row, int col) const { return y0 + row * row_dy + col * col_dy; }
};

/// The pixel a world point falls in (false outside the map): the inverse of PixelGeometry.
struct PixelLocator {
  double px, py, c, s, inverse_resolution, half;
  int size;
  PixelLocator(const RobotPose& pose, const LocalMapConfig& config)
      : px(pose.x),
        py(pose.y),
        c(std::cos(pose.yaw)),
        s(std::sin(pose.yaw)),
        inverse_resolution(1.0 / config.resolution),
        half(config.size / 2.0),
        size(config.size) {}
  bool locate(double x, double y, int* row, int* col) const {
    const double dx = x - px;
    const double dy = y - py;
    const double forward = c * dx + s * dy;
    const double left = -s * dx + c * dy;
    const double r = std::floor(half - forward * inverse_resolution);
    const double k = std::floor(half - left * inverse_resolution);
    if (!(r >= 0.0 && k >= 0.0 && r < size && k < size)) return false;
    *row = static_cast<int>(r);
    *col = static_cast<int>(k);
    return true;
  }
};

/// Range of block indices (pooled level) that can fall inside the map.
struct BlockRange {
  std::int32_t x0, y0, x1, y1;
};

BlockRange blockRange(const RobotPose& pose, const LocalMapConfig& config, double block) {
  const double reach = 0.5 * config.size * config.resolution * std::sqrt(2.0) + block;
  return {static_cast<std::int32_t>(std::floor((pose.x - reach) / block)),
          static_cast<std::int32_t>(std::floor((pose.y - reach) / block)),
          static_cast<std::int32_t>(std::floor((pose.x + reach) / block)),
          static_cast<std::int32_t>(std::floor((pose.y + reach) / block))};
}

double blockSize(const OccupancyGrid2D& grid) { return grid.resolution() * grid.config().pooling; }

/// The block coordinates of pixels first .. first + count - 1 of a row that starts at (x, y):
/// floor((x + col step_x) inverse) and the same in y, PixelGeometry's arithmetic (no fused
/// multiply-add) two pixels at a time, so the values of the per-pixel expression.
void blockCoordinates(double x, double y, double step_x, double step_y, double inverse, int first,
                      int count, std::int32_t* block_x, std::int32_t* block_y) {
  int k = 0;
#if defined(__SSE2__)
  const __m128d x2 = _mm_set1_pd(x);
  const __m128d y2 = _mm_set1_pd(y);
  const __m128d step_x2 = _mm_set1_pd(step_x);
  const __m128d step_y2 = _mm_set1_pd(step_y);
  const __m128d inverse2 = _mm_set1_pd(inverse);
  const __m128d two = _mm_set1_pd(2.0);
  const auto floor2 = [](__m128d value) {
    const __m128i truncated = _mm_cvttpd_epi32(value);  // in the low two lanes
    // All ones (-1) in a lane whose value lies below its truncation: floor = truncation - 1.
    const __m128i below = _mm_shuffle_epi32(
        _mm_castpd_si128(_mm_cmplt_pd(value, _mm_cvtepi32_pd(truncated))), _MM_SHUFFLE(3, 3, 2, 0));
    return _mm_add_epi32(truncated, below);
  };
  __m128d column = _mm_set_pd(first + 1.0, static_cast<double>(first));
  for (; k + 1 < count; k += 2) {
    const __m128i bx = floor2(_mm_mul_pd(_mm_add_pd(x2, _mm_mul_pd(column, step_x2)), inverse2));
    const __m128i by = floor2(_mm_mul_pd(_mm_add_pd(y2, _mm_mul_pd(column, step_y2)), inverse2));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(block_x + k), bx);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(block_y + k), by);
    column = _mm_add_pd(column, two);
  }
#endif
  for (; k < count; ++k) {
    block_x[k] = floorToInt((x + (first + k) * step_x) * inverse);
    block_y[k] = floorToInt((y + (first + k) * step_y) * inverse);
  }
}

/// Marks the pixel under the centre of every occupied block of `tile` occupied (when inside the
/// map). The pooled bytes are read eight at a time: a CellState is 0, 1 or 2, so a byte is
/// occupied exactly when its bit 1 is set.
void markOccupiedBlocks(const OccupancyGrid2D::Tile& tile, int shift, double block,
                        const PixelLocator& locator, LocalMap* out) {
  const CellState* pooled = tile.pooled.data();
  const int total = 1 << (2 * shift);
  const std::int32_t mask = (1 << shift) - 1;
  // The tile's first block, by multiplication: tile coordinates are negative left of and below the
  // origin, and a left shift of a negative number is undefined (UBSan, node_faults_occupancy).
  const int first_x = tile.tile_x * (1 << shift);
  const int first_y = tile.tile_y * (1 << shift);
  const auto mark = [&](int n) {
    int row = 0;
    int col = 0;
    const double x = (first_x + (n & mask) + 0.5) * block;
    const double y = (first_y + (n >> shift) + 0.5) * block;
    if (locator.locate(x, y, &row, &col)) {
      out->cells[static_cast<std::size_t>(row * out->size + col)] = kLocalMapOccupied;
    }
  };
  static_assert(static_cast<int>(CellState::kOccupied) == 2 &&
                    static_cast<int>(CellState::kUnknown) == 1 &&
                    static_cast<int>(CellState::kFree) == 0,
                "the word test reads bit 1 as occupied");
  constexpr std::uint64_t kBit1 = 0x0202020202020202ULL;
  int n = 0;
  for (; n + 8 <= total; n += 8) {
    std::uint64_t word;
    std::memcpy(&word, pooled + n, sizeof(word));
    word &= kBit1;
    while (word != 0) {
      mark(n + __builtin_ctzll(word) / 8);
      word &= word - 1;
    }
  }
  for (; n < total; ++n) {
    if (pooled[n] == CellState::kOccupied) mark(n);
  }
}

/// The columns [first, last] of a row, starting at (x, y) and stepping (step_x, step_y) per
/// column, whose pixels can lie in the box of blocks [bx0, bx1] x [by0, by1] (block coordinates
/// floor(x inverse)): a superset, with a block and a pixel to spare for rounding. Every other
/// pixel of the row is outside the allocated tiles, so unknown. first > last when none can.
void columnsInside(double x, double y, double step_x, double step_y, double inverse, double bx0,
                   double bx1, double by0, double by1, int size, int* first, int* last) {
  double lo = -1.0;
  double hi = size;
  const auto clip = [&lo, &hi](double start, double step, double a, double b) {
    // a - 1 <= (start + col step) <= b + 2 in block units, solved for col.
    const double from = a - 1.0 - start;
    const double to = b + 2.0 - start;
    if (std::fabs(step) < 1e-12) {
      if (from > 0.0 || to < 0.0) hi = lo - 1.0;  // the whole row is outside
      return;
    }
    const double c0 = from / step;
    const double c1 = to / step;
    lo = std::max(lo, std::min(c0, c1) - 1.0);
    hi = std::min(hi, std::max(c0, c1) + 1.0);
  };
  clip(x * inverse, step_x * inverse, bx0, bx1);
  clip(y * inverse, step_y * inverse, by0, by1);
  if (!(lo <= hi)) {
    *first = 0;
    *last = -1;
    return;
  }
  *first = std::max(0, static_cast<int>(std::floor(lo)));
  *last = std::min(size - 1, static_cast<int>(std::ceil(hi)));
}

}  // namespace

float localMapValue(CellState state) { return kValues[static_cast<int>(state)]; }

std::string LocalMapConfig::validate() const {
  if (size < 2 || size > 4096 || size % 2 != 0) {
    return common::badValue("size", size, "must be even, in [2, 4096]");
  } else if (!std::isfinite(resolution) || resolution <= 0.0 || resolution > 10.0) {
    return common::badValue("resolution", resolution, "must be in (0, 10] m");
  }
  return "";
}

void extractLocalMap(const OccupancyGrid2D& grid, const RobotPose& pose,
                     const LocalMapConfig& config, LocalMap* out) {
  out->size = config.size;
  out->resolution = config.resolution;
  out->cells.resize(static_cast<std::size_t>(config.size) * config.size);
  const PixelGeometry geometry(pose, config);
  const double inverse_block = 1.0 / blockSize(grid);
  const int pooling = grid.config().pooling;
  const int blocks_per_tile = OccupancyGrid2D::kTileSize / pooling;
  int shift = 0;
  while ((1 << shift) < blocks_per_tile) ++shift;
  const std::int32_t mask = blocks_per_tile - 1;
  // Per row, the block coordinates of a chunk of pixels first (blockCoordinates), then the run of
  // pixels in one tile at a time: one tile lookup per run, the pixels of a run without a branch.
  // Along a row the tile coordinates are monotone (every step of the arithmetic is), so the
  // pixels in the first pixel's tile are a prefix of the chunk and its end is found by bisection.
  constexpr int kChunk = 64;
  std::int32_t block_x[kChunk];
  std::int32_t block_y[kChunk];
  std::int32_t index[kChunk];
  // Only the pixels that can fall in an allocated tile are looked up, the rest is unknown: in a
  // 100 m map of an 85 x 32 m world most of every row.
  CellIndex min_cell;
  CellIndex max_cell;
  if (!grid.bounds(&min_cell, &max_cell)) {
    std::fill(out->cells.begin(), out->cells.end(), kLocalMapUnknown);
    return;
  }
  const std::int32_t min_tx = min_cell.x >> OccupancyGrid2D::kTileBits;
  const std::int32_t min_ty = min_cell.y >> OccupancyGrid2D::kTileBits;
  const std::int32_t max_tx = max_cell.x >> OccupancyGrid2D::kTileBits;
  const std::int32_t max_ty = max_cell.y >> OccupancyGrid2D::kTileBits;
  const double bx0 = static_cast<double>(min_tx) * blocks_per_tile;
  const double by0 = static_cast<double>(min_ty) * blocks_per_tile;
  const double bx1 = static_cast<double>(max_tx + 1) * blocks_per_tile - 1.0;
  const double by1 = static_cast<double>(max_ty + 1) * blocks_per_tile - 1.0;
  float* const cells = out->cells.data();
  for (int row = 0; row < config.size; ++row) {
    const double row_x = geometry.x0 + row * geometry.row_dx;
    const double row_y = geometry.y0 + row * geometry.row_dy;
    float* const row_cells = cells + static_cast<std::size_t>(row) * config.size;
    int inside_first = 0;
    int inside_last = -1;
    columnsInside(row_x, row_y, geometry.col_dx, geometry.col_dy, inverse_block, bx0, bx1, by0, by1,
                  config.size, &inside_first, &inside_last);
    if (inside_first > inside_last) {
      std::fill(row_cells, row_cells + config.size, kLocalMapUnknown);
      continue;
    }
    std::fill(row_cells, row_cells + inside_first, kLocalMapUnknown);
    std::fill(row_cells + inside_last + 1, row_cells + config.size, kLocalMapUnknown);
    float* cell = row_cells + inside_first;
    for (int first = inside_first; first <= inside_last; first += kChunk) {
      const int count = std::min(kChunk, inside_last + 1 - first);
      blockCoordinates(row_x, row_y, geometry.col_dx, geometry.col_dy, inverse_block, first, count,
                       block_x, block_y);
      for (int k = 0; k < count; ++k) {
        index[k] = ((block_y[k] & mask) << shift) | (block_x[k] & mask);
      }
      int k = 0;
      while (k < count) {
        const std::int32_t tx = block_x[k] >> shift;
        const std::int32_t ty = block_y[k] >> shift;
        int end = count;  // the first pixel of another tile: in (k, count]
        if ((block_x[count - 1] >> shift) != tx || (block_y[count - 1] >> shift) != ty) {
          int inside = k;
          end = count - 1;
          while (end - inside > 1) {
            const int middle = (inside + end) / 2;
            const bool same = (block_x[middle] >> shift) == tx && (block_y[middle] >> shift) == ty;
            (same ? inside : end) = middle;
          }
        }
        const OccupancyGrid2D::Tile* tile = grid.findTile(tx, ty);
        if (tile == nullptr) {
          std::fill(cell, cell + (end - k), kLocalMapUnknown);
          cell += end - k;
        } else {
          const CellState* pooled = tile->pooled.data();
          for (int i = k; i < end; ++i) *cell++ = kValues[static_cast<int>(pooled[index[i]])];
        }
        k = end;
      }
    }
  }
  // Area sampling of what matters most: every occupied block inside the map marks the pixel under
  // its centre, so a single-block obstacle between pixel centres (an oblique heading leaves up to
  // 17 % of the blocks unsampled) never vanishes. One pass over the pooled bytes of each tile.
  const double block = blockSize(grid);
  const PixelLocator locator(pose, config);
  const BlockRange range = blockRange(pose, config, block);
  for (std::int32_t ty = std::max(range.y0 >> shift, min_ty);
       ty <= std::min(range.y1 >> shift, max_ty); ++ty) {
    for (std::int32_t tx = std::max(range.x0 >> shift, min_tx);
         tx <= std::min(range.x1 >> shift, max_tx); ++tx) {
      const OccupancyGrid2D::Tile* t = grid.findTile(tx, ty);
      if (t != nullptr) markOccupiedBlocks(*t, shift, block, locator, out);
    }
  }
}

void extractLocalMapReference(const OccupancyGrid2D& grid, const RobotPose& pose,
                              const LocalMapConfig& config, LocalMap* out) {
  out->size = config.size;
  out->resolution = config.resolution;
  out->cells.assign(static_cast<std::size_t>(config.size) * config.size, kLocalMapUnknown);
  const PixelGeometry geometry(pose, config);
  const double inverse_block = 1.0 / blockSize(grid);
  for (int row = 0; row < config.size; ++row) {
    for (int col = 0; col < config.size; ++col) {
      const auto bx = static_cast<std::int32_t>(std::floor(geometry.x(row, col) * inverse_block));
      const auto by = static_cast<std::int32_t>(std::floor(geometry.y(row, col) * inverse_block));
      out->cells[static_cast<std::size_t>(row * config.size + col)] =
          localMapValue(grid.pooledState(bx, by));
    }
  }
  const double block = blockSize(grid);
  const PixelLocator locator(pose, config);
  const BlockRange range = blockRange(pose, config, block);
  for (std::int32_t by = range.y0; by <= range.y1; ++by) {
    for (std::int32_t bx = range.x0; bx <= range.x1; ++bx) {
      if (grid.pooledState(bx, by) != CellState::kOccupied) continue;
      int row = 0;
      int col = 0;
      if (locator.locate((bx + 0.5) * block, (by + 0.5) * block, &row, &col)) {
        out->cells[static_cast<std::size_t>(row * config.size + col)] = kLocalMapOccupied;
      }
    }
  }
}

}  // namespace lidar_active_slam::mapping
