// depth_image_node: PointCloud2 in, 16 x 256 depth image (eq. 1) out.
#include <cstdint>
#include <exception>
#include <memory>

#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/common/input_watch.hpp"
#include "lidar_active_slam/encoding/depth_image_encoder.hpp"
#include "lidar_active_slam/encoding/depth_image_view.hpp"
#include "lidar_active_slam/ros/encoding_params.hpp"
#include "lidar_active_slam/ros/image_conversion.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {

/// Converts each incoming cloud, encodes it and publishes the image with the cloud's header.
/// Malformed clouds are reported (throttled) and skipped; the node keeps running.
class DepthImagePublisher {
 public:
  DepthImagePublisher(ros::NodeHandle& nh, const ros_conversions::DepthImageNodeConfig& config)
      : config_(config),
        encoder_(config.encoder),
        watch_(config.input_silence_warning, 10.0 * config.input_silence_warning) {
    publisher_ = nh.advertise<sensor_msgs::Image>(config_.output_topic, 5);
    if (!config_.view_topic.empty()) {
      view_publisher_ = nh.advertise<sensor_msgs::Image>(config_.view_topic, 2);
    }
    subscriber_ = nh.subscribe(config_.input_topic, 5, &DepthImagePublisher::onCloud, this);
    watch_.watch(config_.input_topic, "sensor_msgs/PointCloud2 in the sensor frame",
                 ros::WallTime::now().toSec());
    watch_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      for (const std::string& line : watch_.due(ros::WallTime::now().toSec())) {
        ROS_WARN("depth_image_node: %s", line.c_str());
      }
    });
  }

 private:
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    watch_.arrived(config_.input_topic, ros::WallTime::now().toSec());
    const ros_conversions::CloudConversionResult result =
        ros_conversions::fromPointCloud2(*msg, config_.cloud, &scan_);
    if (!result.ok) {
      ROS_WARN_THROTTLE(5.0, "depth_image_node: skipping cloud on %s: %s",
                        config_.input_topic.c_str(), result.error.c_str());
      return;
    }
    if (result.dropped_nonfinite > 0) {
      ROS_DEBUG_THROTTLE(5.0, "depth_image_node: dropped %zu NaN/inf points",
                         result.dropped_nonfinite);
    }
    // A cloud with no valid return (empty, all NaN, all out of range) is a blind sensor: an image
    // of no_return_value everywhere would read "nothing in sight", so none is published and the
    // policy's input watchdog stops the robot.
    if (encoder_.encode(scan_, &image_) == 0) {
      ++blind_clouds_;
      ROS_WARN_THROTTLE(2.0,
                        "depth_image_node: refusing cloud on %s: no valid return among its %zu "
                        "points (%zu NaN/inf dropped; %zu such clouds so far); no image published",
                        config_.input_topic.c_str(), scan_.points.size(), result.dropped_nonfinite,
                        blind_clouds_);
      return;
    }
    publisher_.publish(ros_conversions::toImageMsg(image_, msg->header));
    if (!config_.view_topic.empty() && view_publisher_.getNumSubscribers() > 0) publishView(*msg);
  }

  void publishView(const sensor_msgs::PointCloud2& cloud) {
    sensor_msgs::Image view;
    view.header = cloud.header;
    view.height = static_cast<std::uint32_t>(image_.height * config_.view.row_scale);
    view.width = static_cast<std::uint32_t>(image_.width);
    view.encoding = "mono8";
    view.step = view.width;
    view.data = encoding::drawDepthView(image_, config_.encoder.no_return_value, config_.view);
    view_publisher_.publish(view);
  }

  ros_conversions::DepthImageNodeConfig config_;
  encoding::DepthImageEncoder encoder_;
  common::LidarScan scan_;
  encoding::DepthImage image_;
  std::size_t blind_clouds_ = 0;
  common::InputWatch watch_;
  ros::WallTimer watch_timer_;
  ros::Publisher publisher_;
  ros::Publisher view_publisher_;
  ros::Subscriber subscriber_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "depth_image_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<lidar_active_slam::DepthImagePublisher> node;
  try {
    const auto config = lidar_active_slam::ros_conversions::loadDepthImageNodeConfig(
        lidar_active_slam::ros_conversions::RosParamReader(private_nh));
    node = std::make_unique<lidar_active_slam::DepthImagePublisher>(nh, config);
  } catch (const std::exception& error) {
    ROS_FATAL("depth_image_node: bad parameter: %s", error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
