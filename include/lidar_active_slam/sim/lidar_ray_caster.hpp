#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/sim/normal_sampler.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"
#include "lidar_active_slam/sim/sim_config.hpp"

namespace lidar_active_slam::sim {

/// A spinning multi-beam LiDAR. Firing k of a revolution happens k / (rate * firings) seconds after
/// the scan starts, at azimuth -2 pi k / firings (clockwise seen from above, as a Velodyne turns),
/// and casts one ray per ring from wherever the sensor is at that instant, so a scan taken while
/// moving carries the motion distortion of the real sensor.
class LidarRayCaster {
 public:
  explicit LidarRayCaster(const LidarConfig& config);

  int firings() const { return config_.firings_per_revolution; }
  double period() const { return 1.0 / config_.rate; }
  /// Seconds from the scan start to firing k.
  double firingTime(int firing) const { return firing * period() / firings(); }
  double elevation(int ring) const;
  /// Where beam (firing, ring) meets the robot's body (infinity when it does not or occlusion is
  /// off).
  float bodyRange(int firing, int ring) const;

  /// Casts firings first_firing .. first_firing + count - 1, firing k from sensors[k], and
  /// appends their returns to scan in firing order, in the sensor frame of each firing's instant,
  /// with ring, time since the scan start and Gaussian range noise from rng (ZigguratNormal: one
  /// draw of rng a return, mostly). The rays are traced ring by ring across the firings (see
  /// RayScene::castRays); the returns do not depend on how a revolution is cut into calls, up to
  /// Embree's float rounding.
  void castFirings(const RayScene& scene, const Eigen::Isometry3f* sensors, int first_firing,
                   int count, std::mt19937_64* rng, common::LidarScan* scan);
  /// A scan header (frame, flags) with room for a full revolution.
  common::LidarScan emptyScan(double stamp) const;

 private:
  LidarConfig config_;
  std::vector<Eigen::Vector3f> directions_;  ///< [firing * rings + ring], sensor frame
  /// Range at which each beam leaves the sensor through the robot's own body (infinity: it does
  /// not meet the body), when config.body_occlusion.
  std::vector<float> body_range_;
  ZigguratNormal normal_;
  // castFirings' workspace, ring-major.
  std::vector<Eigen::Vector3f> origins_;
  std::vector<Eigen::Vector3f> world_;
  std::vector<float> range_;
  std::vector<float> cos_incidence_;
};

}  // namespace lidar_active_slam::sim
