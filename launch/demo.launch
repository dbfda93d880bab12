<launch>
  <!-- What `make demo` runs: launch/sim_explore.launch on the 22 x 22 m procedural world of seed 3, headless,
       ending at rho >= 0.9 or after duration s of sim time. Kept for old commands; prefer
       sim_explore.launch, which takes every argument. -->
  <arg name="output_dir" default="$(env HOME)/.ros/active_slam_demo"/>
  <arg name="duration" default="240.0"/>
  <arg name="world_size" default="22.0"/>
  <arg name="world_seed" default="3"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="model" default="trained_guided"/>
  <arg name="planner" default="policy"/>
  <arg name="guide" default="true"/>  <!-- planner policy: frontier_node as a guided card's guide -->
  <include file="$(find lidar_active_slam)/launch/sim_explore.launch">
    <arg name="output_dir" value="$(arg output_dir)"/>
    <arg name="time_limit" value="$(arg duration)"/>
    <arg name="stop_at_success" value="true"/>
    <arg name="world_size" value="$(arg world_size)"/>
    <arg name="world_seed" value="$(arg world_seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="guide" value="$(arg guide)"/>
  </include>
</launch>
