<launch>
  <!-- The D3QN policy: depth images + local maps in, /cmd_vel and decisions out. -->
  <arg name="model" default="trained_guided"/>  <!-- a card in models/: trained_guided (the trained policy, guided: needs guide:=true), trained_compact (the one before, no guide), compact (untrained) or paper -->
  <arg name="model_card" default="$(find lidar_active_slam)/models/$(arg model).yaml"/>
  <!-- The paper weights are generated, not shipped: init_model writes them (README, "Model cards": rosrun lidar_active_slam init_model). -->
  <arg name="weights" default=""/>
  <arg name="config" default="$(find lidar_active_slam)/config/policy.yaml"/>
  <!-- true: frontier_node beside it as the guide of a guided card (model compact_guided): it
       plans on /map and publishes its plan (drive: false, never /cmd_vel). -->
  <arg name="guide" default="true"/>
  <arg name="odometry_topic" default="/lio/odometry"/>  <!-- the guide's pose, in /map's frame -->
  <node pkg="lidar_active_slam" type="policy_node" name="policy_node" output="screen"
        required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="model_card" value="$(arg model_card)"/>
    <param name="weights" value="$(arg weights)"/>
    <param name="guide_topic" value="/frontier_node/plan"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
  </node>
  <node pkg="lidar_active_slam" type="frontier_node" name="frontier_node" output="screen"
        if="$(arg guide)">
    <rosparam command="load" file="$(find lidar_active_slam)/config/frontier.yaml"/>
    <param name="odometry_topic" value="$(arg odometry_topic)"/>
    <param name="drive" value="false"/>
  </node>
</launch>
