<launch>
  <!-- The stack on the real Scout-mini's NUC, without the simulator: the LiDAR and IMU drivers
       and the Scout-mini base driver (which consumes /cmd_vel) run beside it. Frames: map -> odom
       identity (frames_node), odom -> base_link from the pose source, base_link -> velodyne and
       imu_link from the URDF. rviz and the bag recorder can run on a base station: see README
       "More than one machine" (ROS_MASTER_URI / ROS_IP; nothing here assumes one host).
       dry_run:=true computes and publishes decisions (/active_slam/decision) and the command it
       would send on /active_slam/cmd_vel_dry_run, but never publishes /cmd_vel. -->
  <arg name="lidar" default="helios16p"/>  <!-- vlp16 | helios16p (RS-Helios-16P, the paper's) -->
  <arg name="cloud_topic" default="$(eval '/velodyne_points' if lidar == 'vlp16' else '/rslidar_points')"/>
  <arg name="lidar_frame" default="$(eval 'velodyne' if lidar == 'vlp16' else 'rslidar')"/>
  <arg name="imu_topic" default="/imu/data"/>
  <!-- LiDAR in base_link (m, rad). The URDF's velodyne link is the mount; a driver frame of
       another name (rslidar) is attached to it with this offset (identity by default). -->
  <arg name="lidar_x" default="0.0"/>
  <arg name="lidar_y" default="0.0"/>
  <arg name="lidar_z" default="0.32"/>
  <arg name="lidar_yaw" default="0.0"/>
  <arg name="max_speed" default="0.5"/>    <!-- m/s cap on the linear command -->
  <arg name="dry_run" default="false"/>
  <arg name="planner" default="policy"/>   <!-- policy | frontier -->
  <arg name="model" default="trained_guided"/>
  <arg name="weights" default=""/>
  <!-- planner policy only: frontier_node beside it as the guide of a guided card (model
       compact_guided): it plans and publishes its plan (drive: false, never /cmd_vel). -->
  <arg name="guide" default="true"/>
  <!-- lio: lio_node; tf: another odometry already publishes odom -> base_link and
       nav_msgs/Odometry on odometry_topic (e.g. the base's wheel odometry), mapping uses the raw scan -->
  <arg name="pose_source" default="lio"/>
  <arg name="odometry_topic" default="$(eval '/lio/odometry' if pose_source == 'lio' else '/odom')"/>
  <!-- The depth image's sweep: imu (the raw scan de-skewed with the IMU in depth_image_node, on
       arrival), lio (lio_node's de-skewed sweep, after its solve; pose_source lio) or raw. -->
  <arg name="depth_source" default="imu"/>
  <arg name="output_dir" default="$(env HOME)/.ros/active_slam_robot"/>
  <arg name="rviz" default="false"/>
  <arg name="use_sim_time" default="false"/>  <!-- true when the drivers are a bag or a simulator -->
  <!-- A node of the stack that dies is restarted by roslaunch after respawn_delay s (README,
       "Respawn"): lio_node resumes at its last pose, occupancy_node reloads its last saved map,
       frames_node keeps its anchor, monitor_node carries the run on (the drivers are not in
       this file). 1 s: a node that exits at start (a bad parameter) retries once a second, not
       in a tight loop, and the robot, stopped by the planners' watchdogs meanwhile, stands for a
       few seconds at most. -->
  <arg name="respawn" default="true"/>
  <arg name="respawn_delay" default="1.0"/>

  <arg name="lio" value="$(eval pose_source == 'lio')"/>
  <arg name="cmd_vel_topic" value="$(eval '/active_slam/cmd_vel_dry_run' if dry_run else '/cmd_vel')"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <param name="robot_description" textfile="$(find lidar_active_slam)/urdf/scout_mini.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>
  <!-- map -> odom identity (no global localisation on the robot). -->
  <node pkg="lidar_active_slam" type="frames_node" name="frames_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="world_frame" value=""/>
  </node>
  <!-- A driver frame other than the URDF's: frames_node as a plain fixed transform from the mount. -->
  <node pkg="lidar_active_slam" type="frames_node" name="lidar_mount_frame"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
        if="$(eval lidar_frame != 'velodyne')">
    <param name="map_frame" value="velodyne"/>
    <param name="world_frame" value=""/>
    <param name="odom_frame" value="$(arg lidar_frame)"/>
  </node>

  <group if="$(arg lio)">
    <node pkg="lidar_active_slam" type="lio_node" name="lio_node"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <rosparam command="load" file="$(find lidar_active_slam)/config/lio.yaml"/>
      <param name="cloud_topic" value="$(arg cloud_topic)"/>
      <param name="imu_topic" value="$(arg imu_topic)"/>
      <param name="lidar_in_imu_z" value="$(eval float(lidar_z) - 0.15)"/>
    </node>
  </group>

  <node pkg="lidar_active_slam" type="depth_image_node" name="depth_image_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(find lidar_active_slam)/config/depth_image.yaml"/>
    <param name="input_topic" value="$(eval '/lio/cloud_deskewed' if lio and depth_source == 'lio' else cloud_topic)"/>
    <param name="deskew" value="$(eval 'imu' if depth_source == 'imu' else 'none')"/>
    <param name="imu_topic" value="$(arg imu_topic)"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="lidar_in_imu_z" value="$(eval float(lidar_z) - 0.15)"/>
  </node>

  <node pkg="lidar_active_slam" type="occupancy_node" name="occupancy_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(find lidar_active_slam)/config/occupancy.yaml"/>
    <param name="map_frame" value="odom"/>
    <param name="pose_source" value="tf" unless="$(arg lio)"/>
    <param name="cloud_topic" value="$(arg cloud_topic)" unless="$(arg lio)"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="sensor_offset_x" value="$(arg lidar_x)"/>
    <param name="sensor_offset_y" value="$(arg lidar_y)"/>
    <param name="sensor_offset_z" value="$(arg lidar_z)"/>
    <param name="explorable_area_param" value=""/>
    <param name="map_save_path" value="$(arg output_dir)/occupancy_map.yaml"/>
    <param name="octomap_save_path" value="$(arg output_dir)/map.bt"/>
  </node>

  <group if="$(eval planner == 'policy')">
    <node pkg="lidar_active_slam" type="policy_node" name="policy_node"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="screen">
      <rosparam command="load" file="$(find lidar_active_slam)/config/policy.yaml"/>
      <param name="model_card" value="$(find lidar_active_slam)/models/$(arg model).yaml"/>
      <param name="weights" value="$(arg weights)"/>
      <param name="max_linear_speed" value="$(arg max_speed)"/>
      <param name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
      <param name="cloud_topic" value="$(arg cloud_topic)"/>
      <param name="guide_topic" value="/frontier_node/plan"/>
      <param name="odometry_topic" value="$(arg odometry_topic)"/>
      <!-- The LiDAR's mount: the safety filter, the mask, the bearing guide and the people guard. -->
      <param name="safety_sensor_offset_x" value="$(arg lidar_x)"/>
      <param name="safety_sensor_offset_y" value="$(arg lidar_y)"/>
      <param name="safety_sensor_offset_z" value="$(arg lidar_z)"/>
    </node>
    <node pkg="lidar_active_slam" type="frontier_node" name="frontier_node" if="$(arg guide)"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="screen">
      <rosparam command="load" file="$(find lidar_active_slam)/config/frontier.yaml"/>
      <param name="odometry_topic" value="$(arg odometry_topic)"/>
      <param name="cloud_topic" value="$(arg cloud_topic)"/>
      <param name="max_linear_speed" value="$(arg max_speed)"/>
      <param name="drive" value="false"/>
      <param name="sensor_offset_x" value="$(arg lidar_x)"/>
      <param name="sensor_offset_y" value="$(arg lidar_y)"/>
      <param name="sensor_offset_z" value="$(arg lidar_z)"/>
    </node>
  </group>
  <group if="$(eval planner == 'frontier')">
    <node pkg="lidar_active_slam" type="frontier_node" name="frontier_node"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="screen">
      <rosparam command="load" file="$(find lidar_active_slam)/config/frontier.yaml"/>
      <param name="odometry_topic" value="$(arg odometry_topic)"/>
      <param name="cloud_topic" value="$(arg cloud_topic)"/>
      <param name="max_linear_speed" value="$(arg max_speed)"/>
      <param name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
      <param name="sensor_offset_x" value="$(arg lidar_x)"/>
      <param name="sensor_offset_y" value="$(arg lidar_y)"/>
      <param name="sensor_offset_z" value="$(arg lidar_z)"/>
    </node>
  </group>

  <node pkg="lidar_active_slam" type="monitor_node" name="monitor_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="screen">
    <rosparam command="load" file="$(find lidar_active_slam)/config/monitor.yaml"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="collision_topic" value=""/>
    <param name="output_dir" value="$(arg output_dir)"/>
  </node>

  <node pkg="lidar_active_slam" type="decision_marker_node" name="decision_marker_node"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
        if="$(eval planner == 'policy')"/>
  <node pkg="rviz" type="rviz" name="rviz" if="$(arg rviz)"
        args="-d $(find lidar_active_slam)/config/active_slam.rviz"/>
</launch>
