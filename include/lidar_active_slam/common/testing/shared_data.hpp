#pragma once

#include <cstdlib>
#include <filesystem>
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

/// sharedDataDir() + "/" + relative when it exists, else "" (the test then skips).
inline std::string sharedPath(const std::string& relative) {
  const std::string path = sharedDataDir() + "/" + relative;
  std::error_code error;
  return std::filesystem::exists(path, error) ? path : "";
}

}  // namespace lidar_active_slam::common::testing

/// Skips the calling gtest (GTEST_SKIP, counted as skipped in `make test`'s summary) when
/// `relative` is missing under sharedDataDir(), naming the path looked for: a clone that is not
/// beside shared/ skips the tests of real data instead of failing them. Needs <gtest/gtest.h>.
#define LAS_SKIP_WITHOUT_SHARED(relative)                                                        \
  do {                                                                                           \
    if (::lidar_active_slam::common::testing::sharedPath(relative).empty()) {                    \
      GTEST_SKIP() << "shared data missing: "                                                    \
                   << ::lidar_active_slam::common::testing::sharedDataDir() << "/" << (relative) \
                   << " (check out shared/ beside the repository or set LAS_SHARED_DIR)";        \
    }                                                                                            \
  } while (false)
