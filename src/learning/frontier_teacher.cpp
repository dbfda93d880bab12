#include "lidar_active_slam/learning/frontier_teacher.hpp"

#include <cmath>
#include <stdexcept>

namespace lidar_active_slam::learning {

int nearestAction(const std::vector<double>& table, double value) {
  if (table.empty()) throw std::invalid_argument("nearestAction: empty action table");
  int best = 0;
  for (int i = 1; i < static_cast<int>(table.size()); ++i) {
    if (std::fabs(table[static_cast<std::size_t>(i)] - value) <
        std::fabs(table[static_cast<std::size_t>(best)] - value)) {
      best = i;
    }
  }
  return best;
}

FrontierTeacher::FrontierTeacher(const exploration::FrontierExplorerConfig& config)
    : config_(config), explorer_(config) {}

void FrontierTeacher::reset(const ExplorationEnv& env) {
  explorer_.reset();
  grid_ = std::make_unique<exploration::PlanningGrid>(env.mapper().grid().resolution(),
                                                      config_.costmap);
}

std::pair<int, int> FrontierTeacher::act(ExplorationEnv& env) {
  if (const exploration::ExplorerDecision* guided = env.guideDecision()) {
    // The card's guide already decided on this observation (the path in the map input is its
    // plan): the same explorer, run once.
    return adopt(env, *guided, true);
  }
  if (!grid_) reset(env);
  grid_->refreshAll(env.mapper().grid());
  // The de-skewed scan is in the world frame; the explorer wants the sensor frame.
  const sim::Pose2& pose = env.info().pose;
  const auto& mount = env.config().sim.lidar.mount_xyz;
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  sensor_points_.clear();
  for (const common::LidarPoint& p : env.deskewedScan()) {
    const double dx = p.x - pose.x;
    const double dy = p.y - pose.y;
    common::LidarPoint q = p;
    q.x = static_cast<float>(c * dx + s * dy - mount.x());
    q.y = static_cast<float>(-s * dx + c * dy - mount.y());
    q.z = static_cast<float>(p.z - mount.z());
    sensor_points_.push_back(q);
  }
  const std::vector<exploration::Point2> obstacles =
      exploration::scanObstacles(sensor_points_, mount.x(), mount.y(), mount.z(), config_);
  return adopt(env,
               explorer_.decide(env.info().time, exploration::Pose2D{pose.x, pose.y, pose.yaw},
                                *grid_, obstacles),
               false);
}

std::pair<int, int> FrontierTeacher::adopt(const ExplorationEnv& env,
                                           const exploration::ExplorerDecision& d, bool guided) {
  linear_ = d.linear;
  angular_ = d.angular;
  // With the path in the input a turn on the spot towards it is a function of what the agent
  // sees, so it is advice too; without it, it is not (see lastActIsAdvice()).
  advice_ = d.state == exploration::ExplorerState::kFollowing &&
            (d.linear > 0.0 || (guided && d.angular != 0.0));
  return {nearestAction(env.card().linear_actions, d.linear),
          nearestAction(env.card().angular_actions, d.angular)};
}

}  // namespace lidar_active_slam::learning
