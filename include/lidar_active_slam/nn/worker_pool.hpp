#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace lidar_active_slam::nn {

/// Threads that share one job at a time: run(parts, fn) calls fn(part) for every part in
/// [0, parts), on the calling thread and threads() - 1 helpers, and returns when all are done.
/// The learner's option to split a batch or a GEMM over both cores (default: one thread, no
/// pool). A run allocates nothing.
class WorkerPool {
 public:
  /// threads >= 1 in all (the caller counts as one); throws std::invalid_argument otherwise.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

  template <typename F>
  void run(int parts, F& fn) {
    runParts(
        parts, [](void* context, int part) { (*static_cast<F*>(context))(part); }, &fn);
  }

 private:
  using Call = void (*)(void*, int);
  void runParts(int parts, Call call, void* context);
  void helperLoop();
  void work();

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  Call call_ = nullptr;
  void* context_ = nullptr;
  int parts_ = 0;
  int next_part_ = 0;
  int unfinished_ = 0;
};

/// fn(part) for every part in [0, parts): on `pool` when it is not null, else in this thread.
template <typename F>
void runParts(WorkerPool* pool, int parts, F fn) {
  if (pool == nullptr || pool->threads() == 1 || parts <= 1) {
    for (int p = 0; p < parts; ++p) fn(p);
  } else {
    pool->run(parts, fn);
  }
}

}  // namespace lidar_active_slam::nn
