#include "lidar_active_slam/lio/voxel_map.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <utility>

#include <Eigen/Eigenvalues>

namespace lidar_active_slam::lio {

VoxelMap::VoxelMap(double voxel_size, int points_per_voxel)
    : voxel_size_(voxel_size), points_per_voxel_(static_cast<std::size_t>(points_per_voxel)) {}

void VoxelMap::add(const std::vector<Eigen::Vector3d>& world_points) {
  // A point closer than this to one already kept adds nothing to the map.
  const double min_gap_sq = voxel_size_ * voxel_size_ / (4.0 * double(points_per_voxel_));
  for (const Eigen::Vector3d& p : world_points) {
    std::vector<Eigen::Vector3f>& voxel = voxels_[voxelOf(p, voxel_size_)];
    if (voxel.size() >= points_per_voxel_) continue;
    const Eigen::Vector3f q = p.cast<float>();
    bool crowded = false;
    for (const Eigen::Vector3f& v : voxel) {
      if ((v - q).squaredNorm() < min_gap_sq) {
        crowded = true;
        break;
      }
    }
    if (!crowded) voxel.push_back(q);
  }
}

void VoxelMap::removeFar(const Eigen::Vector3d& centre, double radius) {
  const double r_sq = radius * radius;
  for (auto it = voxels_.begin(); it != voxels_.end();) {
    if (it->second.empty() || (it->second.front().cast<double>() - centre).squaredNorm() > r_sq) {
      it = voxels_.erase(it);
    } else {
      ++it;
    }
  }
}

namespace {
// The 27 offsets of a voxel's neighbourhood, the voxel itself first: its points usually fill the
// k best early, so that most of the others are skipped by their distance bound.
const std::array<VoxelKey, 27>& neighbourhood() {
  static const std::array<VoxelKey, 27> offsets = [] {
    std::array<VoxelKey, 27> out;
    std::size_t i = 0;
    out[i++] = VoxelKey(0, 0, 0);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx != 0 || dy != 0 || dz != 0) out[i++] = VoxelKey(dx, dy, dz);
        }
      }
    }
    return out;
  }();
  return offsets;
}

// Squared distance from q to the nearest point of the voxel (a lower bound of its points').
double boxDistanceSq(const Eigen::Vector3d& q, const VoxelKey& key, double size) {
  double sq = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double lo = key(a) * size;
    const double hi = lo + size;
    const double d = q(a) < lo ? lo - q(a) : (q(a) > hi ? q(a) - hi : 0.0);
    sq += d * d;
  }
  return sq;
}
}  // namespace

int VoxelMap::nearest(const Eigen::Vector3d& query, int k, Eigen::Vector3d* points,
                      double* squared_distances) const {
  int count = 0;
  const VoxelKey centre = voxelOf(query, voxel_size_);
  const Eigen::Vector3f q = query.cast<float>();
  for (const VoxelKey& offset : neighbourhood()) {
    const VoxelKey key = centre + offset;
    // No point of a voxel beyond the k-th best so far can enter the list.
    if (count == k && boxDistanceSq(query, key, voxel_size_) >= squared_distances[k - 1]) continue;
    const auto it = voxels_.find(key);
    if (it == voxels_.end()) continue;
    for (const Eigen::Vector3f& v : it->second) {
      const double sq = double((v - q).squaredNorm());
      if (count == k && sq >= squared_distances[k - 1]) continue;
      // Insertion into the sorted list of the best k.
      int pos = count < k ? count++ : k - 1;
      while (pos > 0 && squared_distances[pos - 1] > sq) {
        squared_distances[pos] = squared_distances[pos - 1];
        points[pos] = points[pos - 1];
        --pos;
      }
      squared_distances[pos] = sq;
      points[pos] = v.cast<double>();
    }
  }
  return count;
}

int VoxelMap::nearestNaive(const Eigen::Vector3d& query, int k, Eigen::Vector3d* points,
                           double* squared_distances) const {
  // Every point of the 27 voxels, sorted by distance: the plain twin of nearest().
  std::vector<std::pair<double, Eigen::Vector3d>> all;
  const VoxelKey centre = voxelOf(query, voxel_size_);
  const Eigen::Vector3f q = query.cast<float>();
  for (const VoxelKey& offset : neighbourhood()) {
    const auto it = voxels_.find(centre + offset);
    if (it == voxels_.end()) continue;
    for (const Eigen::Vector3f& v : it->second)
      all.emplace_back(double((v - q).squaredNorm()), v.cast<double>());
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const int count = std::min<int>(k, static_cast<int>(all.size()));
  for (int i = 0; i < count; ++i) {
    squared_distances[i] = all[static_cast<std::size_t>(i)].first;
    points[i] = all[static_cast<std::size_t>(i)].second;
  }
  return count;
}

std::size_t VoxelMap::pointCount() const {
  std::size_t n = 0;
  for (const auto& kv : voxels_) n += kv.second.size();
  return n;
}

std::vector<Eigen::Vector3d> VoxelMap::points() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(pointCount());
  for (const auto& kv : voxels_) {
    for (const Eigen::Vector3f& v : kv.second) out.push_back(v.cast<double>());
  }
  return out;
}

namespace {
void principal(const Eigen::Vector3d* points, int count, Eigen::Vector3d* mean,
               Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>* solver) {
  *mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) *mean += points[i];
  *mean /= count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d d = points[i] - *mean;
    cov += d * d.transpose();
  }
  solver->computeDirect(cov / count);
}
}  // namespace

bool fitPlane(const Eigen::Vector3d* points, int count, double thickness, PlaneFit* fit) {
  if (count < 3) return false;
  Eigen::Vector3d mean;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  principal(points, count, &mean, &solver);
  const Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
  if (!normal.allFinite()) return false;
  const double d = -normal.dot(mean);
  for (int i = 0; i < count; ++i) {
    if (std::abs(normal.dot(points[i]) + d) > thickness) return false;
  }
  // Collinear neighbours do not define a plane.
  if (solver.eigenvalues()(1) < 4.0 * solver.eigenvalues()(0) + 1e-6) return false;
  fit->normal = normal;
  fit->d = d;
  return true;
}

bool fitLine(const Eigen::Vector3d* points, int count, LineFit* fit) {
  if (count < 3) return false;
  Eigen::Vector3d mean;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  principal(points, count, &mean, &solver);
  if (!(solver.eigenvalues()(2) > 3.0 * solver.eigenvalues()(1))) return false;
  fit->anchor = mean;
  fit->direction = solver.eigenvectors().col(2).normalized();
  return fit->direction.allFinite();
}

bool writePcd(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  std::ofstream out(path);
  if (!out) return false;
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
      << "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << points.size() << "\nHEIGHT 1\n"
      << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA ascii\n";
  for (const Eigen::Vector3d& p : points)
    out << float(p.x()) << ' ' << float(p.y()) << ' ' << float(p.z()) << '\n';
  return bool(out);
}

}  // namespace lidar_active_slam::lio
