#include "lidar_active_slam/exploration/people_guard.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace lidar_active_slam::exploration {

DodgeCommand guardAgainst(double linear, double angular, const Pose2D& pose,
                          const std::vector<MovingObstacle>& people, const Obstacles& statics,
                          const PathFollower& follower, const PersonAvoidanceConfig& avoidance,
                          const CommandCheck& allowed) {
  DodgeCommand out;
  out.linear = linear;
  out.angular = angular;
  if (people.empty()) return out;
  for (const MovingObstacle& person : people) {
    if (std::hypot(person.position.x - pose.x, person.position.y - pose.y) <=
        avoidance.slow_radius) {
      out.linear = std::clamp(out.linear, -avoidance.slow_speed, avoidance.slow_speed);
      break;
    }
  }
  const DodgeCommand d =
      dodgePeople(out.linear, out.angular, pose, people, statics, follower, avoidance, allowed);
  if (d.dodged) return d;
  out.clearance = d.clearance;
  out.contact_time = d.contact_time;
  return out;
}

Obstacles staticObstacles(const std::vector<Point2>& scan, const std::vector<std::uint8_t>& moving,
                          const std::vector<std::uint8_t>& unmapped,
                          const std::vector<Point2>& map_cells, double cell_size) {
  Obstacles statics;
  statics.cell_size = cell_size;
  statics.map_cells = map_cells;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (i < moving.size() && moving[i] != 0) continue;
    statics.scan.push_back(scan[i]);
    if (i < unmapped.size() && unmapped[i] != 0) statics.unmapped.push_back(scan[i]);
  }
  return statics;
}

std::vector<Point2> localMapObstacles(const std::vector<float>& cells, int size, double resolution,
                                      double range) {
  if (size <= 0 || cells.size() != static_cast<std::size_t>(size) * size || !(resolution > 0.0)) {
    throw std::invalid_argument("people guard: a local map of " + std::to_string(cells.size()) +
                                " cells is not " + std::to_string(size) + " x " +
                                std::to_string(size) + " at a positive resolution");
  }
  std::vector<Point2> out;
  const double half = (size / 2.0 - 0.5) * resolution;
  const int reach = static_cast<int>(std::ceil(range / resolution)) + 1;
  const int centre = size / 2;
  const int lo = std::max(0, centre - reach);
  const int hi = std::min(size - 1, centre + reach);
  for (int row = lo; row <= hi; ++row) {
    for (int col = lo; col <= hi; ++col) {
      if (!(cells[static_cast<std::size_t>(row) * size + col] >= 0.75F)) continue;
      const Point2 p{half - row * resolution, half - col * resolution};
      if (std::hypot(p.x, p.y) <= range) out.push_back(p);
    }
  }
  return out;
}

PeopleGuard::PeopleGuard(const FrontierExplorerConfig& config)
    : config_(config), tracker_(config.avoidance), follower_(config.follower) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("people guard: " + why);
}

void PeopleGuard::reset() {
  tracker_.reset();
  statics_ = Obstacles{};
}

void PeopleGuard::update(double now, const Pose2D& pose, const std::vector<Point2>& scan,
                         const std::vector<Point2>& map_cells, double cell_size) {
  if (!config_.avoidance.enabled) return;
  // A point with an occupied cell in its own or a neighbouring cell is what the map already
  // explains: the cells keyed by their index on a grid of cell_size, one lookup per neighbour.
  std::vector<std::uint8_t> unmapped(scan.size(), 1);
  if (!map_cells.empty() && cell_size > 0.0) {
    auto key = [](std::int64_t cx, std::int64_t cy) {
      return (static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
    };
    std::unordered_set<std::uint64_t> occupied;
    occupied.reserve(map_cells.size() * 2);
    for (const Point2& cell : map_cells) {
      occupied.insert(key(std::llround(cell.x / cell_size), std::llround(cell.y / cell_size)));
    }
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (!std::isfinite(scan[i].x) || !std::isfinite(scan[i].y)) continue;
      const std::int64_t cx = std::llround(scan[i].x / cell_size);
      const std::int64_t cy = std::llround(scan[i].y / cell_size);
      for (std::int64_t dy = -1; dy <= 1 && unmapped[i] != 0; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          if (occupied.count(key(cx + dx, cy + dy)) != 0) {
            unmapped[i] = 0;
            break;
          }
        }
      }
    }
  }
  tracker_.update(now, pose, scan, unmapped, config_.obstacle_range);
  statics_ = staticObstacles(scan, tracker_.pointIsMoving(), unmapped, map_cells, cell_size);
}

DodgeCommand PeopleGuard::guard(double linear, double angular, const Pose2D& pose,
                                const CommandCheck& allowed) const {
  // With avoidance off the tracker is never updated: nobody moving, the command as it is.
  return guardAgainst(linear, angular, pose, tracker_.moving(), statics_, follower_,
                      config_.avoidance, allowed);
}

}  // namespace lidar_active_slam::exploration
