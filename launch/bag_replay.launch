<launch>
  <!-- Offline evaluation of a recorded drive: the bag is played on sim time, the stack maps it,
       encodes depth images and runs the policy in shadow mode (it decides, /cmd_vel is never
       published: its command goes to /active_slam/cmd_vel_shadow). Written into output_dir:
       trajectory.tum (the pose source), ground_truth.tum (when the bag has /ground_truth/odom),
       run.json/run.csv/map.png/map.yaml/explored_vs_length.png (rho against explorable_area), occupancy_map.yaml/.pgm
       and map.bt (at the end), decisions.bag (/active_slam/decision and the shadow command).
       What to record (see README "Replaying a bag"): the cloud and /imu/data always; /tf and
       /tf_static when pose_source is tf; /ground_truth/odom from the simulator for ground_truth.
       rho means something only with the real explorable area: explorable_area (m^2) or
       explorable_map (a map_server YAML whose free cells are explorable; sim_node writes one,
       <output_dir>/world_explorable.yaml, for every world it loads). -->
  <arg name="bag" default=""/>  <!-- required: bag:=/path/drive.bag -->
  <arg name="rate" default="1.0"/>
  <arg name="start" default="0.0"/>            <!-- s into the bag -->
  <arg name="cloud_topic" default="/velodyne_points"/>
  <arg name="pose_source" default="ground_truth"/>  <!-- lio | tf | ground_truth (sim bags) -->
  <arg name="odometry_topic" default="$(eval {'lio': '/lio/odometry', 'ground_truth': '/ground_truth/odom_local'}.get(pose_source, '/odom'))"/>
  <!-- The depth image's sweep: imu (the raw scan de-skewed with the bag's IMU in
       depth_image_node), lio (lio_node's de-skewed sweep; pose_source lio) or raw. -->
  <arg name="depth_source" default="imu"/>
  <arg name="explorable_area" default="0.0"/>  <!-- m^2; 0 = unknown (rho stays 0) -->
  <arg name="explorable_map" default=""/>
  <arg name="model" default="trained_guided"/>
  <arg name="weights" default=""/>
  <!-- true: frontier_node beside policy_node as the guide of a guided card (the default model):
       it plans on /map and publishes its plan (drive: false, never /cmd_vel). -->
  <arg name="guide" default="true"/>
  <arg name="output_dir" default="$(env HOME)/.ros/active_slam_replay"/>
  <arg name="rviz" default="false"/>

  <arg name="lio" value="$(eval pose_source == 'lio')"/>
  <arg name="gt" value="$(eval pose_source == 'ground_truth')"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find lidar_active_slam)/urdf/scout_mini.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <!-- Not required: at the bag's end the player finishes cleanly and the stack waits; Ctrl-C then
       writes every file (a required player would end the launch with a red "REQUIRED process"). -->
  <node pkg="rosbag" type="play" name="player"
        args="--clock --rate $(arg rate) --start $(arg start) $(arg bag)"/>

  <node pkg="lidar_active_slam" type="frames_node" name="frames_node">
    <param name="world_frame" value="$(eval 'world' if gt else '')"/>
    <param name="anchor_topic" value="/ground_truth/odom" if="$(arg gt)"/>
    <param name="relay_topic" value="/ground_truth/odom_local" if="$(arg gt)"/>
  </node>

  <group if="$(arg lio)">
    <node pkg="lidar_active_slam" type="lio_node" name="lio_node">
      <rosparam command="load" file="$(find lidar_active_slam)/config/lio.yaml"/>
      <param name="cloud_topic" value="$(arg cloud_topic)"/>
    </node>
  </group>

  <node pkg="lidar_active_slam" type="depth_image_node" name="depth_image_node">
    <rosparam command="load" file="$(find lidar_active_slam)/config/depth_image.yaml"/>
    <param name="input_topic" value="$(eval '/lio/cloud_deskewed' if lio and depth_source == 'lio' else cloud_topic)"/>
    <param name="deskew" value="$(eval 'imu' if depth_source == 'imu' else 'none')"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
  </node>

  <node pkg="lidar_active_slam" type="occupancy_node" name="occupancy_node">
    <rosparam command="load" file="$(find lidar_active_slam)/config/occupancy.yaml"/>
    <param name="map_frame" value="odom"/>
    <param name="pose_source" value="tf" unless="$(arg lio)"/>
    <param name="cloud_topic" value="$(arg cloud_topic)" unless="$(arg lio)"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="explorable_area_param" value=""/>
    <param name="explorable_area" value="$(arg explorable_area)"/>
    <param name="explorable_map" value="$(arg explorable_map)"/>
    <param name="map_save_path" value="$(arg output_dir)/occupancy_map.yaml"/>
    <param name="octomap_save_path" value="$(arg output_dir)/map.bt"/>
  </node>

  <node pkg="lidar_active_slam" type="policy_node" name="policy_node">
    <rosparam command="load" file="$(find lidar_active_slam)/config/policy.yaml"/>
    <param name="model_card" value="$(find lidar_active_slam)/models/$(arg model).yaml"/>
    <param name="weights" value="$(arg weights)"/>
    <param name="cmd_vel_topic" value="/active_slam/cmd_vel_shadow"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="guide_topic" value="/frontier_node/plan"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
  </node>
  <node pkg="lidar_active_slam" type="frontier_node" name="frontier_node" if="$(arg guide)">
    <rosparam command="load" file="$(find lidar_active_slam)/config/frontier.yaml"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="drive" value="false"/>
  </node>

  <node pkg="lidar_active_slam" type="monitor_node" name="monitor_node" output="screen">
    <rosparam command="load" file="$(find lidar_active_slam)/config/monitor.yaml"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="ground_truth_topic" value="/ground_truth/odom" if="$(arg gt)"/>
    <param name="collision_topic" value=""/>
    <param name="output_dir" value="$(arg output_dir)"/>
  </node>

  <node pkg="rosbag" type="record" name="decision_recorder"
        args="-O $(arg output_dir)/decisions.bag /active_slam/decision /active_slam/cmd_vel_shadow"/>

  <node pkg="rviz" type="rviz" name="rviz" if="$(arg rviz)"
        args="-d $(find lidar_active_slam)/config/active_slam.rviz"/>
</launch>
