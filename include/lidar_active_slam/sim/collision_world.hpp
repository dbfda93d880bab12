#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lidar_active_slam/sim/sim_config.hpp"
#include "lidar_active_slam/sim/types.hpp"
#include "lidar_active_slam/sim/world.hpp"

class btCollisionWorld;
class btCollisionObject;

namespace lidar_active_slam::sim {

/// Bullet's view of a world: the static shapes, the people as kinematic capsules and the robot's
/// body as a box. The robot moves kinematically (ScoutMiniDrive); Bullet answers whether a pose
/// of its body touches anything. The ground (planes) does not count as an obstacle.
class CollisionWorld {
 public:
  CollisionWorld(const World& world, const DriveConfig& body);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Moves the people's capsules (one per route of the world, in its order) to (x, y).
  void setPedestrians(const std::vector<Eigen::Vector2d>& positions);

  /// The name of one thing the body touches at pose, or "" when it is free.
  std::string robotContact(const Pose2& pose) const;

  /// Bullet's closest-hit ray test (the reference the Embree scene is measured against); returns
  /// the distance from `from` or +inf, and the name of what it hit when hit_name is given.
  double rayTest(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                 std::string* hit_name = nullptr) const;

  std::size_t obstacleCount() const { return static_count_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t static_count_ = 0;
};

}  // namespace lidar_active_slam::sim
