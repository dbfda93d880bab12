# Warnings are errors for the project's own targets; third-party headers are included as SYSTEM
# so that their warnings do not count. Every target of ours calls this once.
function(las_strict_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wconversion -Wno-sign-conversion -Werror)
endfunction()

# A library module (include/lidar_active_slam/<module>/, src/<module>/), after its add_library():
# public headers, the modules and libraries it needs, strict warnings.
function(las_module target)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS})
  las_strict_warnings(${target})
  # Unity build (cmake/sanitize.cmake): a module's sources compiled a few to one object, so that
  # the headers they share (Ceres, Eigen, ROS) are parsed once per batch instead of once per file.
  if(LAS_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# The repository itself, not the workspace's folder of links to it, so that ../shared resolves.
get_filename_component(las_package_xml ${PROJECT_SOURCE_DIR}/package.xml REALPATH)
get_filename_component(LAS_REAL_SOURCE_DIR ${las_package_xml} DIRECTORY)

# A gtest of pure code: test/<module>/<name>.cpp, needs no ROS master.
function(las_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  catkin_add_gtest(${name} ${ARG_SOURCES} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET ${name})
    target_link_libraries(${name} ${ARG_DEPENDS} ${GTEST_MAIN_LIBRARIES})
    target_compile_definitions(${name} PRIVATE LAS_SOURCE_DIR="${LAS_REAL_SOURCE_DIR}"
                                               LAS_SHARED_DIR_DEFAULT="${LAS_REAL_SOURCE_DIR}/../shared")
    las_strict_warnings(${name})
  endif()
endfunction()
