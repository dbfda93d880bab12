#include "lidar_active_slam/learning/env_batch.hpp"

#include <exception>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::learning {

EnvBatch::EnvBatch(int count, const ExplorationEnvConfig& config, const nn::ModelCard& card) {
  if (count < 1) {
    throw std::invalid_argument("env batch: count = " + std::to_string(count) + ": must be >= 1");
  }
  for (int i = 0; i < count; ++i) envs_.push_back(std::make_unique<ExplorationEnv>(config, card));
  results_.resize(envs_.size());
  worker_ = std::thread(&EnvBatch::run, this);
}

EnvBatch::~EnvBatch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void EnvBatch::resetAll(const std::shared_ptr<const sim::World>& world, std::uint64_t base_seed) {
  if (in_flight_) throw std::logic_error("env batch: reset while a step is in flight");
  for (std::size_t i = 0; i < envs_.size(); ++i) envs_[i]->reset(world, base_seed + i);
}

void EnvBatch::stepAsync(const std::vector<EnvAction>& actions) {
  if (actions.size() != envs_.size()) {
    throw std::invalid_argument("env batch: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(envs_.size()) + " environments");
  }
  if (in_flight_) throw std::logic_error("env batch: a step is already in flight");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    actions_ = actions;
    pending_ = true;
    error_ = nullptr;
  }
  in_flight_ = true;
  wake_.notify_all();
}

const std::vector<EnvStep>& EnvBatch::wait() {
  if (!in_flight_) throw std::logic_error("env batch: wait() without a step in flight");
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !pending_; });
  in_flight_ = false;
  if (error_) {
    std::exception_ptr error = error_;
    error_ = nullptr;
    std::rethrow_exception(error);
  }
  return results_;
}

const std::vector<EnvStep>& EnvBatch::step(const std::vector<EnvAction>& actions) {
  stepAsync(actions);
  return wait();
}

void EnvBatch::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_; });
    if (stop_) return;
    lock.unlock();
    std::exception_ptr error;
    try {
      for (std::size_t i = 0; i < envs_.size(); ++i) {
        ExplorationEnv& env = *envs_[i];
        if (env.done()) {
          results_[i].done = true;
          continue;
        }
        results_[i] = env.step(actions_[i].linear_index, actions_[i].angular_index);
      }
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    pending_ = false;
    done_.notify_all();
  }
}

}  // namespace lidar_active_slam::learning
