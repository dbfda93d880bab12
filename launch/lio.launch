<?xml version="1.0"?>
<!-- lio_node: LiDAR-inertial odometry on /velodyne_points and /imu/data (config/lio.yaml).
     imu_topic:="" runs it LiDAR-only. -->
<launch>
  <arg name="config" default="$(find lidar_active_slam)/config/lio.yaml"/>
  <arg name="imu_topic" default="/imu/data"/>
  <arg name="trajectory_path" default=""/>
  <node pkg="lidar_active_slam" type="lio_node" name="lio_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="imu_topic" value="$(arg imu_topic)"/>
    <param name="trajectory_path" value="$(arg trajectory_path)"/>
  </node>
</launch>
