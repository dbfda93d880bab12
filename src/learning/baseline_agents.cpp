#include "lidar_active_slam/learning/baseline_agents.hpp"

#include <algorithm>
#include <cmath>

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

GreedyPolicyAgent::GreedyPolicyAgent(const std::string& model_card, double beta) : beta_(beta) {
  const nn::ModelCard card = nn::ModelCard::fromFile(model_card);
  network_ = std::make_unique<nn::DualBranchQNetwork>(card);
  network_->loadWeights(nn::cardDirectory(model_card) + "/" + card.weights);
  network_->setNoisy(false);
}

std::pair<int, int> GreedyPolicyAgent::act(ExplorationEnv& env) {
  const nn::QValues& q = network_->forward(env.depthObservation(), env.mapObservation());
  const int a1 = policy::argmax(q.linear);
  const int a2 = policy::selectAngular(q.angular, previous_, beta_).index;
  previous_ = a2;
  return {a1, a2};
}

AgentRun runAgent(ExplorationEnv* env, Teacher* agent) {
  agent->reset(*env);
  AgentRun run;
  while (!env->done()) {
    const auto [a1, a2] = agent->act(*env);
    const EnvStep s = env->step(a1, a2);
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
