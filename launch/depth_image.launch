<launch>
  <!-- The depth-image encoder on a live LiDAR or a rosbag: remap the cloud with cloud_topic. -->
  <arg name="cloud_topic" default="/velodyne_points"/>
  <arg name="config" default="$(find lidar_active_slam)/config/depth_image.yaml"/>
  <node pkg="lidar_active_slam" type="depth_image_node" name="depth_image_node" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="input_topic" value="$(arg cloud_topic)"/>
  </node>
</launch>
