#pragma once

#include <cstddef>
#include <vector>

namespace lidar_active_slam::learning {

/// Running mean and variance of a vector quantity (one per element), merged batch by batch with
/// Chan et al.'s parallel formula; what RND (eq. 6) normalises its observations and its intrinsic
/// reward with. Starts at mean 0, variance 1 with a tiny prior count, as in Burda et al.
class RunningMeanStd {
 public:
  explicit RunningMeanStd(std::size_t dimension = 1);

  /// Adds `count` samples stored one after another (count * dimension values).
  void update(const float* samples, std::size_t count);
  /// (x - mean) / sqrt(var + 1e-8), clipped to [-clip, clip], in place for `count` samples.
  void normalise(float* samples, std::size_t count, float clip) const;

  std::size_t dimension() const { return mean_.size(); }
  double count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& variance() const { return var_; }
  /// For checkpoints: set the state exactly.
  void restore(double count, std::vector<double> mean, std::vector<double> variance);

 private:
  double count_;
  std::vector<double> mean_;
  std::vector<double> var_;
};

/// RND's intrinsic reward scale: the running standard deviation of the discounted sum of
/// intrinsic rewards of each environment (Burda et al.), so the bonus keeps a steady size while
/// the predictor learns.
class IntrinsicRewardNormaliser {
 public:
  IntrinsicRewardNormaliser(std::size_t environments, double gamma);
  /// The raw bonus of environment `env` this step -> the normalised bonus.
  double normalise(std::size_t env, double raw);
  /// The episode of `env` ended: its running return starts again.
  void endEpisode(std::size_t env) { returns_.at(env) = 0.0; }
  const RunningMeanStd& stats() const { return stats_; }
  RunningMeanStd& stats() { return stats_; }

 private:
  double gamma_;
  std::vector<double> returns_;
  RunningMeanStd stats_;
};

}  // namespace lidar_active_slam::learning
