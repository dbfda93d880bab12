#include "lidar_active_slam/sim/world.hpp"

#include <algorithm>
#include <cmath>

namespace lidar_active_slam::sim {

std::size_t World::count(ShapeType type) const {
  return static_cast<std::size_t>(std::count_if(
      shapes.begin(), shapes.end(), [type](const WorldShape& s) { return s.type == type; }));
}

void World::addBox(const std::string& box_name, double x, double y, double yaw, double size_x,
                   double size_y, double size_z, double bottom) {
  WorldShape shape;
  shape.name = box_name;
  shape.type = ShapeType::kBox;
  shape.pose = Eigen::Translation3d(x, y, bottom + 0.5 * size_z) *
               Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  shape.size = Eigen::Vector3d(size_x, size_y, size_z);
  shapes.push_back(std::move(shape));
}

void World::addCylinder(const std::string& cylinder_name, double x, double y, double radius,
                        double height, double bottom) {
  WorldShape shape;
  shape.name = cylinder_name;
  shape.type = ShapeType::kCylinder;
  shape.pose = Eigen::Translation3d(x, y, bottom + 0.5 * height) * Eigen::Isometry3d::Identity();
  shape.radius = radius;
  shape.length = height;
  shapes.push_back(std::move(shape));
}

double Ramp::heightAt(double px, double py) const {
  const double r = std::hypot(px - x, py - y);
  if (r >= plateau_radius + run) return 0.0;
  if (r <= plateau_radius) return height;
  const double u = (plateau_radius + run - r) / run;  // 0 at the foot, 1 at the plateau
  return height * u * u * u * (u * (6.0 * u - 15.0) + 10.0);
}

double World::groundHeight(double px, double py) const {
  double h = 0.0;
  for (const Ramp& ramp : ramps) {
    if (std::fabs(px - ramp.x) < ramp.outerRadius() &&
        std::fabs(py - ramp.y) < ramp.outerRadius()) {
      h = std::max(h, ramp.heightAt(px, py));
    }
  }
  return h;
}

void World::addGroundPlane() {
  WorldShape shape;
  shape.name = "ground_plane";
  shape.type = ShapeType::kPlane;
  shapes.push_back(std::move(shape));
}

namespace {

void addQuad(TriangleMesh* mesh, int a, int b, int c, int d) {
  mesh->triangles.emplace_back(a, b, c);
  mesh->triangles.emplace_back(a, c, d);
}

TriangleMesh boxMesh(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3f h = (0.5 * size).cast<float>();
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                               (i & 4) ? h.z() : -h.z());
  }
  // Outward-facing quads (counter-clockwise seen from outside).
  addQuad(&mesh, 0, 2, 3, 1);  // -z
  addQuad(&mesh, 4, 5, 7, 6);  // +z
  addQuad(&mesh, 0, 1, 5, 4);  // -y
  addQuad(&mesh, 2, 6, 7, 3);  // +y
  addQuad(&mesh, 0, 4, 6, 2);  // -x
  addQuad(&mesh, 1, 3, 7, 5);  // +x
  return mesh;
}

TriangleMesh cylinderMesh(double radius, double length, int segments) {
  TriangleMesh mesh;
  const float half = static_cast<float>(0.5 * length);
  for (int i = 0; i < segments; ++i) {
    const double angle = 2.0 * M_PI * i / segments;
    const auto cx = static_cast<float>(radius * std::cos(angle));
    const auto cy = static_cast<float>(radius * std::sin(angle));
    mesh.vertices.emplace_back(cx, cy, -half);
    mesh.vertices.emplace_back(cx, cy, half);
  }
  const int bottom_centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0F, 0.0F, -half);
  mesh.vertices.emplace_back(0.0F, 0.0F, half);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    addQuad(&mesh, 2 * i, 2 * j, 2 * j + 1, 2 * i + 1);
    mesh.triangles.emplace_back(bottom_centre, 2 * j, 2 * i);
    mesh.triangles.emplace_back(bottom_centre + 1, 2 * i + 1, 2 * j + 1);
  }
  return mesh;
}

TriangleMesh sphereMesh(double radius, int segments) {
  TriangleMesh mesh;
  const int stacks = std::max(2, segments / 2);
  for (int s = 0; s <= stacks; ++s) {
    const double polar = M_PI * s / stacks;
    for (int i = 0; i < segments; ++i) {
      const double angle = 2.0 * M_PI * i / segments;
      mesh.vertices.emplace_back(static_cast<float>(radius * std::sin(polar) * std::cos(angle)),
                                 static_cast<float>(radius * std::sin(polar) * std::sin(angle)),
                                 static_cast<float>(radius * std::cos(polar)));
    }
  }
  for (int s = 0; s < stacks; ++s) {
    for (int i = 0; i < segments; ++i) {
      const int j = (i + 1) % segments;
      addQuad(&mesh, s * segments + i, (s + 1) * segments + i, (s + 1) * segments + j,
              s * segments + j);
    }
  }
  return mesh;
}

TriangleMesh planeMesh(const Eigen::Vector3d& normal, double extent) {
  TriangleMesh mesh;
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  for (int i = 0; i < 4; ++i) {
    const double a = (i == 1 || i == 2) ? extent : -extent;
    const double b = (i >= 2) ? extent : -extent;
    mesh.vertices.push_back((a * u + b * v).cast<float>());
  }
  addQuad(&mesh, 0, 1, 2, 3);
  return mesh;
}

}  // namespace

TriangleMesh triangulate(const WorldShape& shape, int segments, double plane_extent) {
  TriangleMesh local;
  switch (shape.type) {
    case ShapeType::kBox:
      local = boxMesh(shape.size);
      break;
    case ShapeType::kCylinder:
      local = cylinderMesh(shape.radius, shape.length, segments);
      break;
    case ShapeType::kSphere:
      local = sphereMesh(shape.radius, segments);
      break;
    case ShapeType::kPlane:
      local = planeMesh(shape.normal, plane_extent);
      break;
    case ShapeType::kMesh:
      if (shape.mesh) local = *shape.mesh;
      break;
  }
  const Eigen::Isometry3f pose = shape.pose.cast<float>();
  for (Eigen::Vector3f& vertex : local.vertices) vertex = pose * vertex;
  return local;
}

TriangleMesh triangulate(const Ramp& ramp, int segments, double ring_step) {
  TriangleMesh mesh;
  const int rings = std::max(1, static_cast<int>(std::ceil(ramp.run / ring_step)));
  // Vertex 0: the plateau's centre; then ring k (k = 0 the plateau's edge, k = rings the foot).
  mesh.vertices.emplace_back(static_cast<float>(ramp.x), static_cast<float>(ramp.y),
                             static_cast<float>(ramp.height));
  for (int k = 0; k <= rings; ++k) {
    const double r = ramp.plateau_radius + ramp.run * k / rings;
    for (int j = 0; j < segments; ++j) {
      const double a = 2.0 * M_PI * j / segments;
      const double px = ramp.x + r * std::cos(a);
      const double py = ramp.y + r * std::sin(a);
      mesh.vertices.emplace_back(static_cast<float>(px), static_cast<float>(py),
                                 static_cast<float>(ramp.heightAt(px, py)));
    }
  }
  const auto at = [segments](int k, int j) { return 1 + k * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) mesh.triangles.emplace_back(0, at(0, j), at(0, j + 1));
  for (int k = 0; k < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      addQuad(&mesh, at(k, j), at(k + 1, j), at(k + 1, j + 1), at(k, j + 1));
    }
  }
  return mesh;
}

}  // namespace lidar_active_slam::sim
