// depth_image_node: PointCloud2 in, 16 x 256 depth image (eq. 1) out.
#include <exception>
#include <memory>

#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/encoding/depth_image_encoder.hpp"
#include "lidar_active_slam/ros/encoding_params.hpp"
#include "lidar_active_slam/ros/image_conversion.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {

/// Converts each incoming cloud, encodes it and publishes the image with the cloud's header.
/// Malformed clouds are reported (throttled) and skipped; the node keeps running.
class DepthImagePublisher {
 public:
  DepthImagePublisher(ros::NodeHandle& nh, const ros_conversions::DepthImageNodeConfig& config)
      : config_(config), encoder_(config.encoder) {
    publisher_ = nh.advertise<sensor_msgs::Image>(config_.output_topic, 5);
    subscriber_ = nh.subscribe(config_.input_topic, 5, &DepthImagePublisher::onCloud, this);
  }

 private:
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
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
    encoder_.encode(scan_, &image_);
    publisher_.publish(ros_conversions::toImageMsg(image_, msg->header));
  }

  ros_conversions::DepthImageNodeConfig config_;
  encoding::DepthImageEncoder encoder_;
  common::LidarScan scan_;
  encoding::DepthImage image_;
  ros::Publisher publisher_;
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
