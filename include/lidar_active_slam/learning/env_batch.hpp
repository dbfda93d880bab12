#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "lidar_active_slam/learning/exploration_env.hpp"

namespace lidar_active_slam::learning {

/// One action per environment of a batch.
struct EnvAction {
  int linear_index = 0;
  int angular_index = 0;
};

/// K ExplorationEnvs (the trainer's actors) stepped together on one worker thread, so that the
/// trainer's thread can learn while they simulate. Each environment is stepped in index order
/// with its own state, so the results are bit-identical to stepping K separate environments one
/// by one. An environment whose episode ended is not stepped; reset it (resetAll or env(i)) while
/// no batch step is in flight.
class EnvBatch {
 public:
  /// Throws std::invalid_argument for count < 1 or a bad config or card.
  EnvBatch(int count, const ExplorationEnvConfig& config, const nn::ModelCard& card);
  ~EnvBatch();
  EnvBatch(const EnvBatch&) = delete;
  EnvBatch& operator=(const EnvBatch&) = delete;

  int size() const { return static_cast<int>(envs_.size()); }
  /// Environment i, for resets and observations (not while a step is in flight).
  ExplorationEnv& env(int i) { return *envs_.at(static_cast<std::size_t>(i)); }

  /// Resets environment i to world with seed base_seed + i (random start), for every i.
  void resetAll(const std::shared_ptr<const sim::World>& world, std::uint64_t base_seed);
  /// Starts stepping every running environment with its action (actions.size() == size()).
  /// Throws std::invalid_argument for a wrong count and std::logic_error while a step is in
  /// flight: from stepAsync until wait() returns, even when the worker has already finished, so
  /// no step's results or error are overwritten before the caller has seen them.
  void stepAsync(const std::vector<EnvAction>& actions);
  /// Waits for the step started by stepAsync; results[i] is environment i's step (done and
  /// unchanged for an environment that had already ended). Rethrows what a step threw. Throws
  /// std::logic_error when no step was started.
  const std::vector<EnvStep>& wait();
  /// stepAsync + wait.
  const std::vector<EnvStep>& step(const std::vector<EnvAction>& actions);

 private:
  void run();

  std::vector<std::unique_ptr<ExplorationEnv>> envs_;
  std::vector<EnvAction> actions_;
  std::vector<EnvStep> results_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  bool pending_ = false;    ///< a step was requested and the worker has not finished it
  bool in_flight_ = false;  ///< stepAsync was called and wait() has not returned (caller's thread)
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace lidar_active_slam::learning
