// monitor_node: records one exploration run (explored area against time and path length,
// collisions, success) and writes run.csv, run.json and map.png into output_dir. What a restart by
// roslaunch (respawn) must not lose is kept in private parameters: the run's start (`run_start`,
// s), the trajectories' working files (`trajectory_stream`, `ground_truth_stream`), the collisions
// (`collisions`) and whether the run has ended (`finished`).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <opencv2/imgproc.hpp>

#include "lidar_active_slam/ExplorationStatus.h"
#include "lidar_active_slam/common/atomic_file.hpp"
#include "lidar_active_slam/common/input_watch.hpp"
#include "lidar_active_slam/exploration/map_picture.hpp"
#include "lidar_active_slam/exploration/run_plot.hpp"
#include "lidar_active_slam/exploration/run_record.hpp"
#include "lidar_active_slam/exploration/tum_stream.hpp"
#include "lidar_active_slam/mapping/map_server_io.hpp"
#include "lidar_active_slam/ros/monitor_params.hpp"
#include "lidar_active_slam/ros/respawn.hpp"

namespace lidar_active_slam {

/// Feeds the RunRecord from the topics and writes the files when the run ends.
class RunMonitor {
 public:
  RunMonitor(ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
             const ros_conversions::MonitorNodeConfig& config)
      : config_(config),
        private_nh_(private_nh),
        record_(config.record),
        trajectory_(makeStream(config.output_dir, "trajectory.tum")),
        ground_truth_(config.ground_truth_topic.empty()
                          ? nullptr
                          : makeStream(config.output_dir, "ground_truth.tum")),
        watch_(config.input_silence_warning, 10.0 * config.input_silence_warning) {
    std::filesystem::create_directories(config_.output_dir);
    if (ros_conversions::restartedByRoslaunch(private_nh_)) {
      bool finished = false;
      if (private_nh_.getParam("finished", finished) && finished) {
        // roslaunch restarts a respawning node whatever its exit: the run this node recorded has
        // ended and its files are written, so this instance stays out of the way.
        ROS_INFO("monitor_node: restarted after the run had ended; its files stay as written");
        idle_ = true;
        return;
      }
      resume();
    } else {
      for (const char* name : {"run_start", "finished", "collisions"}) {
        private_nh_.deleteParam(name);
      }
    }
    private_nh_.setParam("trajectory_stream", trajectory_->workingPath());
    if (ground_truth_) private_nh_.setParam("ground_truth_stream", ground_truth_->workingPath());
    const double start = ros::WallTime::now().toSec();
    watch_.watch(config_.exploration_topic, "lidar_active_slam/ExplorationStatus (occupancy_node)",
                 start);
    watch_.watch(config_.odometry_topic, "nav_msgs/Odometry of the robot", start);
    watch_.watch(config_.map_topic, "nav_msgs/OccupancyGrid (occupancy_node)", start);
    if (!config_.ground_truth_topic.empty()) {
      watch_.watch(config_.ground_truth_topic, "nav_msgs/Odometry ground truth (sim_node)", start);
      subscribers_.push_back(nh.subscribe<nav_msgs::Odometry>(
          config_.ground_truth_topic, 50, [this](const nav_msgs::Odometry::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(mutex_);
            watch_.arrived(config_.ground_truth_topic, ros::WallTime::now().toSec());
            addTum(*msg, ground_truth_.get());
          }));
    }
    watch_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const std::string& line : watch_.due(ros::WallTime::now().toSec())) {
        ROS_WARN("monitor_node: %s", line.c_str());
      }
    });
    subscribers_.push_back(
        nh.subscribe(config_.exploration_topic, 10, &RunMonitor::onExploration, this));
    subscribers_.push_back(nh.subscribe(config_.odometry_topic, 50, &RunMonitor::onOdometry, this));
    subscribers_.push_back(nh.subscribe(config_.map_topic, 1, &RunMonitor::onMap, this));
    if (!config_.collision_topic.empty()) {
      subscribers_.push_back(
          nh.subscribe(config_.collision_topic, 10, &RunMonitor::onCollision, this));
    }
    timer_ = nh.createTimer(ros::Duration(0.5), &RunMonitor::onTimer, this);
  }

  /// Writes run.csv, run.json and (once a map arrived) map.png; safe to call more than once.
  void write() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (idle_) return;
    const std::string dir = config_.output_dir + "/";
    try {
      std::filesystem::create_directories(config_.output_dir);
      record_.writeCsv(dir + "run.csv");
      trajectory_->publish();
      if (ground_truth_) ground_truth_->publish();
      // Fig. 6: explored area against trajectory length, the same picture as the evaluate tool's.
      const exploration::RunSummary run = record_.summary();
      exploration::writePng(exploration::drawExplorationCurves(
                                {exploration::curveOf(record_, "this run")}, run.explorable_area,
                                "explored area against trajectory length"),
                            dir + "explored_vs_length.png");
      if (have_map_) {
        std::vector<exploration::PathPoint> hits;
        for (const auto& c : record_.collisions()) hits.push_back(placeAt(c.time));
        cv::Mat picture = exploration::drawExplorationMap(map_, record_.path(), hits);
        // Small maps are enlarged (whole pixels per cell) so that a person can read them.
        const int scale = std::max(1, 800 / std::max(picture.cols, picture.rows));
        cv::resize(picture, picture, cv::Size(), scale, scale, cv::INTER_NEAREST);
        exploration::writePng(picture, dir + "map.png");
        saveMapPgm(dir + "map.yaml");
      }
      // The same files as the evaluate tool: the Table III summary of this one run.
      exploration::RunOutcome outcome;
      outcome.success = run.success;
      outcome.time = run.time_to_success;
      outcome.trajectory_length = run.trajectory_length;
      nlohmann::json summary = exploration::tableSummary({outcome});
      summary["explored_area"] = run.explored_area;
      summary["rho"] = run.explored_ratio;
      summary["collisions"] = run.collisions;
      common::writeAtomically(dir + "summary.json", [&summary](const std::string& temporary) {
        std::ofstream out(temporary);
        out << summary.dump(2) << "\n";
        if (!out) throw std::runtime_error("cannot write " + temporary);
      });
      record_.writeJson(dir + "run.json");  // last: its presence says every file is written
    } catch (const std::exception& error) {
      ROS_ERROR("monitor_node: %s", error.what());
      return;
    }
    const exploration::RunSummary s = record_.summary();
    ROS_INFO(
        "monitor_node: %.1f s, explored %.1f m^2 (rho %.3f), path %.1f m, %d collisions%s; "
        "written to %s",
        s.duration, s.explored_area, s.explored_ratio, s.trajectory_length, s.collisions,
        s.success ? ", success" : "", config_.output_dir.c_str());
  }

 private:
  // The last map as a map_server PGM + YAML (occupied >= 60 %, as occupancy_node thresholds it).
  void saveMapPgm(const std::string& yaml_path) const {
    common::saveMapServer(common::mapServerMapOf(map_.cells, map_.width, map_.height,
                                                 map_.resolution, map_.origin_x, map_.origin_y, 60),
                          yaml_path);
  }

  double sinceStart(const ros::Time& stamp) {
    if (start_.isZero()) {
      start_ = stamp;
      private_nh_.setParam("run_start", start_.toSec());
    }
    return (stamp - start_).toSec();
  }

  // The instance before this one was killed: its clock, trajectories (the path is rebuilt from the
  // odometry's) and collisions carry on here. The exploration samples before now are lost: the
  // explored area is occupancy_node's running figure, so the run's end figures are still right.
  void resume() {
    double run_start = 0.0;
    if (private_nh_.getParam("run_start", run_start) && std::isfinite(run_start) &&
        run_start > 0.0) {
      start_.fromSec(run_start);
    }
    std::string previous;
    std::size_t poses = 0;
    if (private_nh_.getParam("trajectory_stream", previous)) {
      for (const exploration::TumPose& p : trajectory_->adopt(previous)) {
        record_.addPose(p.time - start_.toSec(), p.x, p.y);
        ++poses;
      }
    }
    if (ground_truth_ && private_nh_.getParam("ground_truth_stream", previous)) {
      ground_truth_->adopt(previous);
    }
    std::vector<std::string> collisions;
    private_nh_.getParam("collisions", collisions);
    for (const std::string& c : collisions) {
      const std::size_t space = c.find(' ');
      record_.addCollision(std::atof(c.substr(0, space).c_str()),
                           space == std::string::npos ? "" : c.substr(space + 1));
    }
    ROS_WARN(
        "monitor_node: restarted by roslaunch: the run that started at %.2f s goes on (%zu poses, "
        "%zu collisions kept)",
        start_.toSec(), poses, collisions.size());
  }

  exploration::PathPoint placeAt(double time) const {
    exploration::PathPoint place;
    for (const exploration::PathPoint& p : record_.path()) {
      if (p.time > time) break;
      place = p;
    }
    return place;
  }

  void onExploration(const ExplorationStatus::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    watch_.arrived(config_.exploration_topic, ros::WallTime::now().toSec());
    exploration::ExplorationSample sample;
    sample.time = sinceStart(msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp);
    sample.explored_area = msg->explored_area;
    sample.explorable_area = msg->explorable_area;
    sample.explored_ratio = msg->explored_ratio;
    sample.map_entropy = msg->map_entropy;
    if (!record_.addSample(sample)) {
      ROS_WARN_THROTTLE(5.0, "monitor_node: ignoring a non-finite or out-of-order status");
    } else if (config_.stop_on_success && sample.explored_ratio >= config_.record.success_ratio) {
      finished_ = true;
    }
  }

  /// The trajectories go to disk as they come (a run of any length in bounded memory; the soak's
  /// hour grew monitor_node by 27 % when they were kept), published whole at the end.
  static std::unique_ptr<exploration::TumStream> makeStream(const std::string& dir,
                                                            const std::string& name) {
    std::filesystem::create_directories(dir);
    return std::make_unique<exploration::TumStream>(dir + "/" + name);
  }

  static void addTum(const nav_msgs::Odometry& msg, exploration::TumStream* trajectory) {
    exploration::TumPose pose;
    pose.time = msg.header.stamp.toSec();
    pose.x = msg.pose.pose.position.x;
    pose.y = msg.pose.pose.position.y;
    pose.z = msg.pose.pose.position.z;
    pose.qx = msg.pose.pose.orientation.x;
    pose.qy = msg.pose.pose.orientation.y;
    pose.qz = msg.pose.pose.orientation.z;
    pose.qw = msg.pose.pose.orientation.w;
    trajectory->add(pose);  // a refused pose (NaN, repeated stamp) is left out of the file
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    watch_.arrived(config_.odometry_topic, ros::WallTime::now().toSec());
    addTum(*msg, trajectory_.get());
    const double time =
        sinceStart(msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp);
    if (!record_.addPose(time, msg->pose.pose.position.x, msg->pose.pose.position.y)) {
      ROS_WARN_THROTTLE(5.0, "monitor_node: ignoring a non-finite or out-of-order pose");
    }
  }

  void onCollision(const std_msgs::String::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The simulator reports every physics step in contact; a contact counts once, however long
    // the robot keeps pushing, until a second passes without a report.
    const double time = sinceStart(ros::Time::now());
    const bool same_contact = have_contact_ && time - last_contact_report_ < 1.0;
    last_contact_report_ = time;
    have_contact_ = true;
    if (!same_contact) {
      record_.addCollision(time, msg->data);
      std::vector<std::string> kept;
      for (const exploration::Collision& c : record_.collisions()) {
        kept.push_back(std::to_string(c.time) + " " + c.what);
      }
      private_nh_.setParam("collisions", kept);
    }
  }

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    watch_.arrived(config_.map_topic, ros::WallTime::now().toSec());
    if (msg->data.size() != static_cast<std::size_t>(msg->info.width) * msg->info.height) {
      ROS_WARN_THROTTLE(5.0, "monitor_node: ignoring a map whose data does not fill its size");
      return;
    }
    map_.width = static_cast<int>(msg->info.width);
    map_.height = static_cast<int>(msg->info.height);
    map_.resolution = msg->info.resolution;
    map_.origin_x = msg->info.origin.position.x;
    map_.origin_y = msg->info.origin.position.y;
    map_.cells = msg->data;
    have_map_ = map_.width > 0 && map_.height > 0 && map_.resolution > 0.0;
  }

  void onTimer(const ros::TimerEvent&) {
    bool done = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const ros::WallTime wall = ros::WallTime::now();
      if (!record_.samples().empty() && (wall - last_progress_).toSec() >= 10.0) {
        last_progress_ = wall;
        const exploration::RunSummary p = record_.summary();
        ROS_INFO(
            "monitor_node: progress %.0f s: explored %.0f m^2 (rho %.3f), path %.1f m, %d "
            "collisions",
            p.duration, p.explored_area, p.explored_ratio, p.trajectory_length, p.collisions);
      }
      // A kill (roslaunch restarts the node) then loses at most the poses of the last half second.
      trajectory_->flush();
      if (ground_truth_) ground_truth_->flush();
      const bool timed_out = config_.duration > 0.0 && !start_.isZero() &&
                             (ros::Time::now() - start_).toSec() >= config_.duration;
      done = finished_ || timed_out;
    }
    if (done) {
      write();
      private_nh_.setParam("finished", true);
      ros::shutdown();
    }
  }

  ros_conversions::MonitorNodeConfig config_;
  ros::NodeHandle private_nh_;
  bool idle_ = false;  // restarted after the run ended
  std::mutex mutex_;
  exploration::RunRecord record_;
  std::unique_ptr<exploration::TumStream> trajectory_;
  std::unique_ptr<exploration::TumStream> ground_truth_;  // null without a ground-truth topic
  common::InputWatch watch_;
  ros::WallTimer watch_timer_;
  exploration::GridPicture map_;
  bool have_map_ = false;
  bool finished_ = false;
  bool have_contact_ = false;
  double last_contact_report_ = 0.0;
  ros::Time start_;
  ros::WallTime last_progress_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Timer timer_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "monitor_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::RunMonitor> monitor;
  try {
    monitor = std::make_unique<lidar_active_slam::RunMonitor>(
        nh, private_nh,
        lidar_active_slam::ros_conversions::loadMonitorNodeConfig(
            lidar_active_slam::ros_conversions::RosParamReader(private_nh)));
  } catch (const std::exception& error) {
    ROS_FATAL("monitor_node: %s", error.what());
    return 1;
  }
  ros::spin();
  monitor->write();
  return 0;
}
