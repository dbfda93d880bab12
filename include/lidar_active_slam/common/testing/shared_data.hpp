#pragma once

#include <cstdlib>
#include <string>

namespace lidar_active_slam::common::testing {

/// The project's shared/ folder of real sensor data and worlds, for tests: $LAS_SHARED_DIR when
/// set, else the folder beside the repository (where CI and the main checkout have it). Only
/// targets added with las_add_gtest define LAS_SHARED_DIR_DEFAULT.
inline std::string sharedDataDir() {
  if (const char* dir = std::getenv("LAS_SHARED_DIR")) return dir;
#ifdef LAS_SHARED_DIR_DEFAULT
  return LAS_SHARED_DIR_DEFAULT;
#else
  return "../shared";
#endif
}

}  // namespace lidar_active_slam::common::testing
