<launch>
  <!-- The whole stack on the simulator: sim_node, the pose source (LIO, or the ground truth as a
       stand-in), depth_image_node, occupancy_node, a planner (the D3QN policy or the nearest-frontier
       baseline), monitor_node, the robot model and optionally rviz. Frames (one tree, rviz's fixed
       frame `map` works as is):
         map -> world      identity (frames_node): the simulator's world is the map
         map -> odom       the robot's start (frames_node, from the first ground-truth pose)
         odom -> base_link LIO (pose_source lio) or the ground truth relative to the start
                           (pose_source ground_truth, frames_node)
         base_link -> velodyne, imu_link   robot_state_publisher (urdf/scout_mini.urdf)
       monitor_node ends the run after time_limit s of sim time (or at rho >= 0.9 with
       stop_at_success) and writes into output_dir: run.json, run.csv, summary.json,
       map.png, map.yaml/.pgm, explored_vs_length.png, trajectory.tum, ground_truth.tum;
       occupancy_node writes occupancy_map.yaml/.pgm and map.bt when the launch is stopped. -->
  <!-- World: a .world / .sdf (Gazebo), a map_server .yaml, or "" for a procedural one. -->
  <arg name="world" default=""/>
  <arg name="model_path" default=""/>           <!-- dir1:dir2 for model:// URIs -->
  <arg name="world_size" default="40.0"/>       <!-- m, procedural worlds only -->
  <arg name="world_seed" default="3"/>          <!-- procedural worlds only -->
  <arg name="use_world_start" default="true"/>  <!-- false: start at start_x, start_y, start_yaw -->
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <arg name="seed" default="1"/>                <!-- sensor noise seed -->
  <arg name="real_time_factor" default="1.0"/>
  <arg name="planner" default="policy"/>        <!-- policy | frontier -->
  <arg name="model" default="trained_guided"/> <!-- a card in models/ -->
  <arg name="weights" default=""/>              <!-- "" = the card's weights -->
  <arg name="noisy" default="false"/>           <!-- act with NoisyNet noise -->
  <!-- planner policy only: frontier_node beside it as the guide of a guided card (model
       compact_guided, inputs.map.guide: frontier_path): it plans to the nearest frontier and
       publishes its plan (drive: false, never /cmd_vel); policy_node draws the plan into every
       local map. A card without a guide ignores it. -->
  <arg name="guide" default="true"/>
  <arg name="pose_source" default="lio"/>  <!-- lio | ground_truth (a stand-in for a loaded machine) -->
  <arg name="time_limit" default="0.0"/>        <!-- s of sim time; 0 = until Ctrl-C -->
  <arg name="stop_at_success" default="false"/> <!-- end the run at rho >= 0.9 -->
  <arg name="output_dir" default="$(env HOME)/.ros/active_slam_run"/>
  <arg name="rviz" default="false"/>
  <arg name="latency_probe" default="true"/>    <!-- writes output_dir/latency.txt -->
  <!-- A node of the stack that dies is restarted by roslaunch after respawn_delay s (README,
       "Respawn"): lio_node resumes at its last pose, occupancy_node reloads its last saved map,
       frames_node keeps its anchor, monitor_node carries the run on. Not sim_node, which is the
       world and its clock: restarting it is a new episode. 1 s: a node that exits at start (a bad
       parameter) retries once a second, not in a tight loop, and the robot, stopped by the
       planners' watchdogs meanwhile, stands for a few seconds at most. -->
  <arg name="respawn" default="true"/>
  <arg name="respawn_delay" default="1.0"/>

  <arg name="world_type" value="$(eval 'procedural' if world == '' else ('map' if world.endswith('.yaml') else 'sdf'))"/>
  <arg name="gt" value="$(eval pose_source == 'ground_truth')"/>
  <arg name="odometry_topic" value="$(eval '/ground_truth/odom_local' if pose_source == 'ground_truth' else '/lio/odometry')"/>
  <!-- The sweep the depth image (and so the decision) is made from:
         imu  depth_image_node de-skews the raw /velodyne_points itself on arrival (the gyro's
              rotation over the sweep, the odometry's velocity): the decision does not wait for
              LIO's solve (docs/latency.md);
         lio  lio_node's de-skewed sweep (/lio/cloud_deskewed, stamped at the sweep's end), after
              its solve: the wiring before, kept for comparison (pose_source lio only);
         raw  the raw sweep as it comes (0.1 s of motion smeared in: <= 0.18 m at 1.8 m/s). -->
  <arg name="depth_source" default="imu"/>      <!-- imu | lio | raw -->
  <arg name="depth_from_lio" value="$(eval depth_source == 'lio' and pose_source != 'ground_truth')"/>
  <arg name="depth_cloud_topic" value="$(eval '/lio/cloud_deskewed' if depth_from_lio else '/velodyne_points')"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find lidar_active_slam)/urdf/scout_mini.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>

  <node pkg="lidar_active_slam" type="sim_node" name="sim_node" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/sim.yaml"/>
    <param name="world_type" value="$(arg world_type)"/>
    <param name="world_file" value="$(arg world)"/>
    <param name="model_path" value="$(arg model_path)"/>
    <param name="procedural_size_x" value="$(arg world_size)"/>
    <param name="procedural_size_y" value="$(arg world_size)"/>
    <param name="procedural_seed" value="$(arg world_seed)"/>
    <param name="use_world_start" value="$(arg use_world_start)"/>
    <param name="start_x" value="$(arg start_x)"/>
    <param name="start_y" value="$(arg start_y)"/>
    <param name="start_yaw" value="$(arg start_yaw)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="publish_tf" value="false"/>
    <param name="ground_truth_stem" value="$(arg output_dir)/world"/>
  </node>

  <node pkg="lidar_active_slam" type="frames_node" name="frames_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log">
    <param name="anchor_topic" value="/ground_truth/odom"/>
    <param name="relay_topic" value="/ground_truth/odom_local" if="$(arg gt)"/>
  </node>

  <group unless="$(arg gt)">
    <node pkg="lidar_active_slam" type="lio_node" name="lio_node"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log">
      <rosparam command="load" file="$(find lidar_active_slam)/config/lio.yaml"/>
    </node>
  </group>

  <node pkg="lidar_active_slam" type="depth_image_node" name="depth_image_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/depth_image.yaml"/>
    <param name="input_topic" value="$(arg depth_cloud_topic)"/>
    <param name="deskew" value="$(eval 'imu' if depth_source == 'imu' else 'none')"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
  </node>

  <node pkg="lidar_active_slam" type="occupancy_node" name="occupancy_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log">
    <rosparam command="load" file="$(find lidar_active_slam)/config/occupancy.yaml"/>
    <param name="map_frame" value="odom"/>
    <param name="pose_source" value="tf" if="$(arg gt)"/>
    <param name="cloud_topic" value="/velodyne_points" if="$(arg gt)"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="map_save_path" value="$(arg output_dir)/occupancy_map.yaml"/>
    <param name="octomap_save_path" value="$(arg output_dir)/map.bt"/>
  </node>

  <group if="$(eval planner == 'policy')">
    <node pkg="lidar_active_slam" type="policy_node" name="policy_node"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log">
      <rosparam command="load" file="$(find lidar_active_slam)/config/policy.yaml"/>
      <param name="model_card" value="$(find lidar_active_slam)/models/$(arg model).yaml"/>
      <param name="weights" value="$(arg weights)"/>
      <param name="noisy" value="$(arg noisy)"/>
      <param name="guide_topic" value="/frontier_node/plan"/>
      <param name="odometry_topic" value="$(arg odometry_topic)"/>
    </node>
    <node pkg="lidar_active_slam" type="frontier_node" name="frontier_node" if="$(arg guide)"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log">
      <rosparam command="load" file="$(find lidar_active_slam)/config/frontier.yaml"/>
      <param name="odometry_topic" value="$(arg odometry_topic)"/>
      <param name="drive" value="false"/>
    </node>
  </group>
  <group if="$(eval planner == 'frontier')">
    <node pkg="lidar_active_slam" type="frontier_node" name="frontier_node"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log">
      <rosparam command="load" file="$(find lidar_active_slam)/config/frontier.yaml"/>
      <param name="odometry_topic" value="$(arg odometry_topic)"/>
    </node>
  </group>

  <node pkg="lidar_active_slam" type="monitor_node" name="monitor_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="screen">
    <rosparam command="load" file="$(find lidar_active_slam)/config/monitor.yaml"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="ground_truth_topic" value="/ground_truth/odom"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="duration" value="$(arg time_limit)"/>
    <param name="stop_on_success" value="$(arg stop_at_success)"/>
  </node>

  <node pkg="lidar_active_slam" type="latency_probe_node" name="latency_probe_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="log"
        if="$(eval latency_probe and planner == 'policy')">
    <param name="output_file" value="$(arg output_dir)/latency.txt"/>
    <rosparam param="cloud_stage_topics" subst_value="true" if="$(arg depth_from_lio)">[$(arg depth_cloud_topic)]</rosparam>
    <rosparam param="restamping_stage_topics" subst_value="true" if="$(arg depth_from_lio)">[$(arg depth_cloud_topic)]</rosparam>
  </node>

  <node pkg="lidar_active_slam" type="decision_marker_node" name="decision_marker_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
        if="$(eval rviz and planner == 'policy')"/>
  <node pkg="rviz" type="rviz" name="rviz" if="$(arg rviz)"
        args="-d $(find lidar_active_slam)/config/active_slam.rviz"/>
</launch>
