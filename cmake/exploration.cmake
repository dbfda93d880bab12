# Run metrics, the exploration map picture and the nearest-frontier explorer (planning grid,
# frontier planner, path follower, explorer state machine).

include_directories(SYSTEM ${OpenCV_INCLUDE_DIRS})
add_library(las_exploration src/exploration/run_record.cpp src/exploration/map_picture.cpp
  src/exploration/safety_filter.cpp src/exploration/action_mask.cpp
  src/exploration/planning_grid.cpp src/exploration/frontier_planner.cpp
  src/exploration/path_follower.cpp src/exploration/moving_obstacles.cpp
  src/exploration/frontier_explorer.cpp src/exploration/frontier_guide.cpp
  src/exploration/run_plot.cpp src/exploration/tum_trajectory.cpp
  src/exploration/tum_stream.cpp src/exploration/stall_watch.cpp
  src/exploration/people_guard.cpp)
las_module(las_exploration DEPENDS las_common las_mapping nlohmann_json::nlohmann_json ${OpenCV_LIBS})

las_add_gtest(exploration_run_record_test SOURCES test/exploration/run_record_test.cpp
              DEPENDS las_exploration)
las_add_gtest(exploration_safety_filter_test SOURCES test/exploration/safety_filter_test.cpp
              DEPENDS las_exploration)
las_add_gtest(exploration_people_guard_test SOURCES test/exploration/people_guard_test.cpp
              DEPENDS las_exploration)
las_add_gtest(exploration_action_mask_test SOURCES test/exploration/action_mask_test.cpp
              DEPENDS las_exploration)
las_add_gtest(exploration_tum_trajectory_test SOURCES test/exploration/tum_trajectory_test.cpp
              DEPENDS las_exploration)
las_add_gtest(exploration_tum_stream_test SOURCES test/exploration/tum_stream_test.cpp
              DEPENDS las_exploration)
las_add_gtest(exploration_map_picture_test SOURCES test/exploration/map_picture_test.cpp
              DEPENDS las_exploration)
foreach(name planning_grid frontier_planner path_follower moving_obstacles frontier_explorer
             frontier_guide)
  las_add_gtest(exploration_${name}_test SOURCES test/exploration/${name}_test.cpp
                DEPENDS las_exploration)
endforeach()

# The headless evaluation (simulator + mapper + explorer) and the evaluate tool.
add_library(las_evaluation src/exploration/headless_exploration.cpp
                           src/exploration/policy_agent.cpp)
las_module(las_evaluation DEPENDS las_exploration las_sim las_mapping las_policy las_encoding
           las_lio)

if(benchmark_FOUND)
  add_executable(exploration_bench bench/exploration_bench.cpp)
  target_link_libraries(exploration_bench las_evaluation benchmark::benchmark)
  target_compile_definitions(exploration_bench PRIVATE LAS_SOURCE_DIR="${LAS_REAL_SOURCE_DIR}")
  las_strict_warnings(exploration_bench)
  install(TARGETS exploration_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
las_add_gtest(exploration_headless_exploration_test
              SOURCES test/exploration/headless_exploration_test.cpp DEPENDS las_evaluation)

install(TARGETS las_exploration las_evaluation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

add_library(las_ros_exploration src/ros/monitor_params.cpp src/ros/frontier_params.cpp
                                src/ros/safety_params.cpp)
las_module(las_ros_exploration DEPENDS las_exploration las_ros)

add_executable(monitor_node src/nodes/monitor_node.cpp)
target_link_libraries(monitor_node las_ros_exploration)
add_dependencies(monitor_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(monitor_node)

# evaluate reads frontier_node's parameter files (--frontier-config), hence las_ros_exploration.
add_executable(evaluate src/tools/evaluate.cpp)
target_link_libraries(evaluate las_evaluation las_ros_exploration yaml-cpp)
las_strict_warnings(evaluate)
target_compile_definitions(evaluate PRIVATE LAS_SOURCE_DIR="${LAS_REAL_SOURCE_DIR}")
install(TARGETS evaluate RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(frontier_node src/nodes/frontier_node.cpp)
target_link_libraries(frontier_node las_ros_exploration)
add_dependencies(frontier_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(frontier_node)
install(TARGETS frontier_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS las_ros_exploration monitor_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(safety_filter_node src/nodes/safety_filter_node.cpp)
target_link_libraries(safety_filter_node las_ros_exploration)
add_dependencies(safety_filter_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(safety_filter_node)
install(TARGETS safety_filter_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  las_add_gtest(ros_safety_config_test SOURCES test/ros/safety_config_test.cpp
                DEPENDS las_ros_exploration)
  las_add_gtest(ros_monitor_config_test SOURCES test/ros/monitor_config_test.cpp
                DEPENDS las_ros_exploration)
  las_add_gtest(ros_frontier_config_test SOURCES test/ros/frontier_config_test.cpp
                DEPENDS las_ros_exploration)
endif()

if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(monitor_node_rostest test/exploration/monitor_node.test
                    test/exploration/monitor_node_rostest.cpp)
  target_link_libraries(monitor_node_rostest las_exploration ${catkin_LIBRARIES}
                        nlohmann_json::nlohmann_json ${GTEST_LIBRARIES})
  add_dependencies(monitor_node_rostest monitor_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(monitor_node_rostest)

  add_rostest_gtest(frontier_node_rostest test/exploration/frontier_node.test
                    test/exploration/frontier_node_rostest.cpp)
  target_link_libraries(frontier_node_rostest ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  add_dependencies(frontier_node_rostest frontier_node sim_node occupancy_node
                   ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(frontier_node_rostest)
  add_rostest_gtest(frontier_node_faults_rostest test/exploration/frontier_node_faults.test
                    test/exploration/frontier_node_faults_rostest.cpp)
  target_link_libraries(frontier_node_faults_rostest las_ros ${GTEST_LIBRARIES})
  add_dependencies(frontier_node_faults_rostest frontier_node)
  las_strict_warnings(frontier_node_faults_rostest)
  add_rostest_gtest(frontier_node_guide_rostest test/exploration/frontier_node_guide.test
                    test/exploration/frontier_node_guide_rostest.cpp)
  target_link_libraries(frontier_node_guide_rostest las_ros ${GTEST_LIBRARIES})
  add_dependencies(frontier_node_guide_rostest frontier_node)
  las_strict_warnings(frontier_node_guide_rostest)
  add_rostest_gtest(safety_filter_node_rostest test/exploration/safety_filter_node.test
                    test/exploration/safety_filter_node_rostest.cpp)
  target_link_libraries(safety_filter_node_rostest las_ros ${GTEST_LIBRARIES})
  add_dependencies(safety_filter_node_rostest safety_filter_node)
  las_strict_warnings(safety_filter_node_rostest)
endif()
