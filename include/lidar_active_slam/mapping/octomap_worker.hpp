#pragma once

#include <array>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "lidar_active_slam/mapping/octomap_3d.hpp"

namespace lidar_active_slam::mapping {

/// Keeps the OctoMap off the 2D mapping path: an insertion costs ~0.2 s at 15 m range and ~1 s at
/// 30 m (octomap traces every 3D ray), which would stall the local map the policy waits for. In
/// background mode a worker thread inserts the latest submitted scan; a scan submitted while one
/// is waiting replaces it (counted as dropped). In foreground mode submit() inserts at once.
class OctoMapWorker {
 public:
  OctoMapWorker(const OctoMapConfig& config, bool background);
  ~OctoMapWorker();
  OctoMapWorker(const OctoMapWorker&) = delete;
  OctoMapWorker& operator=(const OctoMapWorker&) = delete;

  /// Queues (or, in foreground mode, inserts) one scan; returns the points handed over.
  std::size_t submit(const std::vector<common::LidarPoint>& points, double origin_x,
                     double origin_y, double origin_z, double min_range);
  /// Blocks until no scan is waiting or being inserted.
  void waitIdle();

  std::vector<std::array<float, 3>> occupiedVoxels() const;
  /// As occupiedVoxels(), but gives up (false) instead of waiting for an insertion in progress.
  bool tryOccupiedVoxels(std::vector<std::array<float, 3>>* voxels) const;
  double occupancyAt(double x, double y, double z) const;
  bool save(const std::string& path, std::string* error) const;
  std::size_t inserted() const;
  std::size_t dropped() const;

 private:
  struct Job {
    std::vector<common::LidarPoint> points;
    double x = 0.0, y = 0.0, z = 0.0, min_range = 0.0;
  };
  void run();

  OctoMap3D map_;
  mutable std::mutex map_mutex_;  ///< guards map_ and the counters
  std::mutex job_mutex_;          ///< guards pending_, has_pending_, busy_, stop_
  std::condition_variable wake_;
  std::condition_variable idle_;
  Job pending_;
  bool has_pending_ = false;
  bool busy_ = false;
  bool stop_ = false;
  std::size_t inserted_ = 0;
  std::size_t dropped_ = 0;
  std::thread thread_;
};

}  // namespace lidar_active_slam::mapping
