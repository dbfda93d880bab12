<launch>
  <!-- The simulated Scout-mini: sim_node (clock, VLP-16, IMU, ground truth) and its URDF. -->
  <arg name="config" default="$(find lidar_active_slam)/config/sim.yaml"/>
  <arg name="world_type" default="procedural"/>
  <arg name="world_file" default=""/>
  <arg name="real_time_factor" default="1.0"/>
  <!-- true: sim_node broadcasts the ground-truth world -> base_link (no odometry node running) -->
  <arg name="publish_tf" default="false"/>
  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find lidar_active_slam)/urdf/scout_mini.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node pkg="lidar_active_slam" type="sim_node" name="sim_node" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="world_type" value="$(arg world_type)"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
  </node>
</launch>
