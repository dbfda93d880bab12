add_library(las_common src/common/box_room_scan.cpp src/common/atomic_file.cpp
                       src/common/input_watch.cpp src/common/latency_breakdown.cpp)
las_module(las_common)

las_add_gtest(common_box_room_scan_test SOURCES test/common/box_room_scan_test.cpp
              DEPENDS las_common)
las_add_gtest(common_atomic_file_test SOURCES test/common/atomic_file_test.cpp DEPENDS las_common)
las_add_gtest(common_input_watch_test SOURCES test/common/input_watch_test.cpp DEPENDS las_common)
las_add_gtest(common_latency_breakdown_test SOURCES test/common/latency_breakdown_test.cpp DEPENDS las_common)
