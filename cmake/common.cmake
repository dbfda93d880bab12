add_library(las_common src/common/box_room_scan.cpp)
las_module(las_common)

las_add_gtest(common_box_room_scan_test SOURCES test/common/box_room_scan_test.cpp
              DEPENDS las_common)
