#include "lidar_active_slam/sim/ray_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::sim {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

void throwOnDeviceError(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("Embree: ") + what + " failed with error " +
                             std::to_string(static_cast<int>(error)));
  }
}

void attachTriangles(RTCDevice device, RTCScene scene, const std::vector<Eigen::Vector3f>& vertices,
                     const std::vector<Eigen::Vector3i>& triangles) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertex_buffer = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
  auto* index_buffer = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), triangles.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertex_buffer[3 * i + k] = vertices[i][k];
  }
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) index_buffer[3 * i + k] = static_cast<unsigned>(triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
}

void attachSpheres(RTCDevice device, RTCScene scene, const World& world) {
  const std::size_t count = world.count(ShapeType::kSphere);
  if (count == 0) return;
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* buffer = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), count));
  std::size_t i = 0;
  for (const WorldShape& shape : world.shapes) {
    if (shape.type != ShapeType::kSphere) continue;
    const Eigen::Vector3d centre = shape.pose.translation();
    buffer[4 * i + 0] = static_cast<float>(centre.x());
    buffer[4 * i + 1] = static_cast<float>(centre.y());
    buffer[4 * i + 2] = static_cast<float>(centre.z());
    buffer[4 * i + 3] = static_cast<float>(shape.radius);
    ++i;
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
}

float cosIncidence(float nx, float ny, float nz, const Eigen::Vector3f& direction) {
  const float norm = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (norm <= 0.0F) return 0.0F;
  return std::fabs(nx * direction.x() + ny * direction.y() + nz * direction.z()) / norm;
}

}  // namespace

RayScene::RayScene(const World& world, int cylinder_segments) {
  device_ = rtcNewDevice("threads=1,verbose=0");
  if (device_ == nullptr) throw std::runtime_error("Embree: rtcNewDevice failed");
  static_scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(static_scene_, RTC_BUILD_QUALITY_HIGH);
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  for (const WorldShape& shape : world.shapes) {
    if (shape.type == ShapeType::kSphere) continue;
    const TriangleMesh mesh = triangulate(shape, cylinder_segments);
    const int offset = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (const Eigen::Vector3i& triangle : mesh.triangles) {
      triangles.push_back(triangle + Eigen::Vector3i::Constant(offset));
    }
  }
  for (const Ramp& ramp : world.ramps) {
    const TriangleMesh mesh = triangulate(ramp);
    const int offset = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (const Eigen::Vector3i& triangle : mesh.triangles) {
      triangles.push_back(triangle + Eigen::Vector3i::Constant(offset));
    }
  }
  triangle_count_ = triangles.size();
  if (!triangles.empty()) attachTriangles(device_, static_scene_, vertices, triangles);
  attachSpheres(device_, static_scene_, world);
  rtcCommitScene(static_scene_);
  throwOnDeviceError(device_, "building the static scene");
  people_scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(people_scene_, RTC_SCENE_FLAG_DYNAMIC);
  rtcCommitScene(people_scene_);
}

RayScene::~RayScene() {
  if (people_scene_ != nullptr) rtcReleaseScene(people_scene_);
  if (static_scene_ != nullptr) rtcReleaseScene(static_scene_);
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

void RayScene::setPedestrians(const std::vector<Capsule>& capsules) {
  // Rebuilding a scene of a few capsules costs microseconds; keeping geometry IDs stable is not
  // worth the bookkeeping.
  rtcReleaseScene(people_scene_);
  people_scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(people_scene_, RTC_SCENE_FLAG_DYNAMIC);
  people_count_ = capsules.size();
  if (!capsules.empty()) {
    // A round linear curve segment is a capsule: a cone between two spheres of equal radius.
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    auto* vertex_buffer = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                4 * sizeof(float), 2 * capsules.size()));
    auto* index_buffer = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(unsigned), capsules.size()));
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      const Capsule& c = capsules[i];
      const Eigen::Vector3f ends[2] = {c.bottom, c.top};
      for (int e = 0; e < 2; ++e) {
        float* v = vertex_buffer + 4 * (2 * i + static_cast<std::size_t>(e));
        v[0] = ends[e].x();
        v[1] = ends[e].y();
        v[2] = ends[e].z();
        v[3] = c.radius;
      }
      index_buffer[i] = static_cast<unsigned>(2 * i);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(people_scene_, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(people_scene_);
  throwOnDeviceError(device_, "building the people scene");
}

void RayScene::castPacket(const Eigen::Vector3f* origins, std::size_t origin_stride,
                          const Eigen::Vector3f* directions, int count, float near, float far,
                          float* range, float* cos_incidence) const {
  alignas(64) int valid[16];
  alignas(64) RTCRayHit16 packet;
  for (int i = 0; i < 16; ++i) {
    const int lane = i < count ? i : 0;
    valid[i] = i < count ? -1 : 0;
    const Eigen::Vector3f& o = origins[static_cast<std::size_t>(lane) * origin_stride];
    const Eigen::Vector3f& d = directions[lane];
    packet.ray.org_x[i] = o.x();
    packet.ray.org_y[i] = o.y();
    packet.ray.org_z[i] = o.z();
    packet.ray.dir_x[i] = d.x();
    packet.ray.dir_y[i] = d.y();
    packet.ray.dir_z[i] = d.z();
    packet.ray.tnear[i] = near;
    packet.ray.tfar[i] = far;
    packet.ray.time[i] = 0.0F;
    packet.ray.mask[i] = 0xFFFFFFFFU;
    packet.ray.id[i] = static_cast<unsigned>(i);
    packet.ray.flags[i] = 0;
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, static_scene_, &context, &packet);
  if (people_count_ > 0) {
    // tfar now holds the static hit, so only people in front of it can replace it.
    RTCRayHit16 people = packet;
    rtcIntersect16(valid, people_scene_, &context, &people);
    for (int i = 0; i < count; ++i) {
      if (people.ray.tfar[i] < packet.ray.tfar[i]) {
        packet.ray.tfar[i] = people.ray.tfar[i];
        packet.hit.Ng_x[i] = people.hit.Ng_x[i];
        packet.hit.Ng_y[i] = people.hit.Ng_y[i];
        packet.hit.Ng_z[i] = people.hit.Ng_z[i];
        packet.hit.geomID[i] = people.hit.geomID[i];
      }
    }
  }
  for (int i = 0; i < count; ++i) {
    if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      range[i] = kInfinity;
      cos_incidence[i] = 0.0F;
    } else {
      range[i] = packet.ray.tfar[i];
      cos_incidence[i] =
          cosIncidence(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i], directions[i]);
    }
  }
}

void RayScene::castBundle(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions,
                          int count, float near, float far, float* range,
                          float* cos_incidence) const {
  castPacket(&origin, 0, directions, count, near, far, range, cos_incidence);
}

void RayScene::castRays(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions,
                        std::size_t count, float near, float far, float* range,
                        float* cos_incidence) const {
  for (std::size_t first = 0; first < count; first += 16) {
    const int n = static_cast<int>(std::min<std::size_t>(16, count - first));
    castPacket(origins + first, 1, directions + first, n, near, far, range + first,
               cos_incidence + first);
  }
}

float RayScene::cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float near,
                     float far) const {
  RTCRayHit ray_hit;
  ray_hit.ray.org_x = origin.x();
  ray_hit.ray.org_y = origin.y();
  ray_hit.ray.org_z = origin.z();
  ray_hit.ray.dir_x = direction.x();
  ray_hit.ray.dir_y = direction.y();
  ray_hit.ray.dir_z = direction.z();
  ray_hit.ray.tnear = near;
  ray_hit.ray.tfar = far;
  ray_hit.ray.time = 0.0F;
  ray_hit.ray.mask = 0xFFFFFFFFU;
  ray_hit.ray.id = 0;
  ray_hit.ray.flags = 0;
  ray_hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(static_scene_, &context, &ray_hit);
  bool hit = ray_hit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  if (people_count_ > 0) {
    rtcIntersect1(people_scene_, &context, &ray_hit);
    hit = hit || ray_hit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  return hit ? ray_hit.ray.tfar : kInfinity;
}

}  // namespace lidar_active_slam::sim
