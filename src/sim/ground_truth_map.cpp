#include "lidar_active_slam/sim/ground_truth_map.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/common/map_server_io.hpp"
#include "lidar_active_slam/sim/grid_visibility.hpp"

namespace lidar_active_slam::sim {

std::string GroundTruthMapConfig::validate() const {
  if (!(resolution > 0.005 && resolution <= 5.0))
    return common::badValue("resolution", resolution, "must be in (0.005, 5] m");
  if (!(band_high > band_low))
    return common::badValue("band_high", band_high, "must be above band_low");
  if (!(margin >= 0.0)) return common::badValue("margin", margin, "must be >= 0");
  if (!(robot_radius >= 0.0)) return common::badValue("robot_radius", robot_radius, "must be >= 0");
  if (!(sensor_range > 0.0)) return common::badValue("sensor_range", sensor_range, "must be > 0");
  if (!(viewpoint_spacing > 0.0))
    return common::badValue("viewpoint_spacing", viewpoint_spacing, "must be > 0");
  if (visibility_rays < 8)
    return common::badValue("visibility_rays", visibility_rays, "must be >= 8");
  if (gap_fill < 0) return common::badValue("gap_fill", gap_fill, "must be >= 0");
  return "";
}

namespace {

using Point2 = Eigen::Vector2d;

/// The part of segment a-b with band_low <= z <= band_high, appended to out as 2D points.
void clipSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double low, double high,
                 std::vector<Point2>* out) {
  double t0 = 0.0;
  double t1 = 1.0;
  const double dz = b.z() - a.z();
  if (std::fabs(dz) < 1e-12) {
    if (a.z() < low || a.z() > high) return;
  } else {
    double ta = (low - a.z()) / dz;
    double tb = (high - a.z()) / dz;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return;
  }
  out->push_back((a + t0 * (b - a)).head<2>());
  out->push_back((a + t1 * (b - a)).head<2>());
}

/// Andrew's monotone chain; returns the hull counter-clockwise.
std::vector<Point2> convexHull(std::vector<Point2> points) {
  std::sort(points.begin(), points.end(), [](const Point2& p, const Point2& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  if (points.size() < 3) return points;
  std::vector<Point2> hull(2 * points.size());
  std::size_t k = 0;
  const auto cross = [](const Point2& o, const Point2& a, const Point2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  for (const Point2& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

double segmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

class Rasteriser {
 public:
  explicit Rasteriser(GroundTruthMap* map) : map_(map) {}

  /// Marks every cell whose centre lies inside the convex polygon or within half a cell of it,
  /// so that walls thinner than a cell still block.
  void fill(const std::vector<Point2>& polygon) {
    if (polygon.empty()) return;
    const double res = map_->resolution;
    Point2 low = polygon.front();
    Point2 high = polygon.front();
    for (const Point2& p : polygon) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    const int c0 =
        std::max(0, static_cast<int>(std::floor((low.x() - map_->origin_x) / res - 0.5)));
    const int r0 =
        std::max(0, static_cast<int>(std::floor((low.y() - map_->origin_y) / res - 0.5)));
    const int c1 = std::min(map_->width - 1,
                            static_cast<int>(std::floor((high.x() - map_->origin_x) / res + 0.5)));
    const int r1 = std::min(map_->height - 1,
                            static_cast<int>(std::floor((high.y() - map_->origin_y) / res + 0.5)));
    const std::size_t n = polygon.size();
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        const Point2 centre(map_->origin_x + (c + 0.5) * res, map_->origin_y + (r + 0.5) * res);
        bool inside = n >= 3;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < n; ++i) {
          const Point2& a = polygon[i];
          const Point2& b = polygon[(i + 1) % n];
          const Point2 ab = b - a;
          if (ab.x() * (centre.y() - a.y()) - ab.y() * (centre.x() - a.x()) < 0) inside = false;
          nearest = std::min(nearest, segmentDistance(centre, a, b));
        }
        if (inside || nearest <= 0.5 * res) {
          map_->occupancy[static_cast<std::size_t>(r) * map_->width + c] = 100;
        }
      }
    }
  }

 private:
  GroundTruthMap* map_;
};

}  // namespace

std::int8_t GroundTruthMap::occupancyAt(double x, double y) const {
  const int c = static_cast<int>(std::floor((x - origin_x) / resolution));
  const int r = static_cast<int>(std::floor((y - origin_y) / resolution));
  if (c < 0 || r < 0 || c >= width || r >= height) return -1;
  return occupancy[static_cast<std::size_t>(r) * width + c];
}

std::int8_t GroundTruthMap::explorableAt(double x, double y) const {
  const int c = static_cast<int>(std::floor((x - origin_x) / resolution));
  const int r = static_cast<int>(std::floor((y - origin_y) / resolution));
  if (c < 0 || r < 0 || c >= width || r >= height) return -1;
  return explorable[static_cast<std::size_t>(r) * width + c];
}

bool GroundTruthMap::reachableAt(double x, double y) const {
  const int c = static_cast<int>(std::floor((x - origin_x) / resolution));
  const int r = static_cast<int>(std::floor((y - origin_y) / resolution));
  if (c < 0 || r < 0 || c >= width || r >= height) return false;
  return reachable[static_cast<std::size_t>(r) * width + c] != 0;
}

GroundTruthMap computeGroundTruthMap(const World& world, const Pose2& start,
                                     const GroundTruthMapConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("ground truth map: " + why);
  std::vector<TriangleMesh> meshes;
  Eigen::Vector2d low(start.x, start.y);
  Eigen::Vector2d high = low;
  for (const WorldShape& shape : world.shapes) {
    if (shape.type == ShapeType::kPlane) continue;
    meshes.push_back(triangulate(shape, config.cylinder_segments));
    for (const Eigen::Vector3f& v : meshes.back().vertices) {
      low = low.cwiseMin(v.head<2>().cast<double>());
      high = high.cwiseMax(v.head<2>().cast<double>());
    }
  }
  GroundTruthMap map;
  map.resolution = config.resolution;
  map.origin_x = std::floor((low.x() - config.margin) / config.resolution) * config.resolution;
  map.origin_y = std::floor((low.y() - config.margin) / config.resolution) * config.resolution;
  map.width =
      static_cast<int>(std::ceil((high.x() + config.margin - map.origin_x) / config.resolution));
  map.height =
      static_cast<int>(std::ceil((high.y() + config.margin - map.origin_y) / config.resolution));
  const std::size_t cells = static_cast<std::size_t>(map.width) * map.height;
  map.occupancy.assign(cells, 0);
  Rasteriser rasteriser(&map);
  std::size_t index = 0;
  for (const WorldShape& shape : world.shapes) {
    if (shape.type == ShapeType::kPlane) continue;
    const TriangleMesh& mesh = meshes[index++];
    const auto vertex = [&mesh](int i) {
      return mesh.vertices[static_cast<std::size_t>(i)].cast<double>().eval();
    };
    std::vector<Point2> slice;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      if (shape.type == ShapeType::kMesh) slice.clear();
      for (int e = 0; e < 3; ++e) {
        clipSegment(vertex(t[e]), vertex(t[(e + 1) % 3]), config.band_low, config.band_high,
                    &slice);
      }
      // A mesh need not be convex: its slice is the union of its triangles' slices.
      if (shape.type == ShapeType::kMesh) rasteriser.fill(convexHull(slice));
    }
    if (shape.type != ShapeType::kMesh) rasteriser.fill(convexHull(slice));
  }

  // Reachable: 4-connected from the start around obstacles grown by the robot's radius.
  const int grow = static_cast<int>(std::ceil(config.robot_radius / config.resolution));
  std::vector<std::uint8_t> blocked(cells, 0);
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      if (map.occupancy[static_cast<std::size_t>(r) * map.width + c] == 0) continue;
      for (int dr = -grow; dr <= grow; ++dr) {
        for (int dc = -grow; dc <= grow; ++dc) {
          const int rr = r + dr;
          const int cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= map.height || cc >= map.width) continue;
          if ((dr * dr + dc * dc) * config.resolution * config.resolution >
              config.robot_radius * config.robot_radius + 1e-12) {
            continue;
          }
          blocked[static_cast<std::size_t>(rr) * map.width + cc] = 1;
        }
      }
    }
  }
  std::vector<int> distance(cells, -1);
  std::deque<std::size_t> queue;
  const int start_c = static_cast<int>(std::floor((start.x - map.origin_x) / config.resolution));
  const int start_r = static_cast<int>(std::floor((start.y - map.origin_y) / config.resolution));
  std::vector<std::uint8_t> reached(cells, 0);
  if (start_c >= 0 && start_r >= 0 && start_c < map.width && start_r < map.height) {
    const std::size_t s = static_cast<std::size_t>(start_r) * map.width + start_c;
    if (!blocked[s]) {
      reached[s] = 1;
      queue.push_back(s);
    }
  }
  const auto neighbours = [&map](std::size_t i, auto&& visit) {
    const int r = static_cast<int>(i / map.width);
    const int c = static_cast<int>(i % map.width);
    if (c > 0) visit(i - 1);
    if (c + 1 < map.width) visit(i + 1);
    if (r > 0) visit(i - map.width);
    if (r + 1 < map.height) visit(i + map.width);
  };
  std::vector<std::size_t> reachable;
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    reachable.push_back(i);
    neighbours(i, [&](std::size_t j) {
      if (!reached[j] && !blocked[j]) {
        reached[j] = 1;
        queue.push_back(j);
      }
    });
  }
  // Explorable: free cells in line of sight, within sensor range, of viewpoints spread over the
  // reachable cells (every viewpoint_spacing metres); the gaps between rays are closed by growing
  // the seen cells by gap_fill cells through free space, never through walls.
  std::vector<std::uint8_t> seen(cells, 0);
  const int spacing =
      std::max(1, static_cast<int>(std::lround(config.viewpoint_spacing / config.resolution)));
  const double range_cells = config.sensor_range / config.resolution;
  for (std::size_t i : reachable) {
    seen[i] = 1;
    const int r = static_cast<int>(i / map.width);
    const int c = static_cast<int>(i % map.width);
    if (r % spacing != 0 || c % spacing != 0) continue;
    markVisibleCells(map.occupancy, map.width, map.height, c + 0.5, r + 0.5, range_cells,
                     config.visibility_rays, &seen);
  }
  for (std::size_t i = 0; i < cells; ++i) {
    if (seen[i] && map.occupancy[i] == 0) {
      distance[i] = 0;
      queue.push_back(i);
    }
  }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    if (distance[i] >= config.gap_fill) continue;
    neighbours(i, [&](std::size_t j) {
      if (distance[j] < 0 && map.occupancy[j] == 0) {
        distance[j] = distance[i] + 1;
        queue.push_back(j);
      }
    });
  }
  map.reachable = std::move(reached);
  map.explorable.assign(cells, -1);
  for (std::size_t i = 0; i < cells; ++i) {
    if (map.occupancy[i] != 0) {
      map.explorable[i] = 100;
    } else if (distance[i] >= 0) {
      map.explorable[i] = 0;
      ++map.explorable_cells;
    }
  }
  return map;
}

void writeGroundTruthMaps(const GroundTruthMap& map, const std::string& stem) {
  // A stem in a folder that does not exist yet (a launch file's /tmp/<test>/world) gets it.
  const std::filesystem::path folder = std::filesystem::path(stem).parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder);
  for (const auto& [cells, suffix] : {std::pair{&map.occupancy, "_occupancy.yaml"},
                                      std::pair{&map.explorable, "_explorable.yaml"}}) {
    common::saveMapServer(common::mapServerMapOf(*cells, map.width, map.height, map.resolution,
                                                 map.origin_x, map.origin_y),
                          stem + suffix);
  }
}

}  // namespace lidar_active_slam::sim
