# Message conversions and parameter loading: the only library that sees ROS types (yaml-cpp is
# found by cmake/common.cmake).
add_library(las_ros src/ros/point_cloud_conversion.cpp src/ros/image_conversion.cpp
                    src/ros/param_reader.cpp src/ros/encoding_params.cpp
                    src/ros/cloud_conversion_params.cpp)
las_module(las_ros DEPENDS las_encoding ${catkin_LIBRARIES} yaml-cpp)
add_dependencies(las_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(depth_image_node src/nodes/depth_image_node.cpp)
# las_ros_lio (cmake/lio.cmake): the IMU de-skew of the raw sweep (deskew: imu).
target_link_libraries(depth_image_node las_ros_lio)
las_strict_warnings(depth_image_node)

install(TARGETS las_common las_encoding las_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS depth_image_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)

  las_add_gtest(ros_point_cloud_conversion_test
    SOURCES test/ros/point_cloud_conversion_test.cpp DEPENDS las_ros)
  las_add_gtest(ros_yaw_quaternion_test SOURCES test/ros/yaw_quaternion_test.cpp DEPENDS las_ros)
  las_add_gtest(ros_shipped_config_test
    SOURCES test/ros/shipped_config_test.cpp DEPENDS las_ros)
  las_add_gtest(ros_image_conversion_test
    SOURCES test/ros/image_conversion_test.cpp DEPENDS las_ros)

  add_rostest_gtest(depth_image_node_rostest test/encoding/depth_image_node.test
                    test/encoding/depth_image_node_rostest.cpp)
  target_link_libraries(depth_image_node_rostest las_ros ${GTEST_LIBRARIES})
  las_strict_warnings(depth_image_node_rostest)
  add_dependencies(depth_image_node_rostest depth_image_node)

  roslaunch_add_file_check(launch)
endif()
