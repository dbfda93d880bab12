#include "lidar_active_slam/learning/running_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lidar_active_slam::learning {

RunningMeanStd::RunningMeanStd(std::size_t dimension)
    : count_(1e-4), mean_(dimension, 0.0), var_(dimension, 1.0) {
  if (dimension == 0) throw std::invalid_argument("running statistics of dimension 0");
}

void RunningMeanStd::update(const float* samples, std::size_t count) {
  if (count == 0) return;
  const std::size_t d = mean_.size();
  const double n = static_cast<double>(count);
  for (std::size_t j = 0; j < d; ++j) {
    double sum = 0.0;
    for (std::size_t i = 0; i < count; ++i) sum += samples[i * d + j];
    const double batch_mean = sum / n;
    double sq = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
      const double e = samples[i * d + j] - batch_mean;
      sq += e * e;
    }
    const double batch_var = sq / n;
    const double delta = batch_mean - mean_[j];
    const double total = count_ + n;
    mean_[j] += delta * n / total;
    const double m2 = var_[j] * count_ + batch_var * n + delta * delta * count_ * n / total;
    var_[j] = m2 / total;
  }
  count_ += n;
}

void RunningMeanStd::normalise(float* samples, std::size_t count, float clip) const {
  const std::size_t d = mean_.size();
  for (std::size_t j = 0; j < d; ++j) {
    const double inv = 1.0 / std::sqrt(var_[j] + 1e-8);
    for (std::size_t i = 0; i < count; ++i) {
      float& x = samples[i * d + j];
      x = std::clamp(static_cast<float>((x - mean_[j]) * inv), -clip, clip);
    }
  }
}

void RunningMeanStd::restore(double count, std::vector<double> mean, std::vector<double> variance) {
  if (mean.size() != mean_.size() || variance.size() != var_.size() || !(count > 0.0)) {
    throw std::invalid_argument("running statistics restored with the wrong dimension");
  }
  count_ = count;
  mean_ = std::move(mean);
  var_ = std::move(variance);
}

IntrinsicRewardNormaliser::IntrinsicRewardNormaliser(std::size_t environments, double gamma)
    : gamma_(gamma), returns_(environments, 0.0), stats_(1) {}

double IntrinsicRewardNormaliser::normalise(std::size_t env, double raw) {
  double& ret = returns_.at(env);
  ret = ret * gamma_ + raw;
  const float r = static_cast<float>(ret);
  stats_.update(&r, 1);
  return raw / std::sqrt(stats_.variance()[0] + 1e-8);
}

}  // namespace lidar_active_slam::learning
