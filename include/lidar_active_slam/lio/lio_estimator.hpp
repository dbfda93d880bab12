#pragma once

#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/lio/feature_extractor.hpp"
#include "lidar_active_slam/lio/lio_config.hpp"
#include "lidar_active_slam/lio/preprocessor.hpp"
#include "lidar_active_slam/lio/scan_matcher.hpp"
#include "lidar_active_slam/lio/sliding_window.hpp"

namespace lidar_active_slam::lio {

/// What became of one sweep.
enum class ScanStatus {
  kTracked,       ///< pose estimated
  kInitialising,  ///< waiting for the IMU rest that initialisation needs
  kRejected,      ///< refused (see ScanResult::message): too few points, older than the last
  kRecovered,     ///< the solution diverged; the estimator restarted from the last good pose
};

/// Milliseconds spent in each stage of one sweep.
struct StageTimes {
  double preprocess = 0.0;
  double features = 0.0;
  double deskew = 0.0;
  double solve = 0.0;
  double map_update = 0.0;
  double total() const { return preprocess + features + deskew + solve + map_update; }
};

struct ScanResult {
  ScanStatus status = ScanStatus::kRejected;
  std::string message;
  double stamp = 0.0;  ///< s, the sweep end time the pose refers to
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  ///< base_link in odom
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();           ///< body velocity in odom
  bool degenerate = false;
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  bool imu_used = false;
  std::size_t matches = 0;
  std::vector<common::LidarPoint> registered;  ///< the de-skewed sweep in odom (base_link-free)
  /// The same points in the LiDAR's own frame at `stamp` (the sweep's end): what a depth image or
  /// any other sensor-frame consumer wants, free of the sweep's motion smear. Filled only while
  /// LioEstimator::setKeepSensorFrameSweep(true), empty otherwise.
  std::vector<common::LidarPoint> deskewed;
  StageTimes times;
};

/// How the IMU readings fared.
enum class ImuInput { kAccepted, kStampNotIncreasing, kNotFinite };

/// Counters of everything the estimator refused or repaired.
struct LioCounters {
  std::size_t imu_not_increasing = 0;
  std::size_t imu_not_finite = 0;
  std::size_t imu_dropouts = 0;
  std::size_t scans_too_few_points = 0;
  std::size_t scans_out_of_order = 0;
  std::size_t degenerate_scans = 0;
  std::size_t recoveries = 0;
};

/// SE2LIO-style LiDAR-inertial odometry (paper sec. III): each sweep is preprocessed, its LOAM
/// features found, de-skewed with the IMU-propagated motion, and registered to the local map in a
/// sliding window of frames joined by preintegrated IMU factors and the ground vehicle's soft
/// planar-motion factors; the solved frame updates the map and the IMU biases.
class LioEstimator {
 public:
  explicit LioEstimator(const LioConfig& config);

  ImuInput addImu(const ImuSample& sample);
  ScanResult processScan(const common::LidarScan& scan);
  /// Forgets everything: the next sweeps initialise anew (an episode reset), at the origin.
  void reset();
  /// Where the next initialisation puts base_link: the position and heading of `base_pose` in odom
  /// (roll and pitch still come from gravity), instead of the origin. A node restarted mid-run
  /// resumes its odom frame this way; reset() returns to the origin.
  void startAt(const Eigen::Isometry3d& base_pose);

  bool initialised() const { return initialised_; }
  const LioCounters& counters() const { return counters_; }
  const LocalMaps& localMaps() const { return maps_; }

  /// Whether each result carries the de-skewed sweep in the LiDAR frame (ScanResult::deskewed): a
  /// second copy of the sweep, so it is made only while someone wants it (default off).
  void setKeepSensorFrameSweep(bool keep) { keep_sensor_frame_sweep_ = keep; }
  /// The downsampled map of everything seen since the last reset, in odom.
  std::vector<Eigen::Vector3d> globalMap() const { return global_map_.points(); }
  const SlidingWindow& window() const { return window_; }

 private:
  bool initialise(double stamp);
  void solveWindow(Frame* newest, ScanResult* result);
  bool diverged(Frame& frame) const;
  void restartFrom(const Frame& good, Frame* frame);
  void updateMaps(const Frame& frame, const std::vector<Eigen::Vector3d>& body_points,
                  const PreprocessedScan& scan, ScanResult* result);

  LioConfig config_;
  ScanPreprocessor preprocessor_;
  FeatureExtractor features_;
  ScanMatcher matcher_;
  Eigen::Isometry3d lidar_in_imu_;
  Eigen::Isometry3d imu_in_base_;
  Eigen::Vector3d gravity_;
  std::deque<ImuSample> imu_;
  bool initialised_ = false;
  bool keep_sensor_frame_sweep_ = false;
  double first_imu_stamp_ = -1.0;
  Eigen::Isometry3d initial_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d start_ = Eigen::Isometry3d::Identity();  // level: position and heading only
  Eigen::Vector3d initial_gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_accel_bias_ = Eigen::Vector3d::Zero();
  SlidingWindow window_;
  LocalMaps maps_;
  VoxelMap global_map_;
  LioCounters counters_;
};

/// The isometry of xyz and roll-pitch-yaw (fixed axes X, then Y, then Z).
Eigen::Isometry3d isometryFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace lidar_active_slam::lio
