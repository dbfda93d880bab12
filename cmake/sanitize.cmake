# What makes the builds fit in CI: the sanitized workspace (make test SANITIZE=1, scripts/build.sh)
# and, in the Release one, the test sources.
option(LAS_SANITIZE "the ASan + UBSan workspace (scripts/build.sh sets it)" OFF)
option(LAS_UNITY_BUILD "compile each library module a batch of sources to one object" OFF)

if(LAS_SANITIZE)
  # The test sources at -O0: half their compile time under the sanitizers (clang-14, a test 2.9 s
  # of CPU against 7.0 s at -O1), while the libraries and nodes they exercise stay at -O1. A
  # source with its own COMPILE_OPTIONS is also left out of unity batches.
  # Except the tests whose own code is the heavy part: PlanningGrid's naive twin run on random
  # maps (at -O0 one case took 164 s of wall time at load 14), the chassis test's search of every
  # ramp plateau for shapes, and the LIO estimator test's synthetic drive (its ground truth
  # integrated at 0.1 ms, its sweeps cast ray by ray in test/lio/synthetic_drive.hpp).
  file(GLOB_RECURSE las_test_sources FOLLOW_SYMLINKS ${PROJECT_SOURCE_DIR}/test/*.cpp)
  list(REMOVE_ITEM las_test_sources ${PROJECT_SOURCE_DIR}/test/exploration/planning_grid_test.cpp
       ${PROJECT_SOURCE_DIR}/test/sim/chassis_test.cpp ${PROJECT_SOURCE_DIR}/test/lio/estimator_test.cpp)
  set_source_files_properties(${las_test_sources} PROPERTIES COMPILE_OPTIONS -O0)
elseif(CMAKE_BUILD_TYPE STREQUAL "Release")
  # The Release workspace's test sources at -O1 (after -O3, so it wins); the libraries, nodes and
  # tools they test stay at -O3. A test object compiles in 20-40 % less CPU time (GCC 12,
  # 2026-12-18: layers_test 5.27 -> 3.12 s, frontier_explorer_test 4.22 -> 3.09 s,
  # policy_config_test 4.25 -> 3.38 s), which is what the cold `.ci/run` needed to fit its 30
  # minutes; the tests' own loops (naive twins, synthetic drives) stay compiled with optimisation.
  # Not the two that replace operator new to count allocations: at -O1 GCC 12 takes their
  # malloc-backed operator new and free-backed delete for a mismatch (-Wmismatched-new-delete, an
  # error here; a fresh clone, 2026-12-18 20:20); at -O3 it does not.
  file(GLOB_RECURSE las_test_sources FOLLOW_SYMLINKS ${PROJECT_SOURCE_DIR}/test/*.cpp)
  list(REMOVE_ITEM las_test_sources ${PROJECT_SOURCE_DIR}/test/nn/allocation_test.cpp
       ${PROJECT_SOURCE_DIR}/test/policy/frame_stack_allocation_test.cpp)
  set_source_files_properties(${las_test_sources} PROPERTIES COMPILE_OPTIONS -O1)
endif()

if(LAS_UNITY_BUILD)
  # Sources that define a file-local name another source of the same library defines too: each is
  # compiled on its own rather than renamed.
  set(las_unity_skip
    src/common/map_server_io.cpp            # fail (atomic_file.cpp)
    src/exploration/map_picture.cpp         # kFree, kUnknown, kOccupied (PlanningGrid's, -Wshadow)
    src/exploration/safety_filter.cpp       # kStill (action_mask.cpp), kPi (frontier_explorer.cpp)
    src/mapping/scan_inserter.cpp           # cellOf (reference_insertion.cpp)
    src/ros/point_cloud_conversion.cpp)     # typeName (param_reader.cpp)
  set_source_files_properties(${las_unity_skip} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
