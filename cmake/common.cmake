las_add_module(common SOURCES src/common/box_room_scan.cpp)

las_add_gtest(common_box_room_scan_test SOURCES test/common/box_room_scan_test.cpp
              DEPENDS las_common)
