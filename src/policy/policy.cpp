#include "lidar_active_slam/policy/policy.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/policy/beta_consistency.hpp"

namespace lidar_active_slam::policy {

namespace {

nn::ModelCard loadCard(const PolicyConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return nn::ModelCard::fromFile(config.model_card);
}

bool allFinite(const std::vector<float>& values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

}  // namespace

std::string PolicyConfig::validate() const {
  if (model_card.empty()) return "model_card is empty: the policy needs a model card path";
  if (!std::isfinite(beta) || beta < 0.0 || beta > 1.0) {
    return common::badValue("beta", beta, "must be in [0, 1] (a softmax difference)");
  }
  if (!std::isfinite(max_linear_speed) || max_linear_speed < 0.0) {
    return common::badValue("max_linear_speed", max_linear_speed, "must be >= 0 m/s (0: no cap)");
  }
  if (linear_precision != "fp32" && linear_precision != "int8") {
    return "linear_precision = '" + linear_precision + "': must be fp32 or int8";
  }
  return "";
}

Policy::Policy(const PolicyConfig& config)
    : config_(config),
      network_(loadCard(config)),
      observations_(network_.card()),
      noise_rng_(static_cast<std::uint64_t>(config.noise_seed)) {
  std::string weights = config.weights;
  if (weights.empty()) {
    if (network_.card().weights.empty()) {
      throw std::invalid_argument("model card " + config.model_card +
                                  " names no weights file and no weights path is given");
    }
    weights = nn::cardDirectory(config.model_card) + "/" + network_.card().weights;
  }
  network_.loadWeights(weights);
  network_.setLinearPrecision(config.linear_precision == "int8" ? nn::WeightPrecision::kInt8
                                                                : nn::WeightPrecision::kFloat32);
  network_.setNoisy(config.noisy);
  const nn::ModelCard& card = network_.card();
  for (std::size_t i = 0; i < card.linear_actions.size(); ++i) {
    if (std::abs(card.linear_actions[i]) <
        std::abs(card.linear_actions[static_cast<std::size_t>(stop_linear_)])) {
      stop_linear_ = static_cast<int>(i);
    }
  }
  for (std::size_t j = 0; j < card.angular_actions.size(); ++j) {
    if (std::abs(card.angular_actions[j]) <
        std::abs(card.angular_actions[static_cast<std::size_t>(stop_angular_)])) {
      stop_angular_ = static_cast<int>(j);
    }
  }
}

void Policy::reset() {
  observations_.clear();
  previous_angular_ = -1;
}

Decision Policy::decide(const std::vector<std::uint8_t>& allowed) {
  Decision d;
  if (observations_.depth.empty()) {
    d.reason = "no depth image in the observation stack";
    return d;
  }
  if (observations_.map.empty()) {
    d.reason = "no local map in the observation stack";
    return d;
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    if (config_.noisy) network_.resampleNoise(noise_rng_);
    d.q = network_.forward(observations_.depth.tensor(), observations_.map.tensor());
  } catch (const std::exception& error) {
    d.reason = std::string("forward pass failed: ") + error.what();
    return d;
  }
  d.inference_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!allFinite(d.q.linear) || !allFinite(d.q.angular)) {
    d.reason = "the network returned NaN or infinite Q values";
    return d;
  }
  const nn::ModelCard& card = network_.card();
  if (!allowed.empty() && allowed.size() != d.q.linear.size() * d.q.angular.size()) {
    d.reason = "the action mask has " + std::to_string(allowed.size()) + " entries, not " +
               std::to_string(d.q.linear.size() * d.q.angular.size());
    return d;
  }
  const ActionChoice choice = selectAction(d.q.linear, d.q.angular, previous_angular_, config_.beta,
                                           allowed, stop_linear_, stop_angular_, card.anti_stall);
  d.linear_index = choice.linear;
  d.angular_index = choice.angular;
  d.kept_previous_turn = choice.kept_previous;
  d.masked = choice.masked;
  d.all_masked = choice.all_masked;
  d.chosen_linear_velocity = card.linear_actions[d.linear_index];
  d.linear_velocity = d.chosen_linear_velocity;
  if (config_.max_linear_speed > 0.0 && d.linear_velocity > config_.max_linear_speed) {
    d.linear_velocity = config_.max_linear_speed;
    d.speed_capped = true;
  }
  d.angular_velocity = card.angular_actions[d.angular_index];
  previous_angular_ = d.angular_index;
  d.ok = true;
  return d;
}

}  // namespace lidar_active_slam::policy
