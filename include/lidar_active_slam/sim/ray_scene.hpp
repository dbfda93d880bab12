#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "lidar_active_slam/sim/world.hpp"

// Embree's handles, kept out of this header so that users need no Embree include path.
using RTCDevice = struct RTCDeviceTy*;
using RTCScene = struct RTCSceneTy*;
using RTCGeometry = struct RTCGeometryTy*;

namespace lidar_active_slam::sim {

/// An upright person-sized capsule: a segment with a radius (round ends included).
struct Capsule {
  Eigen::Vector3f bottom = Eigen::Vector3f::Zero();  ///< centre of the lower cap
  Eigen::Vector3f top = Eigen::Vector3f::Zero();     ///< centre of the upper cap
  float radius = 0.3F;
};

/// The sensor's view of a world: Embree BVHs over the same shapes as the Bullet world (triangles;
/// spheres as exact sphere points) plus a small dynamic scene of people, rebuilt when they move.
/// Single-threaded, so results never depend on scheduling.
class RayScene {
 public:
  RayScene(const World& world, int cylinder_segments);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Replaces the people (their count may change) and rebuilds the dynamic BVH.
  void setPedestrians(const std::vector<Capsule>& capsules);

  /// Casts count <= 16 rays from one origin along unit directions, as one packet. range[i] is the
  /// hit distance within [near, far] or +inf; cos_incidence[i] is |cos| of the angle to the
  /// surface normal (0 when nothing was hit).
  void castBundle(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, int count,
                  float near, float far, float* range, float* cos_incidence) const;
  /// Casts count rays, each from its own origin, in packets of 16 consecutive rays: callers order
  /// them so that neighbours run side by side (one ring over neighbouring azimuths), which
  /// Embree traverses about twice as fast as a fan over all elevations. Results as castBundle.
  void castRays(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions,
                std::size_t count, float near, float far, float* range, float* cos_incidence) const;

  /// One ray through rtcIntersect1: the reference for castBundle, and the benchmark's baseline.
  float cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float near,
             float far) const;

  std::size_t triangleCount() const { return triangle_count_; }

 private:
  /// One packet of count <= 16 rays; ray i starts at origins[i * origin_stride].
  void castPacket(const Eigen::Vector3f* origins, std::size_t origin_stride,
                  const Eigen::Vector3f* directions, int count, float near, float far, float* range,
                  float* cos_incidence) const;

  RTCDevice device_ = nullptr;
  RTCScene static_scene_ = nullptr;
  RTCScene people_scene_ = nullptr;
  std::size_t triangle_count_ = 0;
  std::size_t people_count_ = 0;
};

}  // namespace lidar_active_slam::sim
