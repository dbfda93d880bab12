#include "lidar_active_slam/mapping/octomap_worker.hpp"

#include <utility>

namespace lidar_active_slam::mapping {

OctoMapWorker::OctoMapWorker(const OctoMapConfig& config, bool background) : map_(config) {
  if (background) thread_ = std::thread(&OctoMapWorker::run, this);
}

OctoMapWorker::~OctoMapWorker() {
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::size_t OctoMapWorker::submit(const std::vector<common::LidarPoint>& points, double origin_x,
                                  double origin_y, double origin_z, double min_range) {
  if (!thread_.joinable()) {
    std::lock_guard<std::mutex> lock(map_mutex_);
    const std::size_t n = map_.insert(points, origin_x, origin_y, origin_z, min_range);
    ++inserted_;
    return n;
  }
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    if (has_pending_) {
      std::lock_guard<std::mutex> counters(map_mutex_);
      ++dropped_;
    }
    pending_.points = points;
    pending_.x = origin_x;
    pending_.y = origin_y;
    pending_.z = origin_z;
    pending_.min_range = min_range;
    has_pending_ = true;
  }
  wake_.notify_one();
  return points.size();
}

void OctoMapWorker::run() {
  Job job;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(job_mutex_);
      wake_.wait(lock, [this] { return stop_ || has_pending_; });
      if (stop_) return;
      std::swap(job, pending_);
      has_pending_ = false;
      busy_ = true;
    }
    {
      std::lock_guard<std::mutex> lock(map_mutex_);
      map_.insert(job.points, job.x, job.y, job.z, job.min_range);
      ++inserted_;
    }
    {
      std::lock_guard<std::mutex> lock(job_mutex_);
      busy_ = false;
    }
    idle_.notify_all();
  }
}

void OctoMapWorker::waitIdle() {
  if (!thread_.joinable()) return;
  std::unique_lock<std::mutex> lock(job_mutex_);
  idle_.wait(lock, [this] { return !has_pending_ && !busy_; });
}

std::vector<std::array<float, 3>> OctoMapWorker::occupiedVoxels() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return map_.occupiedVoxels();
}

bool OctoMapWorker::tryOccupiedVoxels(std::vector<std::array<float, 3>>* voxels) const {
  std::unique_lock<std::mutex> lock(map_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return false;
  *voxels = map_.occupiedVoxels();
  return true;
}

double OctoMapWorker::occupancyAt(double x, double y, double z) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return map_.occupancyAt(x, y, z);
}

bool OctoMapWorker::save(const std::string& path, std::string* error) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return map_.save(path, error);
}

std::size_t OctoMapWorker::inserted() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return inserted_;
}

std::size_t OctoMapWorker::dropped() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return dropped_;
}

}  // namespace lidar_active_slam::mapping
