# Occupancy mapping (issue 4): tiled 2D log-odds grid, 3D -> 2D projection, local map, entropy,
# OctoMap wrapper, map_server I/O. ROS-free.
# yaml-cpp is found by cmake/common.cmake, included before this file.
find_package(octomap REQUIRED)
find_package(Threads REQUIRED)

add_library(las_mapping
  src/mapping/cell_entropy.cpp
  src/mapping/exploration.cpp
  src/mapping/local_map.cpp
  src/mapping/map_server_io.cpp
  src/mapping/occupancy_grid.cpp
  src/mapping/occupancy_mapper.cpp
  src/mapping/octomap_3d.cpp
  src/mapping/octomap_worker.cpp
  src/mapping/pose_jump_guard.cpp
  src/mapping/reference_insertion.cpp
  src/mapping/scan_classifier.cpp
  src/mapping/scan_inserter.cpp)
target_include_directories(las_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
las_module(las_mapping DEPENDS las_common ${OCTOMAP_LIBRARIES} yaml-cpp Threads::Threads)

install(TARGETS las_mapping
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

foreach(name occupancy_grid scan_inserter local_map exploration map_server_io octomap_3d
             octomap_worker pose_jump_guard occupancy_mapper)
  las_add_gtest(mapping_${name}_test SOURCES test/mapping/${name}_test.cpp DEPENDS las_mapping)
endforeach()
if(TARGET mapping_octomap_3d_test)
  target_include_directories(mapping_octomap_3d_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()

if(benchmark_FOUND)
  add_executable(mapping_bench bench/mapping_bench.cpp)
  target_include_directories(mapping_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(mapping_bench las_mapping ${OCTOMAP_LIBRARIES} benchmark::benchmark)
  las_strict_warnings(mapping_bench)
  install(TARGETS mapping_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# ROS side: message conversions and parameters of occupancy_node, the node, its tests.
add_library(las_ros_mapping src/ros/occupancy_conversion.cpp src/ros/occupancy_params.cpp)
las_module(las_ros_mapping DEPENDS las_ros las_mapping ${catkin_LIBRARIES})
add_dependencies(las_ros_mapping ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(occupancy_node src/nodes/occupancy_node.cpp)
target_link_libraries(occupancy_node las_ros_mapping)
las_strict_warnings(occupancy_node)

install(TARGETS las_ros_mapping
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS occupancy_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  las_add_gtest(ros_occupancy_config_test
    SOURCES test/ros/occupancy_config_test.cpp DEPENDS las_ros_mapping)
  las_add_gtest(ros_occupancy_conversion_test
    SOURCES test/ros/occupancy_conversion_test.cpp DEPENDS las_ros_mapping)

  add_rostest_gtest(occupancy_node_rostest test/mapping/occupancy_node.test
                    test/mapping/occupancy_node_rostest.cpp)
  target_link_libraries(occupancy_node_rostest las_ros_mapping ${GTEST_LIBRARIES})
  las_strict_warnings(occupancy_node_rostest)
  add_dependencies(occupancy_node_rostest occupancy_node)

  add_rostest_gtest(occupancy_node_respawn_rostest test/mapping/occupancy_node_respawn.test
                    test/mapping/occupancy_node_respawn_rostest.cpp)
  target_link_libraries(occupancy_node_respawn_rostest las_ros_mapping ${GTEST_LIBRARIES})
  las_strict_warnings(occupancy_node_respawn_rostest)
  add_dependencies(occupancy_node_respawn_rostest occupancy_node)

  add_rostest_gtest(occupancy_node_tf_rostest test/mapping/occupancy_node_tf.test
                    test/mapping/occupancy_node_tf_rostest.cpp)
  target_link_libraries(occupancy_node_tf_rostest las_ros_mapping ${GTEST_LIBRARIES})
  las_strict_warnings(occupancy_node_tf_rostest)
  add_dependencies(occupancy_node_tf_rostest occupancy_node)
endif()
