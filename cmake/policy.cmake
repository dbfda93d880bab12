# The D3QN policy: observation stacks, action selection with beta-consistency (eq. 7), the
# stop-when-blind controller, and policy_node.
add_library(las_policy src/policy/observation_stack.cpp src/policy/beta_consistency.cpp
                       src/policy/policy.cpp src/policy/policy_controller.cpp)
las_module(las_policy DEPENDS las_nn)

add_library(las_ros_policy src/ros/policy_params.cpp src/ros/guide_conversion.cpp)
las_module(las_ros_policy DEPENDS las_policy las_ros las_ros_exploration)
add_dependencies(las_ros_policy ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(policy_node src/nodes/policy_node.cpp)
target_link_libraries(policy_node las_ros_policy)
add_dependencies(policy_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(policy_node)

install(TARGETS las_policy las_ros_policy policy_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

las_add_gtest(policy_beta_consistency_test SOURCES test/policy/beta_consistency_test.cpp
              DEPENDS las_policy)
las_add_gtest(policy_policy_test SOURCES test/policy/policy_test.cpp DEPENDS las_policy)
las_add_gtest(policy_frame_stack_test SOURCES test/policy/frame_stack_test.cpp DEPENDS las_policy)
las_add_gtest(policy_frame_stack_allocation_test
              SOURCES test/policy/frame_stack_allocation_test.cpp DEPENDS las_policy)
if(CATKIN_ENABLE_TESTING)
  las_add_gtest(ros_policy_config_test SOURCES test/ros/policy_config_test.cpp
                DEPENDS las_ros_policy)
  las_add_gtest(ros_guide_conversion_test SOURCES test/ros/guide_conversion_test.cpp
                DEPENDS las_ros_policy)
  add_rostest_gtest(policy_node_rostest test/policy/policy_node.test
                    test/policy/policy_node_rostest.cpp)
  target_link_libraries(policy_node_rostest las_ros_policy ${GTEST_LIBRARIES})
  add_dependencies(policy_node_rostest policy_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(policy_node_rostest)
  add_rostest_gtest(policy_node_faults_rostest test/policy/policy_node_faults.test
                    test/policy/policy_node_faults_rostest.cpp)
  target_link_libraries(policy_node_faults_rostest las_ros_policy ${GTEST_LIBRARIES})
  add_dependencies(policy_node_faults_rostest policy_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(policy_node_faults_rostest)
  add_rostest_gtest(policy_node_guide_rostest test/policy/policy_node_guide.test
                    test/policy/policy_node_guide_rostest.cpp)
  target_link_libraries(policy_node_guide_rostest las_ros_policy ${GTEST_LIBRARIES})
  add_dependencies(policy_node_guide_rostest policy_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(policy_node_guide_rostest)
  add_rostest(test/policy/policy_node_guide_bearing.test DEPENDENCIES policy_node_guide_rostest)
endif()
