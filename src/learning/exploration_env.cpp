#include "lidar_active_slam/learning/exploration_env.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/learning/explorable_region.hpp"

namespace lidar_active_slam::learning {

namespace {

using common::badValue;

double wrapAngle(double angle) { return std::remainder(angle, 2.0 * M_PI); }

/// SplitMix64, to draw the start from a stream independent of the simulator's noise.
std::uint64_t splitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// Lends an image's buffer to a frame for the stack to read (no copy of the 256 x 256 map) and
/// gives it back when the scope ends, also when the push throws.
class BufferLoan {
 public:
  BufferLoan(std::vector<float>* owner, std::vector<float>* borrower)
      : owner_(owner), borrower_(borrower) {
    owner_->swap(*borrower_);
  }
  ~BufferLoan() { owner_->swap(*borrower_); }
  BufferLoan(const BufferLoan&) = delete;
  BufferLoan& operator=(const BufferLoan&) = delete;

 private:
  std::vector<float>* owner_;
  std::vector<float>* borrower_;
};

const ExplorationEnvConfig& validated(const ExplorationEnvConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("exploration env: " + why);
  return config;
}

const nn::ModelCard& validated(const nn::ModelCard& card) {
  const std::string why = card.validate();
  if (!why.empty()) throw std::invalid_argument("exploration env: model card: " + why);
  if (card.linear_actions.empty() || card.angular_actions.empty()) {
    throw std::invalid_argument("exploration env: model card '" + card.name +
                                "' has an empty action table");
  }
  return card;
}

/// The paper's 256 x 256 local map at 0.4 m when the card's map input divides it (the stack
/// averages it down), otherwise the card's size over the same 102.4 m.
mapping::OccupancyMapperConfig mapperFor(const ExplorationEnvConfig& config,
                                         const nn::ModelCard& card) {
  mapping::OccupancyMapperConfig mapper = config.mapper;
  const int wanted = card.map_input.height;
  if (wanted <= 0 || card.map_input.width != wanted) {
    throw std::invalid_argument("exploration env: the card's map input must be square, not " +
                                std::to_string(card.map_input.height) + " x " +
                                std::to_string(card.map_input.width));
  }
  if (mapper.local_map.size % wanted != 0) {
    mapper.local_map.resolution *= static_cast<double>(mapper.local_map.size) / wanted;
    mapper.local_map.size = wanted;
  }
  const std::string why = mapper.finalise();
  if (!why.empty()) throw std::invalid_argument("exploration env: mapper: " + why);
  return mapper;
}

encoding::DepthImageConfig encoderFor(const ExplorationEnvConfig& config,
                                      const nn::ModelCard& card) {
  encoding::DepthImageConfig depth;
  depth.height = card.depth_input.height;
  depth.width = card.depth_input.width;
  depth.fov_up = config.sim.lidar.highest_elevation;
  depth.fov_down = config.sim.lidar.lowest_elevation;
  depth.min_range = config.sim.lidar.min_range;
  depth.max_range = config.sim.lidar.max_range;
  depth.no_return_value = config.sim.lidar.max_range;
  return depth;
}

}  // namespace

std::string RewardConfig::validate() const {
  if (!std::isfinite(finish_reward)) return badValue("finish_reward", finish_reward, "finite");
  if (!std::isfinite(collision_reward)) {
    return badValue("collision_reward", collision_reward, "must be finite");
  }
  if (!(finish_ratio > 0.0 && finish_ratio <= 1.0)) {
    return badValue("finish_ratio", finish_ratio, "must be in (0, 1]");
  }
  if (!std::isfinite(lambda1) || lambda1 < 0.0) return badValue("lambda1", lambda1, "must be >= 0");
  if (!std::isfinite(lambda2) || lambda2 < 0.0) return badValue("lambda2", lambda2, "must be >= 0");
  if (!std::isfinite(lambda3)) return badValue("lambda3", lambda3, "must be finite");
  return "";
}

sim::SimConfig ExplorationEnvConfig::trainingSimConfig() {
  sim::SimConfig config;
  config.lidar.firings_per_revolution = 256;
  return config;
}

mapping::OccupancyMapperConfig ExplorationEnvConfig::defaultMapperConfig() {
  mapping::OccupancyMapperConfig config;
  config.octomap.enabled = false;
  return config;
}

std::string ExplorationEnvConfig::validate() const {
  std::string why = sim.validate();
  if (!why.empty()) return "sim: " + why;
  mapping::OccupancyMapperConfig copy = mapper;
  why = copy.finalise();
  if (!why.empty()) return "mapper: " + why;
  why = reward.validate();
  if (!why.empty()) return "reward: " + why;
  why = ground_truth.validate();
  if (!why.empty()) return "ground_truth: " + why;
  if (max_steps < 1) return badValue("max_steps", max_steps, "must be >= 1");
  if (start_attempts < 1) return badValue("start_attempts", start_attempts, "must be >= 1");
  why = action_mask.validate();
  if (!why.empty()) return "action_mask: " + why;
  if (!std::isfinite(start_clearance) || start_clearance < 0.0 || start_clearance > 10.0) {
    return badValue("start_clearance", start_clearance, "must be in [0, 10] m");
  }
  return "";
}

const char* toString(EpisodeEnd end) {
  switch (end) {
    case EpisodeEnd::kRunning:
      return "running";
    case EpisodeEnd::kCollision:
      return "collision";
    case EpisodeEnd::kFinished:
      return "finished";
    case EpisodeEnd::kStepLimit:
      return "step limit";
  }
  return "?";
}

double controlReward(const RewardConfig& config, double linear, double angular) {
  return linear * std::cos(config.lambda3 * linear * angular);
}

double episodeReward(const RewardConfig& config, bool collision, double explored_ratio,
                     double reward_map, double reward_control) {
  if (collision) return config.collision_reward;
  if (explored_ratio > config.finish_ratio) return config.finish_reward;
  return config.lambda1 * reward_map + config.lambda2 * reward_control;
}

ExplorationEnv::ExplorationEnv(const ExplorationEnvConfig& config, const nn::ModelCard& card)
    : config_(validated(config)),
      card_(validated(card)),
      sim_(config.sim),
      mapper_(std::make_unique<mapping::OccupancyMapper>(mapperFor(config, card))),
      encoder_(encoderFor(config, card)),
      observations_(card),
      masker_(config.action_mask, card.linear_actions, card.angular_actions),
      remember_returns_(config.remember_returns.value_or(card.action_mask)) {
  masker_.relaxWhenTrapped(card.anti_stall);
  if (card.guided()) guide_ = std::make_unique<exploration::FrontierGuide>(config.guide);
}

std::vector<std::uint8_t> ExplorationEnv::actionMask() {
  if (!remember_returns_) {
    if (info_.step != 0 || !world_) {
      throw std::logic_error(
          "exploration env: actionMask() without remembered returns: set "
          "ExplorationEnvConfig::remember_returns (or action_mask: true in the card), or ask "
          "right after reset");
    }
    // Right after a reset the memory holds only the reset's scan: remember it, and from now on.
    remember_returns_ = true;
    rememberReturns();
  }
  // The latest scan's returns are among the remembered ones (observe()), in the world frame.
  const sim::Pose2& pose = info_.pose;
  masker_.setObstacles(mapper_->grid(), pose.x, pose.y, pose.yaw, {});
  return masker_.allowed(std::abs(info_.linear_velocity));
}

void ExplorationEnv::rememberReturns() {
  // The de-skewed scan is in the world frame at the period's end, z above the ground.
  const exploration::SafetyFilterConfig& filter = config_.action_mask.filter;
  mask_points_.clear();
  for (const common::LidarPoint& p : deskewed_world_) {
    const double height = double{p.z} + filter.base_link_height;
    if (!std::isfinite(height) || !std::isfinite(p.x) || !std::isfinite(p.y) ||
        height < filter.min_obstacle_height || height > filter.max_obstacle_height) {
      continue;
    }
    mask_points_.push_back(p.x);
    mask_points_.push_back(p.y);
  }
  masker_.rememberReturns(mask_points_);
}

void ExplorationEnv::prepareWorld(const std::shared_ptr<const sim::World>& world,
                                  const sim::Pose2& anchor) {
  if (!world) throw std::invalid_argument("exploration env: reset without a world");
  if (world == world_ && ground_truth_ && ground_truth_->reachableAt(anchor.x, anchor.y)) return;
  sim::GroundTruthMapConfig truth = config_.ground_truth;
  // On the grid's lattice, so that the explorable region is a per-cell mask of the grid.
  truth.resolution = mapper_->grid().resolution();
  auto map =
      std::make_shared<sim::GroundTruthMap>(sim::computeGroundTruthMap(*world, anchor, truth));
  region_ = explorableRegion(*map, truth.resolution);
  ground_truth_ = std::move(map);
  reachable_cells_.clear();
  for (std::size_t i = 0; i < ground_truth_->reachable.size(); ++i) {
    if (ground_truth_->reachable[i] != 0) reachable_cells_.push_back(static_cast<std::uint32_t>(i));
  }
  world_ = world;
}

void ExplorationEnv::reset(std::shared_ptr<const sim::World> world, std::uint64_t seed) {
  if (!world) throw std::invalid_argument("exploration env: reset without a world");
  const sim::Pose2 anchor = world->start ? *world->start : sim::Pose2{};
  prepareWorld(world, anchor);
  std::mt19937_64 rng(splitMix(seed ^ 0xA5A5A5A5ULL));
  const sim::GroundTruthMap& truth = *ground_truth_;
  const int clear = static_cast<int>(std::ceil(config_.start_clearance / truth.resolution));
  std::string last_error = "no cell is reachable from the world's start";
  for (int attempt = 0; attempt < config_.start_attempts && !reachable_cells_.empty(); ++attempt) {
    std::uniform_int_distribution<std::size_t> pick(0, reachable_cells_.size() - 1);
    std::uniform_real_distribution<double> heading(-M_PI, M_PI);
    const std::uint32_t cell = reachable_cells_[pick(rng)];
    const double yaw = heading(rng);
    const int c = static_cast<int>(cell % static_cast<std::uint32_t>(truth.width));
    const int r = static_cast<int>(cell / static_cast<std::uint32_t>(truth.width));
    bool free = true;
    for (int dr = -clear; dr <= clear && free; ++dr) {
      for (int dc = -clear; dc <= clear && free; ++dc) {
        if ((dr * dr + dc * dc) > clear * clear) continue;
        const int rr = r + dr;
        const int cc = c + dc;
        if (rr < 0 || cc < 0 || rr >= truth.height || cc >= truth.width) continue;
        free = truth.occupancy[static_cast<std::size_t>(rr) * truth.width + cc] == 0;
      }
    }
    if (!free) {
      last_error = "every start tried was within start_clearance of an obstacle";
      continue;
    }
    const sim::Pose2 start{truth.origin_x + (c + 0.5) * truth.resolution,
                           truth.origin_y + (r + 0.5) * truth.resolution, yaw};
    try {
      sim_.reset(world, start, seed);
    } catch (const std::invalid_argument& error) {
      last_error = error.what();
      continue;
    }
    startEpisode();
    return;
  }
  throw std::invalid_argument("exploration env: no free start in " +
                              std::to_string(config_.start_attempts) + " tries (" + last_error +
                              ")");
}

void ExplorationEnv::reset(std::shared_ptr<const sim::World> world, const sim::Pose2& start,
                           std::uint64_t seed) {
  if (!world) throw std::invalid_argument("exploration env: reset without a world");
  sim_.reset(world, start, seed);  // throws for an overlapping or non-finite start
  prepareWorld(world, world->start && world != world_ ? *world->start : start);
  if (!ground_truth_->reachableAt(start.x, start.y)) prepareWorld(world, start);
  startEpisode();
}

void ExplorationEnv::startEpisode() {
  mapper_->reset();
  mapper_->grid().setExplorableRegion(region_);
  observations_.clear();
  masker_.forgetReturns();
  if (guide_) guide_->reset();
  info_ = StepInfo{};
  end_ = EpisodeEnd::kRunning;
  // The robot looks around once, standing, before its first decision: the first observation.
  common::LidarScan scan = runPeriod(sim::Twist2{});
  observe(scan);
  const mapping::ExplorationStats stats = mapper_->exploration();
  unknown_area_ = stats.unknown_area;
  info_.explored_ratio = stats.explored_ratio;
  info_.explored_area = stats.explored_area;
  info_.explorable_area = stats.explorable_area;
  info_.entropy = stats.unknown_area;
  info_.path_length = 0.0;
  info_.collision = false;
  info_.collided_with.clear();
  info_.time = 0.0;
  info_.pose = sim_.pose();
  episode_start_time_ = sim_.time();
}

common::LidarScan ExplorationEnv::runPeriod(const sim::Twist2& command) {
  sim_.setCommand(command);
  tick_poses_.clear();
  tick_poses_.push_back({sim_.time(), sim_.pose()});
  common::LidarScan scan;
  bool collision = false;
  std::string collided_with;
  while (true) {
    sim::TickResult tick = sim_.tick();
    tick_poses_.push_back({tick.time, sim_.pose()});
    if (tick.collision && !collision) {
      collision = true;
      collided_with = tick.collided_with;
    }
    if (tick.scan) {
      scan = std::move(*tick.scan);
      break;
    }
  }
  double driven = 0.0;
  for (std::size_t i = 1; i < tick_poses_.size(); ++i) {
    driven += std::hypot(tick_poses_[i].pose.x - tick_poses_[i - 1].pose.x,
                         tick_poses_[i].pose.y - tick_poses_[i - 1].pose.y);
  }
  info_.path_length += driven;
  info_.collision = collision;
  info_.collided_with = collided_with;
  return scan;
}

sim::Pose2 ExplorationEnv::poseAt(double time) const {
  const PoseSample& first = tick_poses_.front();
  const PoseSample& last = tick_poses_.back();
  if (time <= first.time) return first.pose;
  if (time >= last.time) return last.pose;
  const double dt = (last.time - first.time) / static_cast<double>(tick_poses_.size() - 1);
  auto i = static_cast<std::size_t>((time - first.time) / dt);
  if (i + 1 >= tick_poses_.size()) i = tick_poses_.size() - 2;
  const PoseSample& a = tick_poses_[i];
  const PoseSample& b = tick_poses_[i + 1];
  const double f = (time - a.time) / (b.time - a.time);
  return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
          a.pose.yaw + f * wrapAngle(b.pose.yaw - a.pose.yaw)};
}

void ExplorationEnv::observe(const common::LidarScan& scan) {
  // De-skew: each return goes through the pose at its own instant (interpolated between the
  // physics ticks) into the world, then into the sensor frame of the scan's end, where the robot
  // decides.
  const Eigen::Vector3d mount = config_.sim.lidar.mount_xyz;
  const sim::Pose2 end = tick_poses_.back().pose;
  const double ce = std::cos(end.yaw);
  const double se = std::sin(end.yaw);
  const double sensor_x = end.x + ce * mount.x() - se * mount.y();
  const double sensor_y = end.y + se * mount.x() + ce * mount.y();
  const double sensor_z = mount.z();
  deskewed_world_.resize(scan.points.size());
  deskewed_sensor_.stamp = scan.stamp;
  deskewed_sensor_.frame_id = scan.frame_id;
  deskewed_sensor_.has_ring = scan.has_ring;
  deskewed_sensor_.has_time = scan.has_time;
  deskewed_sensor_.points.resize(scan.points.size());
  // The returns of one firing share its time: the pose is interpolated once per firing.
  float last_time = std::numeric_limits<float>::quiet_NaN();
  sim::Pose2 pose;
  double c = 1.0;
  double s = 0.0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const common::LidarPoint& p = scan.points[i];
    if (!(p.time == last_time)) {
      last_time = p.time;
      pose = poseAt(scan.stamp + static_cast<double>(p.time));
      c = std::cos(pose.yaw);
      s = std::sin(pose.yaw);
    }
    const double bx = mount.x() + p.x;
    const double by = mount.y() + p.y;
    const double wx = pose.x + c * bx - s * by;
    const double wy = pose.y + s * bx + c * by;
    const double wz = mount.z() + p.z;
    common::LidarPoint& w = deskewed_world_[i];
    w = p;
    w.x = static_cast<float>(wx);
    w.y = static_cast<float>(wy);
    w.z = static_cast<float>(wz);
    const double dx = wx - sensor_x;
    const double dy = wy - sensor_y;
    common::LidarPoint& q = deskewed_sensor_.points[i];
    q = p;
    q.x = static_cast<float>(ce * dx + se * dy);
    q.y = static_cast<float>(-se * dx + ce * dy);
    q.z = static_cast<float>(wz - sensor_z);
  }
  const mapping::RobotPose robot{end.x, end.y, 0.0, end.yaw};
  mapper_->insertScan(deskewed_world_, sensor_x, sensor_y, sensor_z, robot);

  // The guide plans on the updated map before either input is made (a guided card only).
  if (guide_) {
    guide_->update(sim_.time(), exploration::Pose2D{end.x, end.y, end.yaw}, mapper_->grid(),
                   nullptr,
                   exploration::scanObstacles(deskewed_sensor_.points, mount.x(), mount.y(),
                                              mount.z(), config_.guide));
  }
  encoder_.encode(deskewed_sensor_, &depth_image_);
  if (guide_ && card_.depth_input.guide == "frontier_bearing") {
    guide_->drawBearing(exploration::Pose2D{sensor_x, sensor_y, end.yaw},
                        static_cast<float>(-card_.depth_input.normalisation.divide_by),
                        depth_image_.width, depth_image_.range.data());
  }
  depth_frame_.height = depth_image_.height;
  depth_frame_.width = depth_image_.width;
  {
    const BufferLoan loan(&depth_image_.range, &depth_frame_.values);
    observations_.depth.push(depth_frame_);
  }

  mapper_->localMap(robot, &local_map_);
  if (guide_ && card_.map_input.guide == "frontier_path") {
    guide_->draw(exploration::Pose2D{end.x, end.y, end.yaw},
                 local_map_.size / card_.map_input.height, &local_map_);
  }
  map_frame_.height = local_map_.size;
  map_frame_.width = local_map_.size;
  {
    const BufferLoan loan(&local_map_.cells, &map_frame_.values);
    observations_.map.push(map_frame_);
  }
  if (remember_returns_) rememberReturns();
}

EnvStep ExplorationEnv::step(int linear_index, int angular_index) {
  if (linear_index < 0 || linear_index >= static_cast<int>(card_.linear_actions.size())) {
    throw std::out_of_range("exploration env: linear action " + std::to_string(linear_index) +
                            " outside [0, " + std::to_string(card_.linear_actions.size()) + ")");
  }
  if (angular_index < 0 || angular_index >= static_cast<int>(card_.angular_actions.size())) {
    throw std::out_of_range("exploration env: angular action " + std::to_string(angular_index) +
                            " outside [0, " + std::to_string(card_.angular_actions.size()) + ")");
  }
  if (end_ != EpisodeEnd::kRunning) {
    throw std::logic_error(std::string("exploration env: step after the episode ended (") +
                           toString(end_) + "); reset first");
  }
  const double v = card_.linear_actions[static_cast<std::size_t>(linear_index)];
  const double w = card_.angular_actions[static_cast<std::size_t>(angular_index)];
  const common::LidarScan scan = runPeriod(sim::Twist2{v, w});
  observe(scan);
  const mapping::ExplorationStats stats = mapper_->exploration();

  EnvStep result;
  StepInfo& info = info_;
  ++info.step;
  info.time = sim_.time() - episode_start_time_;
  info.explored_ratio = stats.explored_ratio;
  info.explored_area = stats.explored_area;
  info.explorable_area = stats.explorable_area;
  info.entropy = stats.unknown_area;
  info.commanded_linear = v;
  info.commanded_angular = w;
  info.linear_velocity = sim_.twist().linear;
  info.angular_velocity = sim_.twist().angular;
  info.reward_map = unknown_area_ - stats.unknown_area;  // eq. 13, m^2
  info.reward_control = controlReward(config_.reward, v, w);
  info.pose = sim_.pose();
  unknown_area_ = stats.unknown_area;

  result.reward = episodeReward(config_.reward, info.collision, info.explored_ratio,
                                info.reward_map, info.reward_control);
  if (info.collision) {
    end_ = EpisodeEnd::kCollision;
  } else if (info.explored_ratio > config_.reward.finish_ratio) {
    end_ = EpisodeEnd::kFinished;
  } else if (info.step >= config_.max_steps) {
    end_ = EpisodeEnd::kStepLimit;
  }
  result.end = end_;
  result.done = end_ != EpisodeEnd::kRunning;
  result.info = info;
  return result;
}

}  // namespace lidar_active_slam::learning
