#include "lidar_active_slam/lio/lio_estimator.hpp"

#include <cmath>
#include <ctime>
#include <memory>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "lidar_active_slam/lio/deskew.hpp"
#include "lidar_active_slam/lio/factors/ground_factor.hpp"
#include "lidar_active_slam/lio/factors/imu_factor.hpp"
#include "lidar_active_slam/lio/factors/speed_bias_prior_factor.hpp"
#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

namespace {
// Stage times are this thread's CPU time: on a shared machine wall time mostly measures the others.
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
  }
};
double msSince(double start) { return Clock::now() - start; }
constexpr std::size_t kMinPoints = 100;

ScanMatches subsample(const ScanMatches& all, int count) {
  ScanMatches out;
  const double stride = double(all.size()) / count;
  const double plane_share = double(all.planes.size()) / double(all.size());
  const auto planes = static_cast<std::size_t>(plane_share * count);
  for (std::size_t k = 0; k < planes; ++k) {
    out.planes.push_back(all.planes[std::min(
        all.planes.size() - 1, static_cast<std::size_t>(static_cast<double>(k) * stride))]);
  }
  for (std::size_t k = 0; k < std::size_t(count) - planes && !all.lines.empty(); ++k) {
    out.lines.push_back(all.lines[std::min(
        all.lines.size() - 1, static_cast<std::size_t>(static_cast<double>(k) * stride))]);
  }
  return out;
}
// Where the plane factors may come from: every de-skewed point (FAST-LIO, all_points_planar) or
// only the LOAM planar features of the sweep.
std::vector<Eigen::Vector3d> planeCandidates(const std::vector<Eigen::Vector3d>& points,
                                             const ScanFeatures& features, bool all_points) {
  if (all_points) return points;
  std::vector<Eigen::Vector3d> out;
  out.reserve(features.planes.size());
  for (std::size_t i : features.planes) out.push_back(points[i]);
  return out;
}
constexpr double kImuKeep = 2.0;     // s of readings kept behind the newest
constexpr double kNoImuWait = 2.0;   // s of sweeps without any reading before LiDAR-only start
constexpr double kNoRestWait = 3.0;  // s of motion before initialising without a rest
}  // namespace

Eigen::Isometry3d isometryFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz;
  return t;
}

LioEstimator::LioEstimator(const LioConfig& config)
    : config_(config),
      preprocessor_(config),
      features_(config),
      matcher_(config),
      lidar_in_imu_(isometryFromXyzRpy(config.lidar_in_imu_xyz, config.lidar_in_imu_rpy)),
      imu_in_base_(isometryFromXyzRpy(config.imu_in_base_xyz, config.imu_in_base_rpy)),
      gravity_(0.0, 0.0, -config.gravity),
      maps_(config),
      global_map_(config.global_map_voxel_size, 1) {}

void LioEstimator::reset() {
  imu_.clear();
  initialised_ = false;
  first_imu_stamp_ = -1.0;
  window_.frames.clear();
  maps_.planes.clear();
  maps_.edges.clear();
  global_map_.clear();
  start_.setIdentity();
}

void LioEstimator::startAt(const Eigen::Isometry3d& base_pose) {
  const Eigen::Matrix3d r = base_pose.linear();
  start_.setIdentity();
  start_.translation() = base_pose.translation();
  start_.linear() =
      Eigen::AngleAxisd(std::atan2(r(1, 0), r(0, 0)), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

ImuInput LioEstimator::addImu(const ImuSample& sample) {
  if (!std::isfinite(sample.stamp) || !sample.accel.allFinite() || !sample.gyro.allFinite()) {
    ++counters_.imu_not_finite;
    return ImuInput::kNotFinite;
  }
  if (!imu_.empty() && sample.stamp <= imu_.back().stamp) {
    ++counters_.imu_not_increasing;
    return ImuInput::kStampNotIncreasing;
  }
  imu_.push_back(sample);
  while (imu_.size() > 2 && imu_.front().stamp < sample.stamp - kImuKeep) imu_.pop_front();
  return ImuInput::kAccepted;
}

bool LioEstimator::initialise(double stamp) {
  if (first_imu_stamp_ < 0.0) first_imu_stamp_ = stamp;
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
  int count = 0;
  double earliest = stamp;
  for (const ImuSample& s : imu_) {
    if (s.stamp < stamp - config_.init_duration || s.stamp > stamp) continue;
    accel_mean += s.accel;
    gyro_mean += s.gyro;
    earliest = std::min(earliest, s.stamp);
    ++count;
  }
  const bool no_imu = !config_.use_imu || (imu_.empty() && stamp - first_imu_stamp_ > kNoImuWait);
  if (no_imu) {
    // LiDAR-only: level start, the map frame on the robot (or where startAt put it).
    initial_pose_ = start_ * imu_in_base_;
    initial_accel_bias_.setZero();
    initial_gyro_bias_.setZero();
    initialised_ = true;
    return true;
  }
  if (count < 10 || stamp - earliest < 0.8 * config_.init_duration) return false;
  accel_mean /= count;
  gyro_mean /= count;
  double variance = 0.0;
  for (const ImuSample& s : imu_) {
    if (s.stamp < stamp - config_.init_duration || s.stamp > stamp) continue;
    variance += (s.accel - accel_mean).squaredNorm();
  }
  const double accel_stddev = std::sqrt(variance / count);
  const bool at_rest =
      gyro_mean.norm() < config_.init_max_gyro && accel_stddev < config_.init_max_accel_stddev;
  if (!at_rest && stamp - first_imu_stamp_ < kNoRestWait) return false;
  // Gravity direction gives roll and pitch; yaw starts at zero with base_link on the origin (or
  // at the position and heading startAt gave).
  const Eigen::Matrix3d world_imu =
      Eigen::Quaterniond::FromTwoVectors(accel_mean, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix3d world_base = world_imu * imu_in_base_.linear().transpose();
  const double yaw = std::atan2(world_base(1, 0), world_base(0, 0));
  world_base = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * world_base;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = world_base;
  initial_pose_ = start_ * base * imu_in_base_;
  initial_gyro_bias_ = at_rest ? gyro_mean : Eigen::Vector3d::Zero();
  initial_accel_bias_ =
      at_rest ? Eigen::Vector3d(accel_mean - initial_pose_.linear().transpose() * -gravity_)
              : Eigen::Vector3d::Zero();
  initialised_ = true;
  return true;
}

ScanResult LioEstimator::processScan(const common::LidarScan& scan) {
  ScanResult result;
  Clock::time_point t = Clock::now();
  const PreprocessedScan pre = preprocessor_.process(scan);
  result.times.preprocess = msSince(t);
  result.stamp = pre.end_time;
  if (pre.points.size() < kMinPoints) {
    ++counters_.scans_too_few_points;
    result.message = "sweep has " + std::to_string(pre.points.size()) +
                     " usable points (fewer than 100): skipped";
    return result;
  }
  if (!window_.frames.empty() && !(pre.end_time > window_.frames.back().stamp)) {
    ++counters_.scans_out_of_order;
    result.message = "sweep is not newer than the last one: skipped";
    return result;
  }
  if (!initialised_ && !initialise(pre.end_time)) {
    result.status = ScanStatus::kInitialising;
    result.message = "initialising: waiting for the robot to rest";
    return result;
  }
  t = Clock::now();
  const ScanFeatures features = features_.extract(pre.points);
  result.times.features = msSince(t);

  Frame frame;
  frame.stamp = pre.end_time;
  t = Clock::now();
  std::vector<ImuStep> steps;
  if (window_.frames.empty()) {
    toPoseBlock(initial_pose_, frame.pose.data());
    frame.accelBias() = initial_accel_bias_;
    frame.gyroBias() = initial_gyro_bias_;
    const SweepMotion still = SweepMotion::constantVelocity(
        initial_pose_, pre.end_time - config_.scan_period, pre.end_time, Eigen::Vector3d::Zero(),
        Eigen::Vector3d::Zero());
    std::vector<Eigen::Vector3d> points = deskew(pre, still, lidar_in_imu_);
    result.times.deskew = msSince(t);
    window_.frames.push_back(std::move(frame));
    Frame& first = window_.frames.back();
    for (std::size_t i : features.edges) first.edge_points.push_back(points[i]);
    first.edge_points = voxelDownsample(first.edge_points, config_.edge_voxel_size);
    first.plane_points = voxelDownsample(
        planeCandidates(points, features, config_.all_points_planar), config_.plane_voxel_size);
    updateMaps(first, points, pre, &result);
    result.status = ScanStatus::kTracked;
    return result;
  }

  Frame& last = window_.frames.back();
  const bool imu_ok =
      config_.use_imu && imuSteps(imu_, last.stamp, frame.stamp, config_.max_imu_gap, &steps);
  if (config_.use_imu && !imu_ok) ++counters_.imu_dropouts;
  result.imu_used = imu_ok;
  frame.speed_bias = last.speed_bias;
  std::unique_ptr<SweepMotion> motion;
  if (imu_ok) {
    auto preintegration =
        std::make_shared<ImuPreintegration>(last.accelBias(), last.gyroBias(), config_.imu_noise);
    for (const ImuStep& s : steps) preintegration->integrate(s.dt, s.accel, s.gyro);
    frame.preintegration = preintegration;
    Eigen::Vector3d end_velocity;
    motion = std::make_unique<SweepMotion>(
        SweepMotion::fromImu(last.isometry(), last.velocity(), steps, last.accelBias(),
                             last.gyroBias(), gravity_, &end_velocity));
    frame.velocity() = end_velocity;
  } else {
    // Constant velocity: the body twist between the last two frames.
    Eigen::Vector3d linear = Eigen::Vector3d::Zero();
    Eigen::Vector3d angular = Eigen::Vector3d::Zero();
    if (window_.frames.size() >= 2) {
      const Frame& before = window_.frames[window_.frames.size() - 2];
      const double dt = last.stamp - before.stamp;
      const Eigen::Isometry3d delta = before.isometry().inverse() * last.isometry();
      linear = delta.translation() / dt;
      angular = logSo3(delta.linear()) / dt;
    }
    motion = std::make_unique<SweepMotion>(
        SweepMotion::constantVelocity(last.isometry(), last.stamp, frame.stamp, linear, angular));
    frame.velocity() = motion->endPose().linear() * linear;
  }
  toPoseBlock(motion->endPose(), frame.pose.data());
  std::vector<Eigen::Vector3d> points = deskew(pre, *motion, lidar_in_imu_);
  for (std::size_t i : features.edges) frame.edge_points.push_back(points[i]);
  frame.edge_points = voxelDownsample(frame.edge_points, config_.edge_voxel_size);
  frame.plane_points = voxelDownsample(planeCandidates(points, features, config_.all_points_planar),
                                       config_.plane_voxel_size);
  result.times.deskew = msSince(t);

  const Frame good = last;  // parameter blocks and correspondences only matter as a fallback
  window_.frames.push_back(std::move(frame));
  Frame& newest = window_.frames.back();
  t = Clock::now();
  solveWindow(&newest, &result);
  result.status = ScanStatus::kTracked;
  if (diverged(newest)) {
    restartFrom(good, &newest);
    result.status = ScanStatus::kRecovered;
    result.message = "the solution diverged: restarted from the last good pose";
  }
  result.times.solve = msSince(t);
  updateMaps(window_.frames.back(), points, pre, &result);
  while (static_cast<int>(window_.frames.size()) > config_.window_size) window_.frames.pop_front();
  return result;
}

void LioEstimator::solveWindow(Frame* newest, ScanResult* result) {
  std::deque<Frame>& frames = window_.frames;
  const std::size_t n = frames.size();
  PoseManifold manifold;
  const Eigen::Matrix<double, kSpeedBiasSize, 1> oldest_speed_bias =
      Eigen::Map<const Eigen::Matrix<double, kSpeedBiasSize, 1>>(frames.front().speed_bias.data());
  for (int round = 0; round < config_.association_rounds; ++round) {
    newest->matches =
        matcher_.associate(maps_, newest->plane_points, newest->edge_points, newest->isometry());
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    for (std::size_t i = 0; i < n; ++i) {
      problem.AddParameterBlock(frames[i].pose.data(), kPoseSize, &manifold);
      problem.AddParameterBlock(frames[i].speed_bias.data(), kSpeedBiasSize);
      const bool linked =
          (i > 0 && frames[i].preintegration) || (i + 1 < n && frames[i + 1].preintegration);
      if (i == 0) problem.SetParameterBlockConstant(frames[i].pose.data());
      if (!linked) problem.SetParameterBlockConstant(frames[i].speed_bias.data());
    }
    if (n > 1 && frames[1].preintegration) {
      problem.AddResidualBlock(SpeedBiasPriorFactor::Create(
                                   oldest_speed_bias, config_.prior_velocity_sigma,
                                   config_.prior_accel_bias_sigma, config_.prior_gyro_bias_sigma),
                               nullptr, frames.front().speed_bias.data());
    }
    for (std::size_t i = 1; i < n; ++i) {
      Frame& a = frames[i - 1];
      Frame& b = frames[i];
      if (b.preintegration) {
        ImuPreintegration& pre = *b.preintegration;
        if ((a.accelBias() - pre.linearisedAccelBias()).norm() > config_.reintegrate_accel_bias ||
            (a.gyroBias() - pre.linearisedGyroBias()).norm() > config_.reintegrate_gyro_bias) {
          pre.reintegrate(a.accelBias(), a.gyroBias());
        }
        problem.AddResidualBlock(ImuFactor::Create(b.preintegration, gravity_), nullptr,
                                 a.pose.data(), a.speed_bias.data(), b.pose.data(),
                                 b.speed_bias.data());
      }
      if (config_.ground_constraint) {
        problem.AddResidualBlock(
            GroundFactor::Create(config_.ground_height_sigma, config_.ground_tilt_sigma), nullptr,
            a.pose.data(), b.pose.data());
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (frames[i].matches.size() > 0 && i + 1 < n &&
          static_cast<int>(frames[i].matches.size()) > config_.old_frame_matches) {
        // Older frames keep an even subset of their correspondences: they are nearly settled.
        matcher_.addResiduals(subsample(frames[i].matches, config_.old_frame_matches),
                              frames[i].pose.data(), &problem);
      } else {
        matcher_.addResiduals(frames[i].matches, frames[i].pose.data(), &problem);
      }
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.max_num_iterations = config_.solver_iterations;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
  }
  result->matches = newest->matches.size();
  result->eigenvalues = matcher_.normalEigenvalues(newest->matches, newest->isometry());
  result->degenerate = result->eigenvalues(0) < config_.degeneracy_eigenvalue;
  if (result->degenerate) ++counters_.degenerate_scans;
}

bool LioEstimator::diverged(Frame& frame) const {
  const Eigen::Map<const Eigen::Matrix<double, kPoseSize, 1>> pose(frame.pose.data());
  const Eigen::Map<const Eigen::Matrix<double, kSpeedBiasSize, 1>> sb(frame.speed_bias.data());
  if (!pose.allFinite() || !sb.allFinite()) return true;
  return frame.velocity().norm() > config_.max_speed ||
         frame.accelBias().norm() > config_.max_accel_bias ||
         frame.gyroBias().norm() > config_.max_gyro_bias;
}

void LioEstimator::restartFrom(const Frame& good, Frame* frame) {
  ++counters_.recoveries;
  // LiDAR-only registration from the last good pose, then a window of this frame alone.
  const Eigen::Isometry3d pose = matcher_.align(maps_, frame->plane_points, frame->edge_points,
                                                good.isometry(), config_.association_rounds);
  Frame fresh;
  fresh.stamp = frame->stamp;
  fresh.plane_points = std::move(frame->plane_points);
  fresh.edge_points = std::move(frame->edge_points);
  toPoseBlock(pose, fresh.pose.data());
  const double dt = fresh.stamp - good.stamp;
  fresh.velocity() = (pose.translation() - good.isometry().translation()) / dt;
  if (!fresh.velocity().allFinite() || fresh.velocity().norm() > config_.max_speed)
    fresh.velocity().setZero();
  fresh.accelBias() = initial_accel_bias_;
  fresh.gyroBias() = initial_gyro_bias_;
  window_.frames.clear();
  window_.frames.push_back(std::move(fresh));
}

void LioEstimator::updateMaps(const Frame& frame, const std::vector<Eigen::Vector3d>& body_points,
                              const PreprocessedScan& scan, ScanResult* result) {
  Clock::time_point t = Clock::now();
  const Eigen::Isometry3d pose = frame.isometry();
  std::vector<Eigen::Vector3d> planes;
  planes.reserve(frame.plane_points.size());
  for (const Eigen::Vector3d& p : frame.plane_points) planes.push_back(pose * p);
  std::vector<Eigen::Vector3d> edges;
  edges.reserve(frame.edge_points.size());
  for (const Eigen::Vector3d& p : frame.edge_points) edges.push_back(pose * p);
  maps_.planes.add(planes);
  maps_.edges.add(edges);
  maps_.planes.removeFar(pose.translation(), config_.map_radius);
  maps_.edges.removeFar(pose.translation(), config_.map_radius);
  global_map_.add(planes);
  result->times.map_update = msSince(t);
  result->base_pose = pose * imu_in_base_.inverse();
  result->velocity = Eigen::Map<const Eigen::Vector3d>(frame.speed_bias.data());
  result->registered.clear();
  result->registered.reserve(body_points.size());
  for (std::size_t i = 0; i < body_points.size(); ++i) {
    common::LidarPoint p = scan.points[i];
    const Eigen::Vector3d w = pose * body_points[i];
    p.x = static_cast<float>(w.x());
    p.y = static_cast<float>(w.y());
    p.z = static_cast<float>(w.z());
    result->registered.push_back(p);
  }
  result->deskewed.clear();
  if (!keep_sensor_frame_sweep_) return;
  result->deskewed.reserve(body_points.size());
  const Eigen::Isometry3d body_to_lidar = lidar_in_imu_.inverse();
  for (std::size_t i = 0; i < body_points.size(); ++i) {
    common::LidarPoint p = scan.points[i];
    const Eigen::Vector3d l = body_to_lidar * body_points[i];
    p.x = static_cast<float>(l.x());
    p.y = static_cast<float>(l.y());
    p.z = static_cast<float>(l.z());
    p.time = 0.0F;  // every point now at the sweep's end, the result's stamp
    result->deskewed.push_back(p);
  }
}

}  // namespace lidar_active_slam::lio
