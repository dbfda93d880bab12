# Occupancy mapping (issue 4): tiled 2D log-odds grid, 3D -> 2D projection, local map, entropy,
# OctoMap wrapper, map_server I/O. ROS-free.
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(las_mapping
  src/mapping/cell_entropy.cpp
  src/mapping/exploration.cpp
  src/mapping/local_map.cpp
  src/mapping/map_server_io.cpp
  src/mapping/occupancy_grid.cpp
  src/mapping/occupancy_mapper.cpp
  src/mapping/octomap_3d.cpp
  src/mapping/pose_jump_guard.cpp
  src/mapping/reference_insertion.cpp
  src/mapping/scan_classifier.cpp
  src/mapping/scan_inserter.cpp)
target_include_directories(las_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
las_module(las_mapping DEPENDS las_common ${OCTOMAP_LIBRARIES} yaml-cpp)

install(TARGETS las_mapping
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

foreach(name occupancy_grid scan_inserter local_map exploration map_server_io octomap_3d
             pose_jump_guard occupancy_mapper)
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
