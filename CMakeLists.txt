cmake_minimum_required(VERSION 3.16)
project(lidar_active_slam)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS
  geometry_msgs
  message_generation
  nav_msgs
  roscpp
  rosgraph_msgs
  sensor_msgs
  std_msgs
  std_srvs
  tf2_ros
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
find_package(PCL REQUIRED COMPONENTS common)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn)
find_package(nlohmann_json REQUIRED)
find_package(benchmark QUIET)

add_message_files(FILES
  ExplorationStatus.msg
  PolicyDecision.msg
)
add_service_files(FILES
  ResetEpisode.srv
)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES las_common las_encoding las_ros las_sim las_ros_sim las_exploration las_mapping las_nn
            las_policy las_ros_policy las_ros_mapping las_ros_exploration las_lio
  CATKIN_DEPENDS geometry_msgs message_runtime nav_msgs roscpp rosgraph_msgs sensor_msgs std_msgs
                 std_srvs tf2_ros visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
include(cmake/strict_warnings.cmake)

# One file per module; each defines its library, nodes, tests and benchmarks.
include(cmake/common.cmake)
include(cmake/encoding.cmake)
include(cmake/nn.cmake)
include(cmake/ros.cmake)
include(cmake/sim.cmake)
include(cmake/exploration.cmake)
include(cmake/mapping.cmake)
include(cmake/policy.cmake)
include(cmake/learning.cmake)
include(cmake/fuzz.cmake)
include(cmake/lio.cmake)
include(cmake/system.cmake)
include(cmake/sanitize.cmake)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config models DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
