#include "lidar_active_slam/sim/lidar_ray_caster.hpp"

#include <cmath>

namespace lidar_active_slam::sim {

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

void LidarRayCaster::castFiring(const RayScene& scene, const Eigen::Isometry3f& sensor_in_world,
                                int firing, std::mt19937_64* rng, common::LidarScan* scan) const {
  const Eigen::Vector3f origin = sensor_in_world.translation();
  const Eigen::Matrix3f rotation = sensor_in_world.rotation();
  const auto time = static_cast<float>(firingTime(firing));
  const auto min_range = static_cast<float>(config_.min_range);
  const auto max_range = static_cast<float>(config_.max_range);
  const auto noise = static_cast<float>(config_.range_noise_stddev);
  const Eigen::Vector3f* local = directions_.data() + firing * config_.rings;
  std::normal_distribution<float> normal(0.0F, 1.0F);
  Eigen::Vector3f world[16];
  float range[16];
  float cos_incidence[16];
  for (int first = 0; first < config_.rings; first += 16) {
    const int count = std::min(16, config_.rings - first);
    for (int i = 0; i < count; ++i) world[i] = rotation * local[first + i];
    // Rays start at the sensor: something closer than min_range still blocks the beam (the
    // sensor drops that return rather than seeing past it).
    scene.castBundle(origin, world, count, 0.0F, max_range, range, cos_incidence);
    for (int i = 0; i < count; ++i) {
      if (!std::isfinite(range[i]) || range[i] < min_range) continue;
      const float measured = range[i] + noise * normal(*rng);
      const Eigen::Vector3f p = measured * local[first + i];
      common::LidarPoint point;
      point.x = p.x();
      point.y = p.y();
      point.z = p.z();
      // Lambertian-like return strength: what a consumer can use to tell grazing hits.
      point.intensity = 100.0F * cos_incidence[i];
      point.time = time;
      point.ring = static_cast<std::uint16_t>(first + i);
      scan->points.push_back(point);
    }
  }
}

}  // namespace lidar_active_slam::sim
