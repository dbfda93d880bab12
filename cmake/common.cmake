find_package(yaml-cpp REQUIRED)
add_library(las_common src/common/box_room_scan.cpp src/common/atomic_file.cpp
                       src/common/input_watch.cpp src/common/latency_breakdown.cpp
                       src/common/map_server_io.cpp)
las_module(las_common)
# The map_server reader: YAML, and images other than binary PGM through OpenCV.
target_include_directories(las_common SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(las_common PRIVATE yaml-cpp ${OpenCV_LIBS})

las_add_gtest(common_box_room_scan_test SOURCES test/common/box_room_scan_test.cpp
              DEPENDS las_common)
las_add_gtest(common_atomic_file_test SOURCES test/common/atomic_file_test.cpp DEPENDS las_common)
las_add_gtest(common_map_server_io_test SOURCES test/common/map_server_io_test.cpp
              DEPENDS las_common yaml-cpp ${OpenCV_LIBS})
if(TARGET common_map_server_io_test)
  target_include_directories(common_map_server_io_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
las_add_gtest(common_input_watch_test SOURCES test/common/input_watch_test.cpp DEPENDS las_common)
las_add_gtest(common_latency_breakdown_test SOURCES test/common/latency_breakdown_test.cpp DEPENDS las_common)
