#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lidar_active_slam/sim/ray_scene.hpp"
#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// Reads people from a YAML file beside a world:
///   pedestrians:
///     - {name: p1, speed: 0.7, radius: 0.3, height: 1.7, waypoints: [[0, 0], [4, 0], [4, 3]]}
/// Throws std::invalid_argument naming the file and the bad entry.
std::vector<PedestrianRoute> loadPedestrianRoutes(const std::string& path);

/// Kinematic people walking their closed waypoint loops at constant speed.
class Pedestrians {
 public:
  explicit Pedestrians(std::vector<PedestrianRoute> routes);

  /// Everyone back to their first waypoint.
  void reset();
  /// Walks everyone dt seconds further along their loop.
  void advance(double dt);

  std::size_t size() const { return routes_.size(); }
  const std::vector<Eigen::Vector2d>& positions() const { return positions_; }
  /// Distance walked by person i since reset (m).
  double walked(std::size_t i) const { return walked_[i]; }
  /// Their bodies as capsules standing on z = 0, for the ray scene.
  std::vector<Capsule> capsules() const;

 private:
  Eigen::Vector2d positionAt(std::size_t i, double distance) const;

  std::vector<PedestrianRoute> routes_;
  std::vector<double> loop_length_;
  std::vector<double> walked_;
  std::vector<Eigen::Vector2d> positions_;
};

}  // namespace lidar_active_slam::sim
