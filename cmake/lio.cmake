# LiDAR-inertial odometry (issue 8): preprocessing, LOAM features, IMU preintegration, de-skew,
# Ceres factors, sliding-window estimator, voxel-hash local map. ROS-free.
find_package(Ceres 2.1 REQUIRED)

add_library(las_lio
  src/lio/deskew.cpp
  src/lio/factors/ground_factor.cpp
  src/lio/factors/imu_factor.cpp
  src/lio/factors/point_to_line_factor.cpp
  src/lio/factors/point_to_plane_factor.cpp
  src/lio/factors/scan_factor.cpp
  src/lio/factors/speed_bias_prior_factor.cpp
  src/lio/feature_extractor.cpp
  src/lio/imu_deskew.cpp
  src/lio/imu_preintegration.cpp
  src/lio/lio_config.cpp
  src/lio/lio_estimator.cpp
  src/lio/point_files.cpp
  src/lio/pose_manifold.cpp
  src/lio/preprocessor.cpp
  src/lio/scan_matcher.cpp
  src/lio/trajectory.cpp
  src/lio/voxel_map.cpp)
las_module(las_lio DEPENDS las_common Ceres::ceres)

install(TARGETS las_lio
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

foreach(name factors imu_preintegration preprocessor deskew imu_deskew registration estimator
             trajectory point_files voxel_map)
  las_add_gtest(lio_${name}_test SOURCES test/lio/${name}_test.cpp DEPENDS las_lio)
endforeach()

# The reference odometry of the accuracy comparison: PCL's GICP, scan to local map.
find_package(PCL REQUIRED COMPONENTS common filters kdtree registration search)
add_library(las_lio_reference src/lio/gicp_odometry.cpp)
target_include_directories(las_lio_reference SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(las_lio_reference PRIVATE ${PCL_DEFINITIONS})
las_module(las_lio_reference DEPENDS ${PCL_LIBRARIES})
# PCL's registration templates trip GCC 12's array-bounds analysis inside PCL's own code.
target_compile_options(las_lio_reference PRIVATE -Wno-array-bounds)

# ROS side: parameters and conversions of lio_node, the node, the tools.
find_package(rosbag REQUIRED)
add_library(las_ros_lio src/ros/lio_params.cpp)
las_module(las_ros_lio DEPENDS las_ros las_lio ${catkin_LIBRARIES})
add_dependencies(las_ros_lio ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(lio_node src/nodes/lio_node.cpp)
target_link_libraries(lio_node las_ros_lio)
las_strict_warnings(lio_node)

add_executable(lio_offline src/tools/lio_offline.cpp)
target_include_directories(lio_offline SYSTEM PRIVATE ${rosbag_INCLUDE_DIRS})
target_link_libraries(lio_offline las_ros_lio las_lio_reference ${rosbag_LIBRARIES}
                      nlohmann_json::nlohmann_json)
las_strict_warnings(lio_offline)

add_executable(trajectory_eval src/tools/trajectory_eval.cpp)
target_link_libraries(trajectory_eval las_lio nlohmann_json::nlohmann_json)
las_strict_warnings(trajectory_eval)

install(TARGETS las_lio_reference las_ros_lio
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
add_executable(ply_to_kitti src/tools/ply_to_kitti.cpp)
target_link_libraries(ply_to_kitti las_lio)
las_strict_warnings(ply_to_kitti)

install(TARGETS lio_node lio_offline trajectory_eval ply_to_kitti
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  las_add_gtest(ros_lio_config_test SOURCES test/ros/lio_config_test.cpp DEPENDS las_ros_lio)
  add_rostest_gtest(lio_node_rostest test/lio/lio_node.test test/lio/lio_node_rostest.cpp)
  target_link_libraries(lio_node_rostest las_ros ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  add_dependencies(lio_node_rostest lio_node sim_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(lio_node_rostest)
endif()

# The evaluation drive: a route planner on the simulator's ground truth and the recorder.
add_library(las_sim_drive src/sim/drive_route.cpp)
las_module(las_sim_drive DEPENDS las_sim)
add_executable(record_sim_drive src/tools/record_sim_drive.cpp)
target_include_directories(record_sim_drive SYSTEM PRIVATE ${rosbag_INCLUDE_DIRS})
target_link_libraries(record_sim_drive las_sim_drive las_ros_sim ${rosbag_LIBRARIES})
las_strict_warnings(record_sim_drive)
install(TARGETS las_sim_drive
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS record_sim_drive RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(benchmark_FOUND)
  add_executable(lio_bench bench/lio_bench.cpp)
  target_link_libraries(lio_bench las_lio las_lio_reference las_sim_drive benchmark::benchmark)
  las_strict_warnings(lio_bench)
  install(TARGETS lio_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
