#include "lidar_active_slam/nn/adam.hpp"

#include <cmath>
#include <stdexcept>

#include "kernels_x86.hpp"
#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::nn {

std::string AdamConfig::validate() const {
  using common::badValue;
  const auto bad = [](const char* name, double value, const char* rule) {
    return badValue(name, value, (std::string("must be ") + rule).c_str());
  };
  if (!std::isfinite(learning_rate) || learning_rate <= 0.0) {
    return bad("learning_rate", learning_rate, "> 0");
  }
  if (!std::isfinite(beta1) || beta1 < 0.0 || beta1 >= 1.0) return bad("beta1", beta1, "in [0, 1)");
  if (!std::isfinite(beta2) || beta2 < 0.0 || beta2 >= 1.0) return bad("beta2", beta2, "in [0, 1)");
  if (!std::isfinite(epsilon) || epsilon <= 0.0) return bad("epsilon", epsilon, "> 0");
  if (!std::isfinite(max_gradient_norm) || max_gradient_norm < 0.0) {
    return bad("max_gradient_norm", max_gradient_norm, ">= 0 (0: no clipping)");
  }
  return "";
}

Adam::Adam(const AdamConfig& config) : config_(config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("adam: " + why);
}

void Adam::addGroup(ParameterGroup group) {
  for (const ParameterGroup& g : groups_) {
    if (g.name == group.name) {
      throw std::invalid_argument("adam: a group named '" + group.name + "' exists already");
    }
  }
  if (!std::isfinite(group.learning_rate) || group.learning_rate < 0.0) {
    throw std::invalid_argument("adam: group '" + group.name +
                                "' learning_rate = " + std::to_string(group.learning_rate) +
                                ": must be >= 0 (0: the config's)");
  }
  std::vector<Tensor> m;
  std::vector<Tensor> v;
  for (const Parameter& p : group.parameters) {
    if (p.value == nullptr || p.grad == nullptr || p.grad->shape() != p.value->shape()) {
      throw std::invalid_argument("adam: parameter '" + p.name + "' of group '" + group.name +
                                  "' has no gradient of its shape");
    }
    m.emplace_back(p.value->shape());
    v.emplace_back(p.value->shape());
  }
  groups_.push_back(std::move(group));
  first_.push_back(std::move(m));
  second_.push_back(std::move(v));
}

void Adam::zeroGradients() {
  for (const ParameterGroup& g : groups_) {
    for (const Parameter& p : g.parameters) p.grad->fill(0.0F);
  }
}

double Adam::gradientNorm() const {
  const x86::SumSquares sum_squares = x86::kernels().sum_squares;
  double sum = 0.0;
  for (const ParameterGroup& g : groups_) {
    for (const Parameter& p : g.parameters) sum += sum_squares(p.grad->size(), p.grad->data());
  }
  return std::sqrt(sum);
}

double Adam::step() {
  const double norm = gradientNorm();
  if (!std::isfinite(norm)) {
    throw std::runtime_error("adam: the gradients hold NaN or infinite values; no step taken");
  }
  float scale = 1.0F;
  if (config_.max_gradient_norm > 0.0 && norm > config_.max_gradient_norm) {
    scale = static_cast<float>(config_.max_gradient_norm / norm);
  }
  ++step_;
  const double t = static_cast<double>(step_);
  const float b1 = static_cast<float>(config_.beta1);
  const float b2 = static_cast<float>(config_.beta2);
  const float c1 = static_cast<float>(1.0 / (1.0 - std::pow(config_.beta1, t)));
  const float c2 = static_cast<float>(1.0 / (1.0 - std::pow(config_.beta2, t)));
  const float eps = static_cast<float>(config_.epsilon);
  // The update itself is a dispatched kernel (AVX-512 or portable, tested against each other).
  const x86::AdamStep update = x86::kernels().adam_step;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const ParameterGroup& g = groups_[gi];
    const float lr =
        static_cast<float>(g.learning_rate > 0.0 ? g.learning_rate : config_.learning_rate);
    const x86::AdamConstants constants{scale, b1, b2, lr, c1, c2, eps};
    for (std::size_t pi = 0; pi < g.parameters.size(); ++pi) {
      update(g.parameters[pi].value->size(), constants, g.parameters[pi].grad->data(),
             first_[gi][pi].data(), second_[gi][pi].data(), g.parameters[pi].value->data());
    }
  }
  return norm;
}

std::vector<Adam::Moment> Adam::moments() {
  std::vector<Moment> out;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    for (std::size_t pi = 0; pi < groups_[gi].parameters.size(); ++pi) {
      const std::string name = groups_[gi].name + "." + groups_[gi].parameters[pi].name;
      out.push_back({name + ".m", &first_[gi][pi]});
      out.push_back({name + ".v", &second_[gi][pi]});
    }
  }
  return out;
}

}  // namespace lidar_active_slam::nn
