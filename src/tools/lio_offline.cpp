// lio_offline --kitti DIR | --bag FILE [--cloud-topic T] [--imu-topic T] --output FILE.tum
//   [--kitti-output FILE.txt] [--config FILE] [--method lio|gicp|ndt] [--reference-topic T
//   --reference-output FILE.tum] [--max-scans N]
// Runs the odometry as fast as it can over KITTI .bin scans (LiDAR-only) or a bag, writes the
// trajectories and ends with one JSON line.
#include <algorithm>
#include <chrono>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <nlohmann/json.hpp>

#include "lidar_active_slam/lio/gicp_odometry.hpp"
#include "lidar_active_slam/lio/lio_estimator.hpp"
#include "lidar_active_slam/lio/point_files.hpp"
#include "lidar_active_slam/lio/trajectory.hpp"
#include "lidar_active_slam/ros/lio_params.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace {

namespace lio = lidar_active_slam::lio;
namespace common = lidar_active_slam::common;
namespace rc = lidar_active_slam::ros_conversions;

struct Options {
  std::string kitti, bag, output, kitti_output, config, reference_output;
  std::string cloud_topic = "/velodyne_points";
  std::string imu_topic = "/imu/data";
  std::string reference_topic = "/ground_truth/odom";
  std::string method = "lio";
  long max_scans = -1;
};

/// Runs either odometry on sweeps in time order and keeps the trajectory and timings.
class Runner {
 public:
  Runner(const Options& options, const lio::LioConfig& config)
      : options_(options),
        config_(config),
        estimator_(config),
        base_in_lidar_((lio::isometryFromXyzRpy(config.imu_in_base_xyz, config.imu_in_base_rpy) *
                        lio::isometryFromXyzRpy(config.lidar_in_imu_xyz, config.lidar_in_imu_rpy))
                           .inverse()) {}

  void imu(const lio::ImuSample& s) {
    if (options_.method == "lio") estimator_.addImu(s);
    latest_imu_ = std::max(latest_imu_, s.stamp);
    drain(false);
  }
  void cloud(common::LidarScan scan) {
    pending_.push_back(std::move(scan));
    drain(false);
    drain(true);
  }
  void finish() {
    while (!pending_.empty()) {
      process(pending_.front());
      pending_.pop_front();
    }
  }

  bool done() const { return options_.max_scans >= 0 && scans_ >= options_.max_scans; }
  const lio::Trajectory& trajectory() const { return trajectory_; }
  long scans() const { return scans_; }
  std::vector<double>& times() { return times_; }
  std::size_t degenerate() const { return estimator_.counters().degenerate_scans; }

 private:
  void drain(bool timed_out) {
    while (!pending_.empty()) {
      const common::LidarScan& scan = pending_.front();
      double end = scan.stamp;
      for (const auto& p : scan.points) end = std::max(end, scan.stamp + double(p.time));
      const bool ready = !config_.use_imu || options_.method != "lio" || latest_imu_ >= end;
      if (!ready && !(timed_out && pending_.size() > 1)) return;
      process(scan);
      pending_.pop_front();
    }
  }

  void process(const common::LidarScan& scan) {
    if (done()) return;
    const auto start = std::chrono::steady_clock::now();
    if (options_.method != "lio") {
      if (!gicp_) {
        lio::GicpOdometryConfig reference;
        reference.use_ndt = options_.method == "ndt";
        gicp_ = std::make_unique<lio::GicpOdometry>(reference);
      }
      std::vector<Eigen::Vector3d> points;
      for (const auto& p : scan.points) {
        const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
        if (std::isfinite(r2) && r2 > config_.min_range * config_.min_range &&
            r2 < config_.max_range * config_.max_range)
          points.emplace_back(p.x, p.y, p.z);
      }
      if (points.size() < 100) return;
      const Eigen::Isometry3d lidar = gicp_->process(points);
      double end = scan.stamp;
      for (const auto& p : scan.points) end = std::max(end, scan.stamp + double(p.time));
      // base_link in the frame where base_link started.
      trajectory_.push_back({end, base_in_lidar_.inverse() * lidar * base_in_lidar_});
    } else {
      const lio::ScanResult r = estimator_.processScan(scan);
      if (r.status != lio::ScanStatus::kTracked && r.status != lio::ScanStatus::kRecovered) return;
      trajectory_.push_back({r.stamp, r.base_pose});
    }
    times_.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    if (++scans_ % 100 == 0) std::cerr << "\rlio_offline: " << scans_ << " scans" << std::flush;
  }

  Options options_;
  lio::LioConfig config_;
  lio::LioEstimator estimator_;
  std::unique_ptr<lio::GicpOdometry> gicp_;
  Eigen::Isometry3d base_in_lidar_;
  std::deque<common::LidarScan> pending_;
  double latest_imu_ = -1e300;
  lio::Trajectory trajectory_;
  std::vector<double> times_;
  long scans_ = 0;
};

void runKitti(const Options& options, Runner* runner) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(options.kitti)) {
    if (entry.path().extension() == ".bin") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(options.kitti + ": no .bin scans");
  // KITTI's times.txt sits beside the velodyne folder; without it, 10 Hz.
  std::vector<double> stamps;
  for (const auto& dir :
       {std::filesystem::path(options.kitti), std::filesystem::path(options.kitti).parent_path()}) {
    std::ifstream times(dir / "times.txt");
    double t;
    while (times >> t) stamps.push_back(t);
    if (!stamps.empty()) break;
  }
  for (std::size_t i = 0; i < files.size() && !runner->done(); ++i) {
    runner->cloud(lio::readKittiBin(files[i], i < stamps.size() ? stamps[i] : 0.1 * double(i)));
  }
}

void runBag(const Options& options, const rc::CloudConversionConfig& cloud, Runner* runner,
            lio::Trajectory* reference) {
  rosbag::Bag bag(options.bag, rosbag::bagmode::Read);
  std::vector<std::string> topics = {options.cloud_topic, options.reference_topic};
  if (!options.imu_topic.empty()) topics.push_back(options.imu_topic);
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  std::size_t bad = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (runner->done()) break;
    if (m.getTopic() == options.imu_topic) {
      if (auto imu = m.instantiate<sensor_msgs::Imu>()) runner->imu(rc::fromImuMessage(*imu));
    } else if (m.getTopic() == options.cloud_topic) {
      auto msg = m.instantiate<sensor_msgs::PointCloud2>();
      if (!msg) continue;
      common::LidarScan scan;
      if (!rc::fromPointCloud2(*msg, cloud, &scan).ok) {
        ++bad;
        continue;
      }
      runner->cloud(std::move(scan));
    } else if (auto odom = m.instantiate<nav_msgs::Odometry>()) {
      const auto& p = odom->pose.pose;
      lio::TimedPose pose;
      pose.time = odom->header.stamp.toSec();
      pose.pose.linear() =
          Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)
              .normalized()
              .toRotationMatrix();
      pose.pose.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
      if (reference->empty() || pose.time > reference->back().time) reference->push_back(pose);
    }
  }
  if (bad > 0) std::cerr << "lio_offline: " << bad << " clouds refused\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "lio_offline: " << arg << " needs a value\n";
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--kitti")
      o.kitti = value;
    else if (arg == "--bag")
      o.bag = value;
    else if (arg == "--cloud-topic")
      o.cloud_topic = value;
    else if (arg == "--imu-topic")
      o.imu_topic = value;
    else if (arg == "--output")
      o.output = value;
    else if (arg == "--kitti-output")
      o.kitti_output = value;
    else if (arg == "--config")
      o.config = value;
    else if (arg == "--method")
      o.method = value;
    else if (arg == "--reference-topic")
      o.reference_topic = value;
    else if (arg == "--reference-output")
      o.reference_output = value;
    else if (arg == "--max-scans")
      o.max_scans = std::stol(value);
    else {
      std::cerr << "lio_offline: unknown option " << arg << "\n";
      return 2;
    }
  }
  if ((o.kitti.empty() == o.bag.empty()) || o.output.empty() ||
      (o.method != "lio" && o.method != "gicp" && o.method != "ndt")) {
    std::cerr
        << "usage: lio_offline --kitti DIR | --bag FILE [--cloud-topic T] [--imu-topic T] "
           "--output FILE.tum [--kitti-output FILE.txt] [--config FILE] [--method lio|gicp|ndt] "
           "[--reference-topic T --reference-output FILE.tum] [--max-scans N]\n";
    return 2;
  }
  try {
    lio::LioConfig config;
    if (!o.kitti.empty()) {
      // KITTI: HDL-64E (+2 .. -24.9 deg), no IMU, Velodyne frame = base frame.
      config.rings = 64;
      config.lowest_elevation = -24.9 * M_PI / 180.0;
      config.highest_elevation = 2.0 * M_PI / 180.0;
      config.use_imu = false;
      config.lidar_in_imu_xyz.setZero();
      config.imu_in_base_xyz.setZero();
      config.min_range = 3.0;
      config.plane_voxel_size = 1.0;
    }
    rc::CloudConversionConfig cloud;
    if (!o.config.empty()) {
      const auto params = rc::YamlParamReader::fromFile(o.config);
      rc::loadLioConfig(params, &config);
      params.get("scan_period", &cloud.scan_period);
      params.get("clockwise", &cloud.clockwise);
    }
    if (o.imu_topic.empty()) config.use_imu = false;
    const std::string error = config.validate();
    if (!error.empty()) throw std::invalid_argument(error);

    Runner runner(o, config);
    lio::Trajectory reference;
    const auto start = std::chrono::steady_clock::now();
    if (!o.kitti.empty()) {
      runKitti(o, &runner);
    } else {
      runBag(o, cloud, &runner, &reference);
    }
    runner.finish();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "\n";
    if (!lio::writeTum(o.output, runner.trajectory()))
      throw std::runtime_error(o.output + ": cannot be written");
    if (!o.kitti_output.empty() && !lio::writeKitti(o.kitti_output, runner.trajectory()))
      throw std::runtime_error(o.kitti_output + ": cannot be written");
    if (!o.reference_output.empty() && !lio::writeTum(o.reference_output, reference))
      throw std::runtime_error(o.reference_output + ": cannot be written");
    std::vector<double>& times = runner.times();
    double median = 0.0;
    if (!times.empty()) {
      std::nth_element(times.begin(), times.begin() + long(times.size() / 2), times.end());
      median = times[times.size() / 2];
    }
    nlohmann::json out;
    out["scans"] = runner.scans();
    out["seconds"] = seconds;
    out["ms_per_scan_median"] = median;
    out["degenerate_scans"] = runner.degenerate();
    out["path_length_m"] = lio::pathLength(runner.trajectory());
    out["method"] = o.method;
    std::cout << out.dump() << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "lio_offline: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
