#include "lidar_active_slam/learning/baseline_agents.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "lidar_active_slam/policy/beta_consistency.hpp"

namespace lidar_active_slam::learning {

std::pair<int, int> RandomAgent::act(ExplorationEnv& env) {
  std::uniform_int_distribution<int> linear(0,
                                            static_cast<int>(env.card().linear_actions.size()) - 1);
  std::uniform_int_distribution<int> angular(
      0, static_cast<int>(env.card().angular_actions.size()) - 1);
  const int a1 = linear(rng_);
  return {a1, angular(rng_)};
}

std::pair<int, int> ReactiveAgent::act(ExplorationEnv& env) {
  const encoding::DepthImage& image = env.depthImage();
  const int w = image.width;
  // Rows 0 .. h/2 look at or above the horizon (row 0 is the highest beam): walls, not ground.
  std::vector<float> clearance(static_cast<std::size_t>(w), 1e9F);
  for (int r = 0; r <= image.height / 2; ++r) {
    for (int c = 0; c < w; ++c) {
      const float d = image.at(r, c);
      if (std::isfinite(d))
        clearance[static_cast<std::size_t>(c)] =
            std::min(clearance[static_cast<std::size_t>(c)], d);
    }
  }
  const std::vector<double>& angular = env.card().angular_actions;
  const double pi = 3.14159265358979323846;
  const int half_window = std::max(1, static_cast<int>(std::lround(w * 15.0 / 360.0)));
  int best = 0;
  double best_score = -1.0;
  for (int j = 0; j < static_cast<int>(angular.size()); ++j) {
    // Column w/2 looks along +x and columns grow clockwise; a positive turn goes left.
    const double heading = angular[static_cast<std::size_t>(j)] * 1.0;
    const int centre = static_cast<int>(std::lround(w / 2.0 - heading / (2.0 * pi) * w));
    double score = 1e9;
    for (int k = -half_window; k <= half_window; ++k) {
      const int c = ((centre + k) % w + w) % w;
      score = std::min(score, static_cast<double>(clearance[static_cast<std::size_t>(c)]));
    }
    const bool better =
        score > best_score + 1e-6 || (std::fabs(score - best_score) <= 1e-6 &&
                                      std::fabs(angular[static_cast<std::size_t>(j)]) <
                                          std::fabs(angular[static_cast<std::size_t>(best)]));
    if (better) {
      best = j;
      best_score = score;
    }
  }
  const std::vector<double>& linear = env.card().linear_actions;
  int a1 = 0;
  for (int i = 0; i < static_cast<int>(linear.size()); ++i) {
    if (linear[static_cast<std::size_t>(i)] <= best_score / 3.0) a1 = i;
  }
  return {a1, best};
}

GreedyPolicyAgent::GreedyPolicyAgent(const std::string& model_card, double beta,
                                     std::optional<bool> action_mask)
    : beta_(beta) {
  const nn::ModelCard card = nn::ModelCard::fromFile(model_card);
  masked_ = action_mask.value_or(card.action_mask);
  network_ = std::make_unique<nn::DualBranchQNetwork>(card);
  network_->loadWeights(nn::cardDirectory(model_card) + "/" + card.weights);
  network_->setNoisy(false);
}

void GreedyPolicyAgent::setNoise(std::uint64_t seed) {
  noisy_ = true;
  noise_rng_.seed(seed);
  network_->setNoisy(true);
}

std::pair<int, int> GreedyPolicyAgent::act(ExplorationEnv& env) {
  if (noisy_) network_->resampleNoise(noise_rng_);
  const nn::QValues& q = network_->forward(env.depthObservation(), env.mapObservation());
  const policy::ActionChoice choice = policy::selectAction(
      q.linear, q.angular, previous_, beta_,
      masked_ ? env.actionMask() : std::vector<std::uint8_t>{}, env.actionMasker().stopLinear(),
      env.actionMasker().stopAngular(), env.card().anti_stall);
  masked_decisions_ += choice.masked ? 1 : 0;
  all_masked_decisions_ += choice.all_masked ? 1 : 0;
  if (trace_ != nullptr) {
    const StepInfo& info = env.info();
    int allowed_count = 0;
    if (masked_) {
      for (const std::uint8_t a : env.actionMask()) allowed_count += a != 0 ? 1 : 0;
    } else {
      allowed_count = static_cast<int>(q.linear.size() * q.angular.size());
    }
    *trace_ << trace_run_ << ',' << info.step << ',' << info.time << ',' << info.pose.x << ','
            << info.pose.y << ',' << info.pose.yaw << ',' << info.linear_velocity << ','
            << policy::argmax(q.linear) << ',' << policy::argmax(q.angular) << ',' << choice.linear
            << ',' << choice.angular << ',' << choice.masked << ',' << choice.all_masked << ','
            << choice.stop_avoided << ',' << choice.kept_turn << ',' << allowed_count << ','
            << info.explored_ratio << '\n';
  }
  previous_ = choice.angular;
  return {choice.linear, choice.angular};
}

void GreedyPolicyAgent::writeTraceHeader(std::ostream& out) {
  out << "run,step,time,x,y,yaw,speed,best_linear,best_angular,linear,angular,masked,all_masked,"
         "stop_avoided,kept_turn,allowed,explored_ratio\n";
}

double nearestObstacleAhead(const encoding::DepthImage& image, double lowest, double highest,
                            double mount_height, double half_angle, double ground_clearance) {
  const double pi = 3.14159265358979323846;
  double nearest = std::numeric_limits<double>::infinity();
  if (image.height < 1 || image.width < 1) return nearest;
  for (int r = 0; r < image.height; ++r) {
    const double elevation =
        image.height == 1
            ? highest
            : highest - (highest - lowest) * r / static_cast<double>(image.height - 1);
    for (int c = 0; c < image.width; ++c) {
      // Column width/2 looks along +x; a column is 2 pi / width of azimuth.
      const double azimuth = (c + 0.5 - image.width / 2.0) * 2.0 * pi / image.width;
      if (std::fabs(azimuth) > half_angle + 1e-9) continue;
      const double d = image.at(r, c);
      if (!std::isfinite(d) || d <= 0.0) continue;
      if (mount_height + d * std::sin(elevation) <= ground_clearance) continue;  // the floor
      nearest = std::min(nearest, d * std::cos(elevation));
    }
  }
  return nearest;
}

AgentRun runAgent(ExplorationEnv* env, Teacher* agent) {
  agent->reset(*env);
  AgentRun run;
  const sim::LidarConfig& lidar = env->config().sim.lidar;
  const double pi = 3.14159265358979323846;
  const auto nearest = [&](double half_angle) {
    return nearestObstacleAhead(env->depthImage(), lidar.lowest_elevation, lidar.highest_elevation,
                                lidar.mount_xyz.z(), half_angle);
  };
  std::deque<double> ahead;  // the last 11 steps' nearestObstacleAhead, oldest first
  double speed = env->info().linear_velocity;  // at the end of the previous step
  while (!env->done()) {
    ahead.push_back(nearest(pi / 4.0));
    if (ahead.size() > 11) ahead.pop_front();
    const double around = nearest(pi);
    const auto [a1, a2] = agent->act(*env);
    const EnvStep s = env->step(a1, a2);
    if (s.end == EpisodeEnd::kCollision) {
      run.collided_with = s.info.collided_with;
      run.collision_command = s.info.commanded_linear;
      run.collision_speed = speed;
      run.collision_turn = s.info.commanded_angular;
      run.nearest_ahead = ahead.back();
      run.nearest_ahead_1s = ahead.front();
      run.nearest_around = around;
    }
    speed = s.info.linear_velocity;
    run.extrinsic_return += s.reward;
    run.steps = s.info.step;
    run.time = s.info.time;
    run.path_length = s.info.path_length;
    run.explored_area = s.info.explored_area;
    run.explored_ratio = s.info.explored_ratio;
    run.collision = s.end == EpisodeEnd::kCollision;
    run.success = s.end == EpisodeEnd::kFinished;
  }
  return run;
}

}  // namespace lidar_active_slam::learning
