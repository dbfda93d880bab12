<?xml version="1.0"?>
<!-- AgileX Scout-mini with a Velodyne VLP-16 and an IMU; the mounts match config/sim.yaml.
     base_link lies on the ground under the body centre (REP-105 footprint convention). -->
<robot name="scout_mini">
  <material name="grey"><color rgba="0.3 0.3 0.3 1.0"/></material>
  <material name="black"><color rgba="0.05 0.05 0.05 1.0"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.1325"/>
      <geometry><box size="0.612 0.580 0.225"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1325"/>
      <geometry><box size="0.612 0.580 0.225"/></geometry>
    </collision>
  </link>

  <link name="velodyne">
    <visual>
      <origin xyz="0 0 -0.0377"/>
      <geometry><cylinder radius="0.0516" length="0.0717"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="velodyne_joint" type="fixed">
    <parent link="base_link"/>
    <child link="velodyne"/>
    <origin xyz="0 0 0.32" rpy="0 0 0"/>
  </joint>

  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
</robot>
