# Run metrics and the exploration map picture; frontier exploration joins this module later.

include_directories(SYSTEM ${OpenCV_INCLUDE_DIRS})
add_library(las_exploration src/exploration/run_record.cpp src/exploration/map_picture.cpp)
las_module(las_exploration DEPENDS nlohmann_json::nlohmann_json ${OpenCV_LIBS})

las_add_gtest(exploration_run_record_test SOURCES test/exploration/run_record_test.cpp
              DEPENDS las_exploration)
las_add_gtest(exploration_map_picture_test SOURCES test/exploration/map_picture_test.cpp
              DEPENDS las_exploration)

install(TARGETS las_exploration
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

add_library(las_ros_exploration src/ros/monitor_params.cpp)
las_module(las_ros_exploration DEPENDS las_exploration las_ros)

add_executable(monitor_node src/nodes/monitor_node.cpp)
target_link_libraries(monitor_node las_ros_exploration)
add_dependencies(monitor_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(monitor_node)
install(TARGETS las_ros_exploration monitor_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  las_add_gtest(ros_monitor_config_test SOURCES test/ros/monitor_config_test.cpp
                DEPENDS las_ros_exploration)
endif()

if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(monitor_node_rostest test/exploration/monitor_node.test
                    test/exploration/monitor_node_rostest.cpp)
  target_link_libraries(monitor_node_rostest ${catkin_LIBRARIES} nlohmann_json::nlohmann_json
                        ${GTEST_LIBRARIES})
  add_dependencies(monitor_node_rostest monitor_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(monitor_node_rostest)
endif()
