<launch>
  <!-- The main job: the Scout-mini exploring a simulated world with the whole pipeline. The
       simulator's ground-truth pose stands in for the odometry (world -> base_link over TF) until
       the LiDAR-inertial odometry lands; the policy runs the compact card's shipped weights with
       NoisyNet acting. monitor_node ends the run after `duration` s of sim time and writes
       run.csv, run.json and map.png into output_dir. -->
  <arg name="output_dir" default="$(env HOME)/.ros/active_slam_demo"/>
  <arg name="duration" default="60.0"/>
  <arg name="world_size" default="40.0"/>
  <arg name="world_seed" default="3"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="model" default="compact"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find lidar_active_slam)/urdf/scout_mini.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <node pkg="lidar_active_slam" type="sim_node" name="sim_node" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/sim.yaml"/>
    <param name="world_type" value="procedural"/>
    <param name="procedural_size_x" value="$(arg world_size)"/>
    <param name="procedural_size_y" value="$(arg world_size)"/>
    <param name="procedural_seed" value="$(arg world_seed)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="publish_tf" value="true"/>
    <param name="ground_truth_stem" value="$(arg output_dir)/world"/>
  </node>

  <node pkg="lidar_active_slam" type="depth_image_node" name="depth_image_node" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/depth_image.yaml"/>
  </node>

  <node pkg="lidar_active_slam" type="occupancy_node" name="occupancy_node" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/occupancy.yaml"/>
    <param name="pose_source" value="tf"/>
    <param name="cloud_topic" value="/velodyne_points"/>
    <param name="map_frame" value="world"/>
    <param name="map_save_path" value="$(arg output_dir)/map.yaml"/>
    <param name="octomap_save_path" value="$(arg output_dir)/map.bt"/>
  </node>

  <node pkg="lidar_active_slam" type="policy_node" name="policy_node" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/policy.yaml"/>
    <param name="model_card" value="$(find lidar_active_slam)/models/$(arg model).yaml"/>
    <param name="noisy" value="true"/>
  </node>

  <node pkg="lidar_active_slam" type="monitor_node" name="monitor_node" output="screen"
        required="true">
    <rosparam command="load" file="$(find lidar_active_slam)/config/monitor.yaml"/>
    <param name="odometry_topic" value="/ground_truth/odom"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="duration" value="$(arg duration)"/>
  </node>
</launch>
