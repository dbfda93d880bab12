// depth_image_node: PointCloud2 in, 16 x 256 depth image (eq. 1) out; with `deskew: imu` the raw
// sweep is de-skewed with the IMU first, so the decision does not wait for the odometry's solve.
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Core>

#include "lidar_active_slam/common/input_watch.hpp"
#include "lidar_active_slam/encoding/depth_image_encoder.hpp"
#include "lidar_active_slam/encoding/depth_image_view.hpp"
#include "lidar_active_slam/lio/imu_deskew.hpp"
#include "lidar_active_slam/lio/lio_estimator.hpp"
#include "lidar_active_slam/ros/encoding_params.hpp"
#include "lidar_active_slam/ros/image_conversion.hpp"
#include "lidar_active_slam/ros/lio_params.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {

namespace {
Eigen::Vector3d vector3(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

/// Converts each incoming cloud, de-skews it with the IMU when asked, encodes it and publishes the
/// image with the cloud's header. Malformed clouds are reported (throttled) and skipped; a sweep
/// the IMU does not cover is encoded as it came (said, throttled); the node keeps running.
class DepthImagePublisher {
 public:
  DepthImagePublisher(ros::NodeHandle& nh, const ros_conversions::DepthImageNodeConfig& config)
      : config_(config),
        encoder_(config.encoder),
        imu_(config.deskew.imu_buffer),
        watch_(config.input_silence_warning, 10.0 * config.input_silence_warning) {
    const ros_conversions::DepthDeskewParams& d = config_.deskew;
    deskew_.max_imu_gap = d.max_imu_gap;
    deskew_.lidar_in_imu =
        lio::isometryFromXyzRpy(vector3(d.lidar_in_imu_xyz), vector3(d.lidar_in_imu_rpy));
    imu_in_base_ =
        lio::isometryFromXyzRpy(Eigen::Vector3d::Zero(), vector3(d.imu_in_base_rpy)).linear();
    const std::string why = deskew_.validate();
    if (!why.empty()) throw std::invalid_argument(why);
    publisher_ = nh.advertise<sensor_msgs::Image>(config_.output_topic, 5);
    if (!config_.view_topic.empty()) {
      view_publisher_ = nh.advertise<sensor_msgs::Image>(config_.view_topic, 2);
    }
    subscriber_ = nh.subscribe(config_.input_topic, 5, &DepthImagePublisher::onCloud, this,
                               ros::TransportHints().tcpNoDelay());
    const double start = ros::WallTime::now().toSec();
    watch_.watch(config_.input_topic, "sensor_msgs/PointCloud2 in the sensor frame", start);
    if (d.enabled()) {
      imu_sub_ = nh.subscribe(d.imu_topic, 400, &DepthImagePublisher::onImu, this,
                              ros::TransportHints().tcpNoDelay());
      watch_.watch(d.imu_topic, "sensor_msgs/Imu for the de-skew (deskew: imu)", start);
      if (!d.odometry_topic.empty()) {
        odometry_sub_ = nh.subscribe(d.odometry_topic, 5, &DepthImagePublisher::onOdometry, this);
      }
      ROS_INFO(
          "depth_image_node: de-skewing %s with the IMU on %s, velocity %s",
          config_.input_topic.c_str(), d.imu_topic.c_str(),
          d.odometry_topic.empty() ? "none (rotation only)" : ("from " + d.odometry_topic).c_str());
    }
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
    const common::LidarScan& scan = config_.deskew.enabled() ? deskewed() : scan_;
    // A cloud with no valid return (empty, all NaN, all out of range) is a blind sensor: an image
    // of no_return_value everywhere would read "nothing in sight", so none is published and the
    // policy's input watchdog stops the robot.
    if (encoder_.encode(scan, &image_) == 0) {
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

  // The sweep de-skewed with the IMU, or as it came (said, throttled) when the IMU does not cover
  // it: a smeared image is still a truer picture of the surroundings than none.
  const common::LidarScan& deskewed() {
    checkClock();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    if (has_velocity_ &&
        std::abs(scan_.stamp - velocity_stamp_) <= config_.deskew.odometry_max_age) {
      velocity = velocity_in_imu_;
    }
    const lio::ImuDeskewResult result =
        lio::deskewWithImu(scan_, imu_.readings(), velocity, deskew_, &deskewed_);
    if (!result.ok()) {
      ++not_deskewed_;
      ROS_WARN_THROTTLE(5.0,
                        "depth_image_node: sweep on %s encoded without de-skew (%zu so far): %s",
                        config_.input_topic.c_str(), not_deskewed_, result.message.c_str());
    }
    return deskewed_;
  }

  void onImu(const sensor_msgs::Imu::ConstPtr& msg) {
    watch_.arrived(config_.deskew.imu_topic, ros::WallTime::now().toSec());
    checkClock();
    const lio::ImuHistory::Input input = imu_.add(ros_conversions::fromImuMessage(*msg));
    if (input != lio::ImuHistory::Input::kAccepted) {
      ++refused_imu_;
      ROS_WARN_THROTTLE(
          5.0, "depth_image_node: IMU reading refused (%zu so far): %s", refused_imu_,
          input == lio::ImuHistory::Input::kNotFinite ? "not finite" : "stamp not increasing");
    }
  }

  // The clock itself went back (a simulator restarted, a bag played in a loop): the readings
  // belong to another timeline. A single reading with an old stamp is refused instead.
  void checkClock() {
    const double now = ros::Time::now().toSec();
    if (now < last_clock_ - 0.5) {
      ROS_WARN("depth_image_node: time went back %.2f s: IMU history and velocity cleared",
               last_clock_ - now);
      imu_.clear();
      has_velocity_ = false;
    }
    last_clock_ = now;
  }

  // The odometry's velocity (base frame) turned into the IMU frame; the lever arm (the turn rate
  // times the IMU's offset from the base) is left out.
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const auto& v = msg->twist.twist.linear;
    const Eigen::Vector3d base(v.x, v.y, v.z);
    if (!base.allFinite() || !std::isfinite(msg->header.stamp.toSec())) {
      ROS_WARN_THROTTLE(5.0, "depth_image_node: non-finite velocity on %s ignored",
                        config_.deskew.odometry_topic.c_str());
      return;
    }
    velocity_in_imu_ = imu_in_base_.transpose() * base;
    velocity_stamp_ = msg->header.stamp.toSec();
    has_velocity_ = true;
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
  common::LidarScan deskewed_;
  lio::ImuDeskewConfig deskew_;
  lio::ImuHistory imu_;
  Eigen::Matrix3d imu_in_base_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d velocity_in_imu_ = Eigen::Vector3d::Zero();
  double velocity_stamp_ = 0.0;
  bool has_velocity_ = false;
  double last_clock_ = 0.0;
  std::size_t not_deskewed_ = 0;
  std::size_t refused_imu_ = 0;
  encoding::DepthImage image_;
  std::size_t blind_clouds_ = 0;
  common::InputWatch watch_;
  ros::WallTimer watch_timer_;
  ros::Publisher publisher_;
  ros::Publisher view_publisher_;
  ros::Subscriber subscriber_;
  ros::Subscriber imu_sub_;
  ros::Subscriber odometry_sub_;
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
