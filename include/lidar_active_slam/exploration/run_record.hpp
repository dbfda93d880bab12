#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lidar_active_slam::exploration {

/// What makes a run a success, and how finely its path is kept.
struct RunRecordConfig {
  double success_ratio = 0.9;      ///< rho at which exploration counts as complete (paper eq. 11)
  double min_pose_spacing = 0.05;  ///< m; closer poses are not stored (the length still counts)

  /// Empty when usable, otherwise a sentence naming the bad field.
  std::string validate() const;
};

/// One reading of the exploration status (the ExplorationStatus message, ROS-free).
struct ExplorationSample {
  double time = 0.0;  ///< s since the start of the run
  double explored_area = 0.0;
  double explorable_area = 0.0;
  double explored_ratio = 0.0;
  double map_entropy = 0.0;
};

struct PathPoint {
  double time = 0.0;
  double x = 0.0;
  double y = 0.0;
};

struct Collision {
  double time = 0.0;
  std::string what;
};

/// The numbers a comparison of runs needs (the paper's Table II and Fig. 5).
struct RunSummary {
  double duration = 0.0;       ///< s from the first to the last record
  double explored_area = 0.0;  ///< m^2 at the end
  double explorable_area = 0.0;
  double explored_ratio = 0.0;
  double trajectory_length = 0.0;  ///< m, from the poses
  int collisions = 0;
  bool success = false;           ///< rho reached success_ratio with no collision
  double time_to_success = -1.0;  ///< s when rho first reached success_ratio, -1 if never
};

/// Records one exploration run: explored area against time and path length, the path itself and
/// the collisions; writes them as CSV and JSON. Non-finite readings are refused and counted.
class RunRecord {
 public:
  /// Throws std::invalid_argument when config.validate() fails.
  explicit RunRecord(const RunRecordConfig& config = RunRecordConfig{});

  /// Returns false (and counts it) for a sample with a non-finite value or time going backwards.
  bool addSample(const ExplorationSample& sample);
  /// Returns false (and counts it) for a non-finite pose or time going backwards.
  bool addPose(double time, double x, double y);
  void addCollision(double time, const std::string& what);

  RunSummary summary() const;
  const std::vector<ExplorationSample>& samples() const { return samples_; }
  const std::vector<PathPoint>& path() const { return path_; }
  const std::vector<Collision>& collisions() const { return collisions_; }
  int refused() const { return refused_; }

  /// time, explored area, ratio, entropy and the path length driven by then, one row a sample.
  void writeCsv(const std::string& path) const;
  /// The summary and the collisions. Both writers throw std::runtime_error naming the file.
  void writeJson(const std::string& path) const;

 private:
  double lengthAt(double time) const;

  RunRecordConfig config_;
  std::vector<ExplorationSample> samples_;
  std::vector<PathPoint> path_;
  std::vector<double> cumulative_length_;  // path length up to each stored pose
  std::vector<Collision> collisions_;
  PathPoint last_pose_;
  bool have_pose_ = false;
  double length_ = 0.0;
  int refused_ = 0;
};

/// One run as Table III counts it.
struct RunOutcome {
  bool success = false;
  double time = 0.0;  ///< s to success (used only when successful)
  double trajectory_length = 0.0;
  double decision_ms = -1.0;  ///< median decision time; < 0: not measured
};

/// Table III's summary of some runs under the keys evaluate and monitor_node both write: `runs`,
/// `success_rate` (0-1), `time_mean`, `time_std`, `trajectory_length_mean`,
/// `trajectory_length_std` (over the successful runs; sample std, 0 for fewer than two; means 0
/// without any) and `decision_ms_mean` (over the runs that measured it; absent when none did).
nlohmann::json tableSummary(const std::vector<RunOutcome>& runs);

}  // namespace lidar_active_slam::exploration
