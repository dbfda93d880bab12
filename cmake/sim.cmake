# The Bullet simulator: world loaders, Scout-mini drive, VLP-16 ray casting (Embree), IMU,
# pedestrians, ground truth and the headless environment. ROS-free.
find_package(Bullet REQUIRED)
find_package(embree 3 REQUIRED)
find_package(sdformat12 REQUIRED)
find_package(assimp REQUIRED)

add_library(las_sim
  src/sim/chassis_motion.cpp
  src/sim/collision_world.cpp
  src/sim/environment.cpp
  src/sim/grid_visibility.cpp
  src/sim/ground_truth_map.cpp
  src/sim/block_layout.cpp
  src/sim/imu_model.cpp
  src/sim/lidar_ray_caster.cpp
  src/sim/map_image_world.cpp
  src/sim/mesh_loader.cpp
  src/sim/normal_sampler.cpp
  src/sim/pedestrians.cpp
  src/sim/procedural_world.cpp
  src/sim/ray_scene.cpp
  src/sim/scout_mini_drive.cpp
  src/sim/sdf_world_loader.cpp
  src/sim/sdf_world_writer.cpp
  src/sim/sim_config.cpp
  src/sim/training_world.cpp
  src/sim/world.cpp
  src/sim/world_source.cpp)
las_module(las_sim DEPENDS las_common)
target_include_directories(las_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(las_sim PRIVATE ${BULLET_DEFINITIONS})
target_link_libraries(las_sim PRIVATE ${BULLET_LIBRARIES} embree sdformat12::sdformat12 console_bridge
                                      ${ASSIMP_LIBRARIES} yaml-cpp ${OpenCV_LIBS})
# GCC 12 with -fsanitize=address reports maybe-uninitialized inside libstdc++'s <regex>, which
# libsdformat's headers include (a false positive of GCC, not our code): this one file, that build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  set_source_files_properties(src/sim/sdf_world_loader.cpp PROPERTIES
                              COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

foreach(name block_layout chassis collision_world drive environment ground_truth imu lidar
             map_image normal_sampler pedestrians
             procedural sdf_world sdf_world_writer training_world eval_worlds world_source)
  las_add_gtest(sim_${name}_test SOURCES test/sim/${name}_test.cpp DEPENDS las_sim)
endforeach()
if(TARGET sim_eval_worlds_test)
  target_link_libraries(sim_eval_worlds_test yaml-cpp)
endif()

if(benchmark_FOUND)
  add_executable(sim_bench bench/sim_bench.cpp)
  target_include_directories(sim_bench SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
  target_link_libraries(sim_bench las_sim benchmark::benchmark)
  las_strict_warnings(sim_bench)
  install(TARGETS sim_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

install(TARGETS las_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ROS side: parameters and message conversions of the simulator, and sim_node.
add_library(las_ros_sim src/ros/sim_params.cpp src/ros/sim_conversions.cpp)
las_module(las_ros_sim DEPENDS las_sim las_ros ${catkin_LIBRARIES})
add_dependencies(las_ros_sim ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(sim_node src/nodes/sim_node.cpp)
target_link_libraries(sim_node las_ros_sim)
add_dependencies(sim_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
las_strict_warnings(sim_node)
install(TARGETS las_ros_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS sim_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  las_add_gtest(ros_sim_config_test SOURCES test/ros/sim_config_test.cpp DEPENDS las_ros_sim)
  add_rostest_gtest(sim_node_rostest test/sim/sim_node.test test/sim/sim_node_rostest.cpp)
  target_link_libraries(sim_node_rostest las_ros_sim ${GTEST_LIBRARIES})
  add_dependencies(sim_node_rostest sim_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(sim_node_rostest)
endif()

add_executable(sim_world_tool src/tools/sim_world_tool.cpp)
target_link_libraries(sim_world_tool las_sim)
las_strict_warnings(sim_world_tool)
install(TARGETS sim_world_tool RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(eval_worlds_tool src/tools/eval_worlds_tool.cpp)
target_link_libraries(eval_worlds_tool las_sim)
las_strict_warnings(eval_worlds_tool)
install(TARGETS eval_worlds_tool RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
