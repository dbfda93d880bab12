#include "lidar_active_slam/ros/sim_conversions.hpp"

#include <cmath>

#include "lidar_active_slam/ros/yaw_quaternion.hpp"

namespace lidar_active_slam::ros_conversions {

sensor_msgs::Imu toImuMsg(const sim::ImuSample& sample, double stamp, const sim::ImuConfig& config,
                          const std::string& frame_id) {
  sensor_msgs::Imu msg;
  msg.header.stamp = ros::Time(stamp);
  msg.header.frame_id = frame_id;
  msg.orientation.w = 1.0;
  msg.orientation_covariance[0] = -1.0;  // REP-145: no orientation estimate
  msg.angular_velocity.x = sample.angular_velocity.x();
  msg.angular_velocity.y = sample.angular_velocity.y();
  msg.angular_velocity.z = sample.angular_velocity.z();
  msg.linear_acceleration.x = sample.specific_force.x();
  msg.linear_acceleration.y = sample.specific_force.y();
  msg.linear_acceleration.z = sample.specific_force.z();
  const double gyro = config.gyro_noise_density * config.gyro_noise_density * config.rate;
  const double accel = config.accel_noise_density * config.accel_noise_density * config.rate;
  for (int k = 0; k < 3; ++k) {
    msg.angular_velocity_covariance[4 * k] = gyro;
    msg.linear_acceleration_covariance[4 * k] = accel;
  }
  return msg;
}

nav_msgs::Odometry toOdometryMsg(const sim::Pose2& pose, const sim::Twist2& twist, double stamp,
                                 const std::string& world_frame, const std::string& base_frame) {
  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(stamp);
  msg.header.frame_id = world_frame;
  msg.child_frame_id = base_frame;
  msg.pose.pose.position.x = pose.x;
  msg.pose.pose.position.y = pose.y;
  msg.pose.pose.orientation = yawToQuaternion(pose.yaw);
  msg.twist.twist.linear.x = twist.linear;
  msg.twist.twist.angular.z = twist.angular;
  return msg;
}

nav_msgs::Odometry toOdometryMsg(const Eigen::Isometry3d& pose, const sim::Twist2& twist,
                                 double stamp, const std::string& world_frame,
                                 const std::string& base_frame) {
  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(stamp);
  msg.header.frame_id = world_frame;
  msg.child_frame_id = base_frame;
  msg.pose.pose.position.x = pose.translation().x();
  msg.pose.pose.position.y = pose.translation().y();
  msg.pose.pose.position.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.rotation());
  msg.pose.pose.orientation.w = q.w();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  msg.twist.twist.linear.x = twist.linear;
  msg.twist.twist.angular.z = twist.angular;
  return msg;
}

geometry_msgs::TransformStamped toTransformMsg(const nav_msgs::Odometry& odom) {
  geometry_msgs::TransformStamped msg;
  msg.header = odom.header;
  msg.child_frame_id = odom.child_frame_id;
  msg.transform.translation.x = odom.pose.pose.position.x;
  msg.transform.translation.y = odom.pose.pose.position.y;
  msg.transform.translation.z = odom.pose.pose.position.z;
  msg.transform.rotation = odom.pose.pose.orientation;
  return msg;
}

}  // namespace lidar_active_slam::ros_conversions
