add_library(las_encoding src/encoding/depth_image.cpp src/encoding/depth_image_encoder.cpp
                         src/encoding/depth_image_view.cpp)
las_module(las_encoding DEPENDS las_common)
# sqrt without errno and selects of float arithmetic let GCC vectorise the projection loops; the
# results are the same IEEE values (no -ffast-math reassociation).
target_compile_options(las_encoding PRIVATE -fno-math-errno -fno-trapping-math)

las_add_gtest(encoding_depth_image_encoder_test
  SOURCES test/encoding/depth_image_encoder_test.cpp
  DEPENDS las_encoding)

if(benchmark_FOUND)
  add_executable(encoding_bench bench/encoding_bench.cpp)
  target_include_directories(encoding_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(encoding_bench las_encoding ${PCL_LIBRARIES} benchmark::benchmark)
  las_strict_warnings(encoding_bench)
  install(TARGETS encoding_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

add_executable(depth_image_demo src/tools/depth_image_demo.cpp)
target_include_directories(depth_image_demo SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(depth_image_demo las_encoding ${OpenCV_LIBS})
las_strict_warnings(depth_image_demo)
install(TARGETS depth_image_demo RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

las_add_gtest(encoding_depth_image_view_test SOURCES test/encoding/depth_image_view_test.cpp
              DEPENDS las_encoding)
