#include "lidar_active_slam/exploration/planning_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::exploration {

namespace {

std::int32_t floorTile(std::int32_t cell) {
  return static_cast<std::int32_t>(std::floor(static_cast<double>(cell) / PlanningGrid::kTile)) *
         PlanningGrid::kTile;
}

CellRect intersect(const CellRect& a, const CellRect& b) {
  CellRect out;
  out.min_x = std::max(a.min_x, b.min_x);
  out.min_y = std::max(a.min_y, b.min_y);
  out.max_x = std::min(a.max_x, b.max_x);
  out.max_y = std::min(a.max_y, b.max_y);
  return out;
}

}  // namespace

void CellRect::include(std::int32_t x, std::int32_t y) {
  if (empty()) {
    min_x = max_x = x;
    min_y = max_y = y;
    return;
  }
  min_x = std::min(min_x, x);
  min_y = std::min(min_y, y);
  max_x = std::max(max_x, x);
  max_y = std::max(max_y, y);
}

void CellRect::unite(const CellRect& other) {
  if (other.empty()) return;
  include(other.min_x, other.min_y);
  include(other.max_x, other.max_y);
}

CellRect CellRect::grown(std::int32_t cells) const {
  if (empty()) return *this;
  return CellRect{min_x - cells, min_y - cells, max_x + cells, max_y + cells};
}

std::string CostmapConfig::validate() const {
  if (!std::isfinite(robot_radius) || robot_radius < 0.0 || robot_radius > 5.0) {
    return common::badValue("robot_radius", robot_radius, "must be in [0, 5] m");
  }
  if (!std::isfinite(inflation_radius) || inflation_radius < robot_radius ||
      inflation_radius > 10.0) {
    return common::badValue("inflation_radius", inflation_radius,
                            "must be in [robot_radius, 10] m");
  }
  if (!std::isfinite(inflation_cost) || inflation_cost < 0.0 || inflation_cost > 250.0) {
    return common::badValue("inflation_cost", inflation_cost, "must be in [0, 250]");
  }
  return "";
}

PlanningGrid::PlanningGrid(double resolution, const CostmapConfig& config)
    : resolution_(resolution), config_(config) {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    throw std::invalid_argument(common::badValue("resolution", resolution, "must be > 0 m"));
  }
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  kernel_radius_ = static_cast<int>(std::ceil(config.inflation_radius / resolution));
  const double span = std::max(config.inflation_radius - config.robot_radius, 1e-9);
  for (int dy = -kernel_radius_; dy <= kernel_radius_; ++dy) {
    for (int dx = -kernel_radius_; dx <= kernel_radius_; ++dx) {
      const double d = std::hypot(dx, dy) * resolution;
      if (d > config.inflation_radius) continue;
      std::uint8_t cost = kLethal;
      if (d > config.robot_radius) {
        const double c = config.inflation_cost * (1.0 - (d - config.robot_radius) / span);
        cost = static_cast<std::uint8_t>(std::clamp(std::lround(c), 0L, 254L));
        if (cost == 0) continue;
      }
      kernel_.push_back({dx, dy, cost});
    }
  }
}

mapping::CellIndex PlanningGrid::cellOf(double x, double y) const {
  return {static_cast<std::int32_t>(std::floor(x / resolution_)),
          static_cast<std::int32_t>(std::floor(y / resolution_))};
}

Point2 PlanningGrid::centreOf(std::int32_t x, std::int32_t y) const {
  return {(x + 0.5) * resolution_, (y + 0.5) * resolution_};
}

void PlanningGrid::ensure(const CellRect& rect) {
  if (rect.empty()) return;
  CellRect want = rect;
  if (width_ > 0) {
    if (contains(rect.min_x, rect.min_y) && contains(rect.max_x, rect.max_y)) return;
    // Grow the sides that must grow, by a tile more, so that a growing map does not copy the
    // window every scan.
    const CellRect now{origin_x_, origin_y_, origin_x_ + width_ - 1, origin_y_ + height_ - 1};
    want = now;
    if (rect.min_x < now.min_x) want.min_x = rect.min_x - kTile;
    if (rect.min_y < now.min_y) want.min_y = rect.min_y - kTile;
    if (rect.max_x > now.max_x) want.max_x = rect.max_x + kTile;
    if (rect.max_y > now.max_y) want.max_y = rect.max_y + kTile;
  }
  const std::int32_t ox = floorTile(want.min_x);
  const std::int32_t oy = floorTile(want.min_y);
  const int w = floorTile(want.max_x) + kTile - ox;
  const int h = floorTile(want.max_y) + kTile - oy;
  std::vector<std::uint8_t> state(static_cast<std::size_t>(w) * h, kUnknown);
  std::vector<std::uint8_t> cost(state.size(), 0);
  std::vector<std::uint8_t> frontier(state.size(), 0);
  std::vector<std::uint8_t> seen(state.size(), 0);
  for (int y = 0; y < height_; ++y) {
    const std::size_t from = static_cast<std::size_t>(y) * width_;
    const std::size_t to = static_cast<std::size_t>(y + origin_y_ - oy) * w + (origin_x_ - ox);
    std::copy_n(state_.begin() + from, width_, state.begin() + to);
    std::copy_n(cost_.begin() + from, width_, cost.begin() + to);
    std::copy_n(frontier_.begin() + from, width_, frontier.begin() + to);
    std::copy_n(seen_.begin() + from, width_, seen.begin() + to);
  }
  state_.swap(state);
  cost_.swap(cost);
  frontier_.swap(frontier);
  seen_.swap(seen);
  origin_x_ = ox;
  origin_y_ = oy;
  width_ = w;
  height_ = h;
  frontier_blocks_.assign(static_cast<std::size_t>(w / kTile) * (h / kTile), 0);
  for (int i = 0; i < w * h; ++i) {
    if (frontier_[static_cast<std::size_t>(i)] == 0) continue;
    const int bx = (i % w) / kTile;
    const int by = (i / w) / kTile;
    ++frontier_blocks_[static_cast<std::size_t>(by * (w / kTile) + bx)];
  }
}

void PlanningGrid::setFrontier(int index, bool value) {
  std::uint8_t& flag = frontier_[static_cast<std::size_t>(index)];
  if ((flag != 0) == value) return;
  flag = value ? 1 : 0;
  const int block = ((index / width_) / kTile) * (width_ / kTile) + (index % width_) / kTile;
  frontier_blocks_[static_cast<std::size_t>(block)] += value ? 1 : -1;
  if (value) {
    ++frontier_count_;
  } else {
    --frontier_count_;
  }
}

void PlanningGrid::refresh(const mapping::OccupancyGrid2D& grid, const CellRect& rect) {
  if (rect.empty()) return;
  ensure(rect);
  constexpr int kSize = mapping::OccupancyGrid2D::kTileSize;
  CellRect changed;
  const std::int32_t tx0 = floorTile(rect.min_x) / kSize;
  const std::int32_t ty0 = floorTile(rect.min_y) / kSize;
  const std::int32_t tx1 = floorTile(rect.max_x) / kSize;
  const std::int32_t ty1 = floorTile(rect.max_y) / kSize;
  for (std::int32_t ty = ty0; ty <= ty1; ++ty) {
    for (std::int32_t tx = tx0; tx <= tx1; ++tx) {
      const mapping::OccupancyGrid2D::Tile* tile = grid.findTile(tx, ty);
      const CellRect part = intersect(
          rect, CellRect{tx * kSize, ty * kSize, tx * kSize + kSize - 1, ty * kSize + kSize - 1});
      for (std::int32_t y = part.min_y; y <= part.max_y; ++y) {
        for (std::int32_t x = part.min_x; x <= part.max_x; ++x) {
          State s = kUnknown;
          if (tile != nullptr) {
            const float l = tile->log_odds[static_cast<std::size_t>((y - ty * kSize) * kSize +
                                                                    (x - tx * kSize))];
            const mapping::CellState cs = grid.stateOf(l);
            s = cs == mapping::CellState::kFree
                    ? kFree
                    : (cs == mapping::CellState::kOccupied ? kOccupied : kUnknown);
          }
          const auto i = static_cast<std::size_t>(indexOf(x, y));
          std::uint8_t& cell = state_[i];
          if (cell != s) {
            countKnown(cell, s);
            cell = s;
            seen_[i] |= static_cast<std::uint8_t>(s != kUnknown);
            changed.include(x, y);
          }
        }
      }
    }
  }
  recompute(changed);
}

void PlanningGrid::refreshAll(const mapping::OccupancyGrid2D& grid) {
  mapping::CellIndex lo;
  mapping::CellIndex hi;
  if (!grid.bounds(&lo, &hi)) return;
  refresh(grid, CellRect{lo.x, lo.y, hi.x, hi.y});
}

CellRect PlanningGrid::updateFromPicture(const GridPicture& picture, int occupied_percent) {
  if (std::fabs(picture.resolution - resolution_) > 1e-6 * resolution_) {
    throw std::invalid_argument("map resolution " + std::to_string(picture.resolution) +
                                " m differs from the planner's " + std::to_string(resolution_) +
                                " m");
  }
  if (picture.width < 0 || picture.height < 0 ||
      picture.cells.size() != static_cast<std::size_t>(picture.width) * picture.height) {
    throw std::invalid_argument("map cells do not fill width x height");
  }
  const double fx = picture.origin_x / resolution_;
  const double fy = picture.origin_y / resolution_;
  const auto ox = static_cast<std::int32_t>(std::lround(fx));
  const auto oy = static_cast<std::int32_t>(std::lround(fy));
  if (std::fabs(fx - ox) > 1e-3 || std::fabs(fy - oy) > 1e-3) {
    throw std::invalid_argument("map origin is not on the planner's cell lattice");
  }
  CellRect changed;
  if (picture.width == 0 || picture.height == 0) return changed;
  ensure(CellRect{ox, oy, ox + picture.width - 1, oy + picture.height - 1});
  for (int r = 0; r < picture.height; ++r) {
    const std::int8_t* row = picture.cells.data() + static_cast<std::size_t>(r) * picture.width;
    std::uint8_t* out = state_.data() + indexOf(ox, oy + r);
    std::uint8_t* seen = seen_.data() + indexOf(ox, oy + r);
    for (int c = 0; c < picture.width; ++c) {
      const int v = row[c];
      const std::uint8_t s = v < 0 ? kUnknown : (v >= occupied_percent ? kOccupied : kFree);
      if (out[c] != s) {
        countKnown(out[c], s);
        out[c] = s;
        seen[c] |= static_cast<std::uint8_t>(s != kUnknown);
        changed.include(ox + c, oy + r);
      }
    }
  }
  recompute(changed);
  return changed;
}

void PlanningGrid::setState(std::int32_t x, std::int32_t y, State state) {
  ensure(CellRect{x, y, x, y});
  const auto i = static_cast<std::size_t>(indexOf(x, y));
  std::uint8_t& cell = state_[i];
  countKnown(cell, state);
  cell = state;
  seen_[i] |= static_cast<std::uint8_t>(state != kUnknown);
  pending_.include(x, y);
}

void PlanningGrid::settle() {
  recompute(pending_);
  pending_ = CellRect{};
}

void PlanningGrid::recompute(const CellRect& changed) {
  if (changed.empty()) return;
  const CellRect window{origin_x_, origin_y_, origin_x_ + width_ - 1, origin_y_ + height_ - 1};
  // Costs: every cell within the inflation radius of a changed cell, from every obstacle within
  // the radius of those.
  const CellRect costs = intersect(changed.grown(kernel_radius_), window);
  for (std::int32_t y = costs.min_y; y <= costs.max_y; ++y) {
    std::fill_n(cost_.begin() + indexOf(costs.min_x, y), costs.max_x - costs.min_x + 1,
                std::uint8_t{0});
  }
  const CellRect sources = intersect(costs.grown(kernel_radius_), window);
  for (std::int32_t y = sources.min_y; y <= sources.max_y; ++y) {
    const std::uint8_t* row = state_.data() + indexOf(sources.min_x, y);
    for (std::int32_t x = sources.min_x; x <= sources.max_x; ++x) {
      if (row[x - sources.min_x] != kOccupied) continue;
      const bool inner = x - kernel_radius_ >= costs.min_x && x + kernel_radius_ <= costs.max_x &&
                         y - kernel_radius_ >= costs.min_y && y + kernel_radius_ <= costs.max_y;
      const int centre = indexOf(x, y);
      for (const KernelCell& k : kernel_) {
        if (!inner) {
          const std::int32_t tx = x + k.dx;
          const std::int32_t ty = y + k.dy;
          if (tx < costs.min_x || tx > costs.max_x || ty < costs.min_y || ty > costs.max_y) {
            continue;
          }
        }
        std::uint8_t& c = cost_[static_cast<std::size_t>(centre + k.dy * width_ + k.dx)];
        if (k.cost > c) c = k.cost;
      }
    }
  }
  // Frontier flags: a changed cell and its neighbours.
  const CellRect flags = intersect(changed.grown(1), window);
  for (std::int32_t y = flags.min_y; y <= flags.max_y; ++y) {
    for (std::int32_t x = flags.min_x; x <= flags.max_x; ++x) {
      const int i = indexOf(x, y);
      bool f = false;
      if (state_[static_cast<std::size_t>(i)] == kFree) {
        f = unseenAt(x - 1, y) || unseenAt(x + 1, y) || unseenAt(x, y - 1) || unseenAt(x, y + 1);
      }
      setFrontier(i, f);
    }
  }
}

}  // namespace lidar_active_slam::exploration
