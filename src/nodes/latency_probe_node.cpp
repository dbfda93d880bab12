// latency_probe_node: end-to-end latency of the running stack, from a scan's arrival to the
// /cmd_vel it causes, with each stage's share. Every stage carries the scan's stamp (cloud ->
// depth image -> PolicyDecision header), so the probe joins the wall times at which the scan, each
// intermediate topic and the policy (input received, /cmd_vel published) saw that stamp. The
// probe's own sightings can come after policy_node's (two subscribers of one topic): a chain waits
// for them, and a stage is taken at the earliest sighting of it or of a later stage
// (common::LatencyBreakdown). It needs the same host as policy_node, or clocks synchronised far
// better than the latencies (chrony).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/PolicyDecision.h"
#include "lidar_active_slam/common/latency_breakdown.hpp"

namespace lidar_active_slam {

class LatencyProbe {
 public:
  LatencyProbe(ros::NodeHandle& nh, const ros::NodeHandle& private_nh) {
    std::string scan_topic = "/velodyne_points";
    std::vector<std::string> cloud_stages;  // e.g. /lio/cloud_deskewed, between scan and image
    // Cloud stages that re-stamp the sweep (lio_node stamps its de-skewed cloud with the sweep's
    // end): matched to the newest open scan up to restamp_max_shift s before their stamp.
    std::vector<std::string> restamping;
    double max_shift = 0.15;
    std::vector<std::string> image_stages = {"/active_slam/depth_image"};
    std::string decision_topic = "/active_slam/decision";
    private_nh.param("scan_topic", scan_topic, scan_topic);
    private_nh.param("cloud_stage_topics", cloud_stages, cloud_stages);
    private_nh.param("image_stage_topics", image_stages, image_stages);
    private_nh.param("decision_topic", decision_topic, decision_topic);
    private_nh.param("restamping_stage_topics", restamping, restamping);
    private_nh.param("restamp_max_shift", max_shift, max_shift);
    if (!(max_shift >= 0.0 && max_shift < 10.0)) {
      throw std::invalid_argument("restamp_max_shift must be in [0, 10) s");
    }
    restamp_max_shift_ns_ = static_cast<std::int64_t>(max_shift * 1e9);
    for (const std::string& topic : restamping) {
      if (std::find(cloud_stages.begin(), cloud_stages.end(), topic) == cloud_stages.end()) {
        throw std::invalid_argument("restamping_stage_topics: " + topic +
                                    " is not one of cloud_stage_topics");
      }
    }
    private_nh.param("output_file", output_file_, output_file_);
    double report_period = 10.0;
    private_nh.param("report_period", report_period, report_period);
    if (!(report_period > 0.0)) throw std::invalid_argument("report_period must be > 0 s");

    std::vector<std::string> names = {scan_topic + " arrives"};
    std::vector<std::string> clouds = {scan_topic};
    for (const std::string& topic : cloud_stages) {
      names.push_back(topic + " arrives");
      clouds.push_back(topic);
    }
    for (const std::string& topic : image_stages) names.push_back(topic + " arrives");
    policy_stage_ = names.size();
    names.push_back("policy_node receives the depth image");
    names.push_back("/cmd_vel published");
    chain_ = std::make_unique<common::LatencyBreakdown>(names);
    for (std::size_t i = 0; i < clouds.size(); ++i) {
      const bool restamps =
          i > 0 && std::find(restamping.begin(), restamping.end(), clouds[i]) != restamping.end();
      subscribers_.push_back(nh.subscribe<sensor_msgs::PointCloud2>(
          clouds[i], 10,
          [this, i, restamps](const sensor_msgs::PointCloud2::ConstPtr& msg) {
            onStage(i, msg->header, restamps);
          },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    }
    for (std::size_t i = 0; i < image_stages.size(); ++i) {
      const std::size_t stage = clouds.size() + i;
      subscribers_.push_back(nh.subscribe<sensor_msgs::Image>(
          image_stages[i], 10,
          [this, stage](const sensor_msgs::Image::ConstPtr& msg) { onStage(stage, msg->header); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    }
    subscribers_.push_back(nh.subscribe(decision_topic, 10, &LatencyProbe::onDecision, this,
                                        ros::TransportHints().tcpNoDelay()));
    timer_ = nh.createWallTimer(ros::WallDuration(report_period),
                                [this](const ros::WallTimerEvent&) { report(); });
  }

  void report() {
    const common::LatencyBreakdown::Summary summary = chain_->summary();
    if (summary.samples == 0) {
      ROS_WARN("latency_probe_node: no complete scan -> /cmd_vel chain yet");
      return;
    }
    char inference[128];
    std::snprintf(inference, sizeof(inference),
                  "\n  (the forward pass, as policy_node times it: median %.2f ms)",
                  common::quantile(inference_ms_, 0.5));
    const std::string text = common::LatencyBreakdown::describe(summary) + inference;
    ROS_INFO("latency_probe_node: %s", text.c_str());
    if (!output_file_.empty()) {
      std::ofstream out(output_file_);
      out << text << "\n";
    }
  }

 private:
  void onStage(std::size_t stage, const std_msgs::Header& header, bool restamps = false) {
    const auto stamp = static_cast<std::int64_t>(header.stamp.toNSec());
    const double wall = ros::WallTime::now().toSec();
    if (restamps) {
      chain_->restamped(stage, stamp, wall, restamp_max_shift_ns_);
    } else {
      chain_->arrived(stage, stamp, wall);
    }
  }

  void onDecision(const PolicyDecision::ConstPtr& msg) {
    const std::int64_t stamp = static_cast<std::int64_t>(msg->header.stamp.toNSec());
    chain_->arrived(policy_stage_, stamp, msg->input_received.toSec());
    chain_->complete(stamp, msg->cmd_vel_published.toSec());
    inference_ms_.push_back(msg->inference_time_ms);
  }

  std::unique_ptr<common::LatencyBreakdown> chain_;
  std::size_t policy_stage_ = 0;
  std::int64_t restamp_max_shift_ns_ = 0;
  std::string output_file_;
  std::vector<double> inference_ms_;
  std::vector<ros::Subscriber> subscribers_;
  ros::WallTimer timer_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "latency_probe_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::LatencyProbe> probe;
  try {
    probe = std::make_unique<lidar_active_slam::LatencyProbe>(nh, private_nh);
  } catch (const std::exception& error) {
    ROS_FATAL("latency_probe_node: bad parameter: %s", error.what());
    return 1;
  }
  ros::spin();
  probe->report();
  return 0;
}
