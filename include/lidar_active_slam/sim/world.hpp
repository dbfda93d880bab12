#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/sim/types.hpp"

namespace lidar_active_slam::sim {

enum class ShapeType { kBox, kCylinder, kSphere, kPlane, kMesh };

/// Triangles in a shape's own frame (metres, scale applied).
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

/// One static collision shape with its pose in the world frame.
struct WorldShape {
  std::string name;  ///< model::link::collision, or the generator's name
  ShapeType type = ShapeType::kBox;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< centre; cylinder axis = local z
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< box edge lengths
  double radius = 0.0;                                     ///< cylinder, sphere
  double length = 0.0;                                     ///< cylinder
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();       ///< plane, in the shape frame
  std::shared_ptr<const TriangleMesh> mesh;                ///< mesh
};

/// A person walking a closed loop of waypoints at a constant speed.
struct PedestrianRoute {
  std::string name;
  std::vector<Eigen::Vector2d>
      waypoints;        ///< world frame, visited in order, then back to the first
  double speed = 0.7;   ///< m/s, the paper's dynamic test
  double radius = 0.3;  ///< m
  double height = 1.7;  ///< m
};

/// A gentle round hill the robot drives over: a plateau of `plateau_radius` at `height` above the
/// z = 0 ground, falling to the ground over `run` metres with a smootherstep profile (C2, so the
/// chassis' accelerations stay bounded). Seen by the LiDAR, not an obstacle: not in the collision
/// world and not in the ground-truth occupancy.
struct Ramp {
  double x = 0.0;
  double y = 0.0;
  double plateau_radius = 2.0;  ///< m
  double run = 5.0;             ///< m, horizontal length of the slope
  double height = 0.3;          ///< m
  double outerRadius() const { return plateau_radius + run; }
  /// Height above z = 0 at (px, py); 0 outside.
  double heightAt(double px, double py) const;
};

/// The static geometry of a place, what a loader could not use, and its people.
struct World {
  std::string name;
  std::vector<WorldShape> shapes;
  std::vector<std::string> skipped;  ///< "name: why" for every item a loader left out
  std::vector<PedestrianRoute> pedestrians;
  std::optional<Pose2> start;  ///< a free pose the generator or loader knows of
  std::vector<Ramp> ramps;     ///< terrain the robot drives over (procedural worlds)

  /// The ground's height at (x, y): the highest ramp there, else 0.
  double groundHeight(double x, double y) const;

  std::size_t count(ShapeType type) const;
  bool hasPlane() const { return count(ShapeType::kPlane) > 0; }
  /// An upright box whose bottom face is at z = 0 unless bottom says otherwise.
  void addBox(const std::string& name, double x, double y, double yaw, double size_x, double size_y,
              double size_z, double bottom = 0.0);
  /// An upright cylinder standing on z = bottom.
  void addCylinder(const std::string& name, double x, double y, double radius, double height,
                   double bottom = 0.0);
  /// The z = 0 ground.
  void addGroundPlane();
};

/// The shape's surface as world-frame triangles: exact for boxes and meshes, a prism of
/// `segments` facets for a cylinder, a geodesic-like UV sphere for a sphere, a square of
/// half-size plane_extent for a plane.
TriangleMesh triangulate(const WorldShape& shape, int segments, double plane_extent = 1000.0);
/// A ramp's surface as world-frame triangles: rings every `ring_step` m of radius, `segments`
/// facets around (within a millimetre of Ramp::heightAt for the defaults).
TriangleMesh triangulate(const Ramp& ramp, int segments = 96, double ring_step = 0.25);

}  // namespace lidar_active_slam::sim
