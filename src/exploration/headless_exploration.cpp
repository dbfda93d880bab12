#include "lidar_active_slam/exploration/headless_exploration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>

namespace lidar_active_slam::exploration {

namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  return values[mid];
}

}  // namespace

HeadlessExploration::HeadlessExploration(const sim::SimConfig& sim,
                                         const mapping::OccupancyMapperConfig& mapper,
                                         const std::optional<lio::LioConfig>& lio)
    : sim_config_(sim), mapper_config_(mapper), sim_(sim) {
  const std::string why = mapper_config_.finalise();
  if (!why.empty()) throw std::invalid_argument(why);
  if (lio) lio_ = std::make_unique<lio::LioEstimator>(*lio);  // throws for a bad config
}

void HeadlessExploration::reset(std::shared_ptr<const sim::World> world, const sim::Pose2& start,
                                std::uint64_t seed, double explorable_area) {
  sim_.reset(world, start, seed);
  sim::GroundTruthMapConfig truth_config;
  truth_config.sensor_range = sim_config_.lidar.max_range;
  truth_ = sim::computeGroundTruthMap(*world, start, truth_config);
  mapper_ = std::make_unique<mapping::OccupancyMapper>(mapper_config_);
  // Explorable m^2 of each mapper cell, from the finer truth cells inside it.
  const double r = mapper_config_.grid.resolution;
  weight_x0_ = static_cast<std::int32_t>(std::floor(truth_.origin_x / r));
  weight_y0_ = static_cast<std::int32_t>(std::floor(truth_.origin_y / r));
  weight_w_ =
      static_cast<int>(std::ceil((truth_.origin_x + truth_.width * truth_.resolution) / r)) -
      weight_x0_ + 1;
  weight_h_ =
      static_cast<int>(std::ceil((truth_.origin_y + truth_.height * truth_.resolution) / r)) -
      weight_y0_ + 1;
  weight_.assign(static_cast<std::size_t>(weight_w_) * weight_h_, 0.0F);
  const bool given = explorable_area > 0.0;
  const auto cell_area = static_cast<float>(truth_.resolution * truth_.resolution);
  for (int y = 0; y < truth_.height; ++y) {
    for (int x = 0; x < truth_.width; ++x) {
      const std::int8_t e = truth_.explorable[static_cast<std::size_t>(y) * truth_.width + x];
      if (!given && e != 0) continue;
      const double wx = truth_.origin_x + (x + 0.5) * truth_.resolution;
      const double wy = truth_.origin_y + (y + 0.5) * truth_.resolution;
      const auto cx = static_cast<std::int32_t>(std::floor(wx / r)) - weight_x0_;
      const auto cy = static_cast<std::int32_t>(std::floor(wy / r)) - weight_y0_;
      if (cx < 0 || cy < 0 || cx >= weight_w_ || cy >= weight_h_) continue;
      weight_[static_cast<std::size_t>(cy) * weight_w_ + cx] += cell_area;
    }
  }
  explorable_area_ = given ? explorable_area : truth_.explorableArea();
  mapper_->setExplorableArea(explorable_area_);
  previous_pose_ = start;
  start_ = start;
  if (lio_) lio_->reset();
  localised_ = lio_ == nullptr;
  pose_error_ = 0.0;
  pose_error_max_ = 0.0;
  lio_tracked_ = 0;
  last_ = ExplorationStep{};
  last_.pose = start;
  last_.estimate = start;
}

const ExplorationStep& HeadlessExploration::step(const sim::Twist2& command) {
  // The LIO initialises at rest: no motion until it has a pose.
  sim::StepResult result = sim_.step(localised_ ? command : sim::Twist2{});
  sim::Pose2 mapped = result.pose;
  bool insert = true;
  if (lio_) {
    for (const sim::ImuSample& s : result.imu) {
      lio_->addImu(lio::ImuSample{s.stamp, s.specific_force, s.angular_velocity});
    }
    const lio::ScanResult r = lio_->processScan(result.scan);
    if (r.status == lio::ScanStatus::kTracked || r.status == lio::ScanStatus::kRecovered) {
      // The odom frame starts at the start pose, yaw 0 (base_link at the origin).
      const Eigen::Vector3d t = r.base_pose.translation();
      const Eigen::Matrix3d R = r.base_pose.rotation();
      const double c = std::cos(start_.yaw);
      const double sn = std::sin(start_.yaw);
      mapped = sim::Pose2{start_.x + c * t.x() - sn * t.y(), start_.y + sn * t.x() + c * t.y(),
                          wrap(start_.yaw + std::atan2(R(1, 0), R(0, 0)))};
      localised_ = true;
      ++lio_tracked_;
    } else {
      // Not placed (initialising, or refused): the scan is not mapped, the pose stays.
      mapped = previous_pose_;
      insert = false;
    }
    pose_error_ = std::hypot(mapped.x - result.pose.x, mapped.y - result.pose.y);
    pose_error_max_ = std::max(pose_error_max_, pose_error_);
  }
  const sim::LidarConfig& lidar = sim_config_.lidar;
  const double period = 1.0 / lidar.rate;
  // Each point in the world frame at the pose of its firing time (a straight interpolation of
  // the revolution's start and end poses, in eight steps).
  constexpr int kSlices = 8;
  double cs[kSlices + 1];
  double sn[kSlices + 1];
  double tx[kSlices + 1];
  double ty[kSlices + 1];
  const double dyaw = wrap(mapped.yaw - previous_pose_.yaw);
  for (int i = 0; i <= kSlices; ++i) {
    const double a = static_cast<double>(i) / kSlices;
    const double yaw = previous_pose_.yaw + a * dyaw;
    cs[i] = std::cos(yaw);
    sn[i] = std::sin(yaw);
    tx[i] = previous_pose_.x + a * (mapped.x - previous_pose_.x);
    ty[i] = previous_pose_.y + a * (mapped.y - previous_pose_.y);
  }
  const auto& mount = lidar.mount_xyz;
  world_points_.resize(result.scan.points.size());
  const double r = mapper_config_.grid.resolution;
  const double max_range2 =
      mapper_config_.projection.max_range * mapper_config_.projection.max_range;
  CellRect changed;
  const int mid = kSlices / 2;
  const double sx = tx[mid] + cs[mid] * mount.x() - sn[mid] * mount.y();
  const double sy = ty[mid] + sn[mid] * mount.x() + cs[mid] * mount.y();
  changed.include(static_cast<std::int32_t>(std::floor(sx / r)),
                  static_cast<std::int32_t>(std::floor(sy / r)));
  // The changed rectangle is kept in metres and turned into cells once (a floor and a rectangle
  // update per point cost a tenth of a step); the same loop no longer rounds with lround.
  const double slices_per_second = kSlices / period;
  const auto mx = static_cast<float>(mount.x());
  const auto my = static_cast<float>(mount.y());
  const auto mz = static_cast<float>(mount.z());
  float lo_x = static_cast<float>(sx);
  float lo_y = static_cast<float>(sy);
  float hi_x = lo_x;
  float hi_y = lo_y;
  const auto range2 = static_cast<float>(max_range2);
  const std::size_t n = result.scan.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const common::LidarPoint& p = result.scan.points[i];
    const int k =
        std::clamp(static_cast<int>(p.time * slices_per_second + 0.5), 0, kSlices);  // time >= 0
    const double bx = p.x + mx;
    const double by = p.y + my;
    common::LidarPoint& q = world_points_[i];
    q = p;
    q.x = static_cast<float>(tx[k] + cs[k] * bx - sn[k] * by);
    q.y = static_cast<float>(ty[k] + sn[k] * bx + cs[k] * by);
    q.z = p.z + mz;
    if (p.x * p.x + p.y * p.y + p.z * p.z <= range2) {
      lo_x = std::min(lo_x, q.x);
      hi_x = std::max(hi_x, q.x);
      lo_y = std::min(lo_y, q.y);
      hi_y = std::max(hi_y, q.y);
    }
  }
  changed.include(static_cast<std::int32_t>(std::floor(lo_x / r)),
                  static_cast<std::int32_t>(std::floor(lo_y / r)));
  changed.include(static_cast<std::int32_t>(std::floor(hi_x / r)),
                  static_cast<std::int32_t>(std::floor(hi_y / r)));
  mapping::RobotPose robot;
  robot.x = mapped.x;
  robot.y = mapped.y;
  robot.yaw = mapped.yaw;
  if (insert) {
    mapper_->insertScan(world_points_, sx, sy, mount.z(), robot);
  } else {
    changed = CellRect{};
  }
  previous_pose_ = mapped;
  last_.time = result.time;
  last_.pose = result.pose;
  last_.estimate = mapped;
  last_.twist = result.twist;
  scan_ = std::move(result.scan);
  last_.scan = &scan_;
  last_.changed = changed.grown(1);
  last_.collision = result.collision;
  last_.collided_with = result.collided_with;
  return last_;
}

double HeadlessExploration::exploredArea() const {
  if (!mapper_) return 0.0;
  constexpr int kSize = mapping::OccupancyGrid2D::kTileSize;
  const mapping::OccupancyGrid2D& grid = mapper_->grid();
  double area = 0.0;
  grid.forEachTile([&](const mapping::OccupancyGrid2D::Tile& tile) {
    const std::int32_t x0 = tile.tile_x * kSize - weight_x0_;
    const std::int32_t y0 = tile.tile_y * kSize - weight_y0_;
    if (x0 + kSize <= 0 || y0 + kSize <= 0 || x0 >= weight_w_ || y0 >= weight_h_) return;
    for (int y = std::max(0, -y0); y < kSize && y0 + y < weight_h_; ++y) {
      const float* weights = weight_.data() + static_cast<std::size_t>(y0 + y) * weight_w_ + x0;
      const float* cells = tile.log_odds.data() + static_cast<std::size_t>(y) * kSize;
      for (int x = std::max(0, -x0); x < kSize && x0 + x < weight_w_; ++x) {
        if (weights[x] > 0.0F && grid.stateOf(cells[x]) != mapping::CellState::kUnknown) {
          area += weights[x];
        }
      }
    }
  });
  return area;
}

FrontierAgent::FrontierAgent(const FrontierExplorerConfig& config)
    : config_(config),
      explorer_(config),
      debug_(std::getenv("LAS_EXPLORER_DEBUG") != nullptr),
      track_debug_(std::getenv("LAS_TRACK_DEBUG") != nullptr) {}

void FrontierAgent::reset(const HeadlessExploration& env) {
  explorer_.reset();
  grid_ = std::make_unique<PlanningGrid>(env.mapper().grid().resolution(), config_.costmap);
}

sim::Twist2 FrontierAgent::decide(const HeadlessExploration& env, const ExplorationStep& step) {
  grid_->refresh(env.mapper().grid(), step.changed);
  const auto& mount = env.simConfig().lidar.mount_xyz;
  const std::vector<Point2> obstacles =
      scanObstacles(step.scan->points, mount.x(), mount.y(), mount.z(), config_);
  const ExplorerDecision d = explorer_.decide(
      step.time, Pose2D{step.estimate.x, step.estimate.y, step.estimate.yaw}, *grid_, obstacles);
  if ((debug_ || log_ != nullptr) && (!d.note.empty() || d.state != last_state_)) {
    for (std::FILE* out : {debug_ ? stderr : nullptr, log_}) {
      if (out == nullptr) continue;
      std::fprintf(out, "[%7.1f] (%.1f, %.1f) %s %s plan %.2f ms\n", step.time, step.estimate.x,
                   step.estimate.y, toString(d.state), d.note.c_str(), d.plan_ms);
    }
  }
  if (track_debug_) {
    std::fprintf(stderr, "[%7.2f] (%.2f, %.2f, %.2f) %s cmd %.2f %.2f%s |", step.time,
                 step.estimate.x, step.estimate.y, step.estimate.yaw, toString(d.state), d.linear,
                 d.angular, d.dodged ? " dodged" : "");
    for (const Eigen::Vector2d& p : env.sim().pedestrians().positions()) {
      std::fprintf(stderr, " person (%.2f, %.2f)", p.x(), p.y());
    }
    std::fprintf(stderr, " |");
    const std::vector<MovingObstacle> moving = explorer_.tracker().moving();
    for (const MovingObstacle& t : explorer_.tracker().tracks()) {
      const bool is_moving = std::any_of(moving.begin(), moving.end(),
                                         [&](const MovingObstacle& m) { return m.id == t.id; });
      std::fprintf(
          stderr, " #%d (%.2f, %.2f) v (%.2f, %.2f) hits %d ext %.2f unm %.2f fg %d seen %.2f%s",
          t.id, t.position.x, t.position.y, t.velocity.x, t.velocity.y, t.hits, t.extent,
          t.unmapped_fraction, t.foreground ? 1 : 0, t.last_seen, is_moving ? " MOVING" : "");
    }
    std::fprintf(stderr, " | moving %zu\n", explorer_.tracker().moving().size());
  }
  last_state_ = d.state;
  return sim::Twist2{d.linear, d.angular};
}

EpisodeResult runEpisode(HeadlessExploration* env, ExplorationAgent* agent,
                         const EpisodeOptions& options, RunRecord* record) {
  const auto wall_start = std::chrono::steady_clock::now();
  EpisodeResult out;
  out.start = env->sim().pose();
  out.explorable_area = env->explorableArea();
  agent->reset(*env);
  std::vector<double> decision_ms;
  const ExplorationStep* step = &env->step(sim::Twist2{});
  double next_sample = 0.0;
  double next_progress = 0.0;
  int steps = 0;
  const auto sample = [&](double time) {
    ExplorationSample s;
    s.time = time;
    s.explored_area = env->exploredArea();
    s.explorable_area = out.explorable_area;
    s.explored_ratio =
        out.explorable_area > 0.0 ? std::min(1.0, s.explored_area / out.explorable_area) : 0.0;
    s.map_entropy = env->mapper().exploration().entropy;
    record->addSample(s);
    out.explored_area = s.explored_area;
    out.rho = s.explored_ratio;
  };
  while (true) {
    record->addPose(step->time, step->pose.x, step->pose.y);
    if (step->collision) {
      record->addCollision(step->time, step->collided_with);
      out.hit = step->collided_with;
      out.ended = "collision";
      break;
    }
    if (options.progress && step->time >= next_progress) {
      options.progress(step->time, out.rho);
      next_progress += options.progress_period;
    }
    if (++steps % 5 == 0 || step->time >= next_sample) {
      sample(step->time);
      if (step->time >= next_sample) next_sample += options.sample_period;
      if (out.rho >= options.success_ratio) {
        out.success = true;
        out.ended = "success";
        break;
      }
    }
    if (step->time >= options.time_limit) {
      out.ended = "time limit";
      break;
    }
    if (options.stop_when_finished && env->localised() && agent->finished()) {
      out.ended = "done";
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    // Without a pose yet (the LIO initialising at rest) the planner is not asked: it would see
    // an empty map and give up.
    const sim::Twist2 command = env->localised() ? agent->decide(*env, *step) : sim::Twist2{};
    decision_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    step = &env->step(command);
  }
  sample(step->time);
  if (out.ended == "collision") out.success = false;
  const RunSummary summary = record->summary();
  out.time = step->time;
  out.trajectory_length = summary.trajectory_length;
  out.collisions = summary.collisions;
  out.decision_ms_median = median(decision_ms);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  out.lio = env->usesLio();
  out.pose_error_final = env->poseError();
  out.pose_error_max = env->poseErrorMax();
  return out;
}

sim::Pose2 randomStart(const sim::GroundTruthMap& truth, double clearance, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int reach = static_cast<int>(std::ceil(clearance / truth.resolution));
  const int border = reach + static_cast<int>(std::ceil(1.5 / truth.resolution));
  if (truth.width <= 2 * border || truth.height <= 2 * border) {
    throw std::invalid_argument("the world is too small for a random start");
  }
  std::uniform_int_distribution<int> xs(border, truth.width - 1 - border);
  std::uniform_int_distribution<int> ys(border, truth.height - 1 - border);
  std::uniform_real_distribution<double> yaws(-3.14159265358979, 3.14159265358979);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const int x = xs(rng);
    const int y = ys(rng);
    bool clear = true;
    for (int dy = -reach; dy <= reach && clear; ++dy) {
      for (int dx = -reach; dx <= reach && clear; ++dx) {
        if (dx * dx + dy * dy > reach * reach) continue;
        clear = truth.occupancy[static_cast<std::size_t>(y + dy) * truth.width + x + dx] == 0;
      }
    }
    if (!clear) continue;
    return sim::Pose2{truth.origin_x + (x + 0.5) * truth.resolution,
                      truth.origin_y + (y + 0.5) * truth.resolution, yaws(rng)};
  }
  throw std::invalid_argument("no collision-free start found");
}

}  // namespace lidar_active_slam::exploration
