#include "lidar_active_slam/sim/lidar_ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lidar_active_slam::sim {

namespace {

/// Entry distance of the ray from the origin along unit direction d into the box [lo, hi] (slab
/// method), infinity when it misses. The origin is outside the box.
float rayBoxEntry(const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double enter = 0.0, leave = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (lo[k] > 0.0 || hi[k] < 0.0) return std::numeric_limits<float>::infinity();
      continue;
    }
    double t0 = lo[k] / d[k], t1 = hi[k] / d[k];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
  }
  return enter <= leave && enter > 0.0 ? static_cast<float>(enter)
                                       : std::numeric_limits<float>::infinity();
}

}  // namespace

LidarRayCaster::LidarRayCaster(const LidarConfig& config) : config_(config) {
  directions_.reserve(static_cast<std::size_t>(config.firings_per_revolution * config.rings));
  for (int firing = 0; firing < config.firings_per_revolution; ++firing) {
    const double azimuth = -2.0 * M_PI * firing / config.firings_per_revolution;
    for (int ring = 0; ring < config.rings; ++ring) {
      const double e = elevation(ring);
      directions_.emplace_back(static_cast<float>(std::cos(e) * std::cos(azimuth)),
                               static_cast<float>(std::cos(e) * std::sin(azimuth)),
                               static_cast<float>(std::sin(e)));
    }
  }
  if (config.body_occlusion) {
    // The body is rigid with the sensor: each beam's distance to it is fixed.
    const Eigen::Vector3d lo = config.body_min - config.mount_xyz;
    const Eigen::Vector3d hi = config.body_max - config.mount_xyz;
    body_range_.reserve(directions_.size());
    for (const Eigen::Vector3f& d : directions_) {
      body_range_.push_back(rayBoxEntry(d.cast<double>().normalized(), lo, hi));
    }
  }
}

float LidarRayCaster::bodyRange(int firing, int ring) const {
  if (body_range_.empty()) return std::numeric_limits<float>::infinity();
  return body_range_[static_cast<std::size_t>(firing * config_.rings + ring)];
}

double LidarRayCaster::elevation(int ring) const {
  if (config_.rings <= 1) return config_.lowest_elevation;
  return config_.lowest_elevation +
         ring * (config_.highest_elevation - config_.lowest_elevation) / (config_.rings - 1);
}

common::LidarScan LidarRayCaster::emptyScan(double stamp) const {
  common::LidarScan scan;
  scan.stamp = stamp;
  scan.frame_id = "velodyne";
  scan.has_ring = true;
  scan.has_time = true;
  scan.points.reserve(static_cast<std::size_t>(config_.rings * config_.firings_per_revolution));
  return scan;
}

void LidarRayCaster::castFirings(const RayScene& scene, const Eigen::Isometry3f* sensors,
                                 int first_firing, int count, std::mt19937_64* rng,
                                 common::LidarScan* scan) {
  if (count <= 0) return;
  const int rings = config_.rings;
  const auto rays = static_cast<std::size_t>(count) * static_cast<std::size_t>(rings);
  origins_.resize(rays);
  world_.resize(rays);
  range_.resize(rays);
  cos_incidence_.resize(rays);
  // Ring-major: ray (ring, k) at ring * count + k, so that a packet holds one ring over
  // neighbouring azimuths (a single firing's fan spans 30 deg and was half as fast to trace).
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3f origin = sensors[k].translation();
    const Eigen::Matrix3f rotation = sensors[k].rotation();
    const Eigen::Vector3f* local =
        directions_.data() + static_cast<std::size_t>(first_firing + k) * rings;
    for (int ring = 0; ring < rings; ++ring) {
      const std::size_t i = static_cast<std::size_t>(ring) * count + k;
      origins_[i] = origin;
      world_[i] = rotation * local[ring];
    }
  }
  // Rays start at the sensor: something closer than min_range still blocks the beam (the
  // sensor drops that return rather than seeing past it).
  scene.castRays(origins_.data(), world_.data(), rays, 0.0F, static_cast<float>(config_.max_range),
                 range_.data(), cos_incidence_.data());
  const auto min_range = static_cast<float>(config_.min_range);
  const auto noise = static_cast<float>(config_.range_noise_stddev);
  // Returns in firing order, ring by ring, so that the noise stream is drawn as it always was.
  for (int k = 0; k < count; ++k) {
    const int firing = first_firing + k;
    const auto time = static_cast<float>(firingTime(firing));
    const Eigen::Vector3f* local = directions_.data() + static_cast<std::size_t>(firing) * rings;
    const float* body = body_range_.empty()
                            ? nullptr
                            : body_range_.data() + static_cast<std::size_t>(firing) * rings;
    for (int ring = 0; ring < rings; ++ring) {
      const std::size_t i = static_cast<std::size_t>(ring) * count + k;
      float range = range_[i];
      float cos_incidence = cos_incidence_[i];
      // The beam meets the robot's own body first: that is what it returns, if anything.
      if (body != nullptr && (body[ring] < range || !std::isfinite(range)) &&
          std::isfinite(body[ring])) {
        range = body[ring];
        cos_incidence = 1.0F;
      }
      if (!std::isfinite(range) || range < min_range) continue;
      const float measured = range + noise * static_cast<float>(normal_(*rng));
      const Eigen::Vector3f p = measured * local[ring];
      common::LidarPoint point;
      point.x = p.x();
      point.y = p.y();
      point.z = p.z();
      // Lambertian-like return strength: what a consumer can use to tell grazing hits.
      point.intensity = 100.0F * cos_incidence;
      point.time = time;
      point.ring = static_cast<std::uint16_t>(ring);
      scan->points.push_back(point);
    }
  }
}

}  // namespace lidar_active_slam::sim
