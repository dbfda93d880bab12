<launch>
  <!-- Occupancy mapping on the LIO output (or a sensor-frame cloud with pose_source:=tf). -->
  <arg name="cloud_topic" default="/lio/cloud_registered"/>
  <arg name="odometry_topic" default="/lio/odometry"/>
  <arg name="pose_source" default="odometry"/>
  <arg name="map_frame" default="odom"/>
  <arg name="config" default="$(find lidar_active_slam)/config/occupancy.yaml"/>
  <node pkg="lidar_active_slam" type="occupancy_node" name="occupancy_node" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
  </node>
</launch>
