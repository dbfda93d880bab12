# The hand-written CNN / NoisyNet engine: tensors, layers with plain reference twins, weight files.

add_library(las_nn src/nn/tensor.cpp src/nn/kernels.cpp src/nn/kernels_x86.cpp src/nn/layers.cpp src/nn/reference.cpp
                   src/nn/model_card.cpp src/nn/safetensors.cpp src/nn/dual_branch_network.cpp
                   src/nn/worker_pool.cpp src/nn/feature_network.cpp src/nn/adam.cpp src/nn/checkpoint.cpp)
las_module(las_nn DEPENDS las_common yaml-cpp)
# WorkerPool's threads; Threads::Threads comes from find_package(Threads) in cmake/mapping.cmake
# (one find_package per package, as catkin_lint wants; targets resolve when the build is generated).
target_link_libraries(las_nn PUBLIC Threads::Threads)
target_link_libraries(las_nn PRIVATE nlohmann_json::nlohmann_json)

add_executable(init_model src/tools/init_model.cpp)
target_link_libraries(init_model las_nn)
las_strict_warnings(init_model)
install(TARGETS las_nn init_model
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

las_add_gtest(nn_layers_test SOURCES test/nn/layers_test.cpp DEPENDS las_nn)
las_add_gtest(nn_weights_test SOURCES test/nn/weights_test.cpp DEPENDS las_nn)
las_add_gtest(nn_network_test SOURCES test/nn/network_test.cpp DEPENDS las_nn)
las_add_gtest(nn_backward_test SOURCES test/nn/backward_test.cpp DEPENDS las_nn)
las_add_gtest(nn_training_test SOURCES test/nn/training_test.cpp DEPENDS las_nn)
las_add_gtest(nn_allocation_test SOURCES test/nn/allocation_test.cpp DEPENDS las_nn)
las_add_gtest(nn_opencv_crosscheck_test SOURCES test/nn/opencv_crosscheck_test.cpp
              test/nn/opencv_network.cpp DEPENDS las_nn ${OpenCV_LIBS})
if(TARGET nn_opencv_crosscheck_test)
  target_include_directories(nn_opencv_crosscheck_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()

if(benchmark_FOUND)
  add_executable(nn_bench bench/nn_bench.cpp test/nn/opencv_network.cpp)
  target_include_directories(nn_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(nn_bench las_nn ${OpenCV_LIBS} benchmark::benchmark)
  target_compile_definitions(nn_bench PRIVATE LAS_SOURCE_DIR="${LAS_REAL_SOURCE_DIR}")
  las_strict_warnings(nn_bench)
  install(TARGETS nn_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
