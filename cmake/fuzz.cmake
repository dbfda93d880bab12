# libFuzzer targets (make fuzz, scripts/fuzz.sh): one per parser of outside data, built only in
# the clang workspace build/ws-fuzz (-DLAS_FUZZ=ON), where every library is compiled with
# -fsanitize=fuzzer-no-link,address,undefined. Seeds: test/fuzz/corpus/<name>/.
# A new parser adds one line to las_fuzz_target below.
# In every other build each target's committed inputs (seed corpus and the regression inputs of
# fixed crashes, test/fuzz/regressions/<name>/) are replayed as a gtest, fuzz_replay_<name>; it
# needs FuzzedDataProvider.h, from Debian's libclang-rt-14-dev.
option(LAS_FUZZ "build the libFuzzer targets (clang only)" OFF)
find_path(LAS_FUZZED_DATA_PROVIDER fuzzer/FuzzedDataProvider.h
          PATHS /usr/lib/llvm-14/lib/clang/14.0.6/include NO_DEFAULT_PATH)

if(LAS_FUZZ)
  add_custom_target(las_fuzzers)
endif()
function(las_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  if(NOT LAS_FUZZ)
    if(CATKIN_ENABLE_TESTING AND LAS_FUZZED_DATA_PROVIDER)
      # Only the fuzzer/ folder: clang's own intrinsic headers beside it must not shadow GCC's.
      set(include_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz_include)
      if(NOT EXISTS ${include_dir}/fuzzer)
        file(MAKE_DIRECTORY ${include_dir})
        file(CREATE_LINK ${LAS_FUZZED_DATA_PROVIDER}/fuzzer ${include_dir}/fuzzer SYMBOLIC)
      endif()
      las_add_gtest(fuzz_replay_${name}
        SOURCES test/fuzz/${name}_fuzz.cpp test/fuzz/replay_test.cpp
        DEPENDS ${ARG_DEPENDS})
      target_include_directories(fuzz_replay_${name} SYSTEM PRIVATE ${include_dir})
      target_compile_definitions(fuzz_replay_${name} PRIVATE LAS_FUZZ_TARGET="${name}")
    endif()
    return()
  endif()
  add_executable(fuzz_${name} test/fuzz/${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} ${ARG_DEPENDS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_${name} ${${PROJECT_NAME}_EXPORTED_TARGETS})
  las_strict_warnings(fuzz_${name})
  add_dependencies(las_fuzzers fuzz_${name})
endfunction()

las_fuzz_target(point_cloud DEPENDS las_ros)
las_fuzz_target(image DEPENDS las_ros_policy)
las_fuzz_target(safetensors DEPENDS las_nn)
las_fuzz_target(model_card DEPENDS las_nn)
las_fuzz_target(map_server DEPENDS las_mapping las_sim)
las_fuzz_target(pedestrians DEPENDS las_sim)
las_fuzz_target(sdf_world DEPENDS las_sim)
las_fuzz_target(procedural_world DEPENDS las_sim)
las_fuzz_target(world_yaml DEPENDS las_sim)
las_fuzz_target(checkpoint DEPENDS las_nn)
las_fuzz_target(lio_inputs DEPENDS las_ros_lio)
las_fuzz_target(config_yaml DEPENDS las_ros_policy las_ros_mapping las_ros_exploration las_ros_sim
                las_ros_lio las_learning_core)
