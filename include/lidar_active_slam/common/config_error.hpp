#pragma once

#include <sstream>
#include <string>

namespace lidar_active_slam::common {

/// The sentence a config's validate() returns for a bad value: "field = value: rule".
inline std::string badValue(const char* field, double value, const char* rule) {
  std::ostringstream out;
  out << field << " = " << value << ": " << rule;
  return out.str();
}

}  // namespace lidar_active_slam::common
