#include "lidar_active_slam/nn/worker_pool.hpp"

#include <stdexcept>
#include <string>

namespace lidar_active_slam::nn {

WorkerPool::WorkerPool(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("WorkerPool: threads = " + std::to_string(threads) +
                                ": must be >= 1");
  }
  for (int i = 1; i < threads; ++i) helpers_.emplace_back([this] { helperLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void WorkerPool::runParts(int parts, Call call, void* context) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    call_ = call;
    context_ = context;
    parts_ = parts;
    next_part_ = 0;
    unfinished_ = parts;
    ++generation_;
  }
  wake_.notify_all();
  work();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return unfinished_ == 0; });
  call_ = nullptr;
}

// Takes parts until none is left; the caller and the helpers share the job this way.
void WorkerPool::work() {
  for (;;) {
    int part = 0;
    Call call = nullptr;
    void* context = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (call_ == nullptr || next_part_ >= parts_) return;
      part = next_part_++;
      call = call_;
      context = context_;
    }
    call(context, part);
    bool last = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last = --unfinished_ == 0;
    }
    if (last) done_.notify_all();
  }
}

void WorkerPool::helperLoop() {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    work();
  }
}

}  // namespace lidar_active_slam::nn
