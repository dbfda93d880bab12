# The nodes that tie the stack together: the fixed frames (and the ground-truth odometry stand-in)
# and the latency probe of the running stack.
add_executable(frames_node src/nodes/frames_node.cpp)
target_link_libraries(frames_node las_common ${catkin_LIBRARIES})
add_dependencies(frames_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(frames_node)

add_executable(latency_probe_node src/nodes/latency_probe_node.cpp)
target_link_libraries(latency_probe_node las_common ${catkin_LIBRARIES})
add_dependencies(latency_probe_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(latency_probe_node)

install(TARGETS frames_node latency_probe_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(decision_marker_node src/nodes/decision_marker_node.cpp)
target_link_libraries(decision_marker_node ${catkin_LIBRARIES})
add_dependencies(decision_marker_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(decision_marker_node)
install(TARGETS decision_marker_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Injected faults (malformed bursts, time going back) against each node, one .test per node.
  add_rostest_gtest(node_faults_rostest test/system/node_faults_depth_image.test
                    test/system/node_faults_rostest.cpp)
  target_link_libraries(node_faults_rostest las_ros ${GTEST_LIBRARIES})
  add_dependencies(node_faults_rostest depth_image_node lio_node occupancy_node monitor_node
                   safety_filter_node frames_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(node_faults_rostest)
  foreach(node lio occupancy monitor safety_filter frames)
    add_rostest(test/system/node_faults_${node}.test DEPENDENCIES node_faults_rostest)
  endforeach()
  add_rostest(test/system/shadow_mode.test)
  add_rostest(test/system/full_stack.test)
  # Each node of the stack killed in turn and respawned by roslaunch.
  add_rostest(test/system/respawn.test)
  add_rostest(test/system/respawn_policy.test)
endif()
