<launch>
  <!-- Nearest-frontier exploration of a simulated world with the whole pipeline (the baseline the
       policy is compared with): sim_node, occupancy_node, frontier_node and monitor_node. The
       simulator's ground-truth pose stands in for the odometry until the LiDAR-inertial odometry
       lands. monitor_node ends the run after `duration` s of sim time (or at rho 0.9) and writes
       run.csv, run.json, map.pgm/map.png and explored_vs_length.png into output_dir. -->
  <arg name="output_dir" default="$(env HOME)/.ros/active_slam_frontier"/>
  <arg name="duration" default="600.0"/>
  <arg name="world_type" default="procedural"/>
  <arg name="world_file" default=""/>
  <arg name="world_size" default="40.0"/>
  <arg name="world_seed" default="3"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="frontier_config" default="$(find lidar_active_slam)/config/frontier.yaml"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find lidar_active_slam)/urdf/scout_mini.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <node pkg="lidar_active_slam" type="sim_node" name="sim_node" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/sim.yaml"/>
    <param name="world_type" value="$(arg world_type)"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="procedural_size_x" value="$(arg world_size)"/>
    <param name="procedural_size_y" value="$(arg world_size)"/>
    <param name="procedural_seed" value="$(arg world_seed)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="publish_tf" value="true"/>
    <param name="ground_truth_stem" value="$(arg output_dir)/world"/>
  </node>

  <node pkg="lidar_active_slam" type="occupancy_node" name="occupancy_node" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/occupancy.yaml"/>
    <param name="pose_source" value="tf"/>
    <param name="cloud_topic" value="/velodyne_points"/>
    <param name="map_frame" value="world"/>
    <param name="octomap_enabled" value="false"/>
    <param name="map_save_path" value="$(arg output_dir)/map.yaml"/>
  </node>

  <node pkg="lidar_active_slam" type="frontier_node" name="frontier_node" output="screen">
    <rosparam command="load" file="$(arg frontier_config)"/>
    <param name="odometry_topic" value="/ground_truth/odom"/>
  </node>

  <!-- Not required: at rho 0.9 or `duration` monitor_node writes its files and exits cleanly;
       the rest runs until Ctrl-C (a required node would end the launch with a red "REQUIRED
       process has died"). -->
  <node pkg="lidar_active_slam" type="monitor_node" name="monitor_node" output="screen">
    <rosparam command="load" file="$(find lidar_active_slam)/config/monitor.yaml"/>
    <param name="odometry_topic" value="/ground_truth/odom"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="stop_on_success" value="true"/>
  </node>
</launch>
