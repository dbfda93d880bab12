<?xml version="1.0"?>
<package format="3">
  <name>lidar_active_slam</name>
  <version>0.1.0</version>
  <description>
    LiDAR-based end-to-end active SLAM: SE2LIO-style LiDAR-inertial odometry, depth-image and
    occupancy-map encoding, and a hand-written CNN/NoisyNet D3QN policy that explores and maps a
    large unknown place, with a Bullet simulator of a Scout-mini carrying a VLP-16.
  </description>
  <maintainer email="dev@lidar-active-slam.invalid">lidar_active_slam developers</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <depend>octomap</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>bullet</depend>
  <depend>libembree-dev</depend>
  <depend>sdformat</depend>
  <depend>console_bridge</depend>
  <depend>assimp</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>

  <build_depend>libpcl-all-dev</build_depend>
  <build_depend>libopencv-dev</build_depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>benchmark</build_depend>
  <build_depend>libceres-dev</build_depend>
  <depend>rosbag</depend>

  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>gtest</test_depend>
  <!-- make bench only: the PyTorch reference of the nn engine's training update -->
  <test_depend>python3-torch</test_depend>
  <test_depend>libopenblas0-pthread</test_depend>
</package>
