#include "lidar_active_slam/encoding/depth_image.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::encoding {

std::string DepthImageConfig::validate() const {
  if (height < 1 || height > 1024) {
    return common::badValue("height", height, "must be in [1, 1024]");
  } else if (width < 1 || width > 16384) {
    return common::badValue("width", width, "must be in [1, 16384]");
  } else if (!std::isfinite(fov_up) || !std::isfinite(fov_down) || fov_up <= fov_down) {
    return common::badValue("fov_up", fov_up, "must be finite and above fov_down (radians)");
  } else if (fov_up > M_PI / 2 || fov_down < -M_PI / 2) {
    return fov_up > M_PI / 2 ? common::badValue("fov_up", fov_up, "must lie in [-pi/2, pi/2]")
                             : common::badValue("fov_down", fov_down, "must lie in [-pi/2, pi/2]");
  } else if (!std::isfinite(min_range) || min_range < 0.0) {
    return common::badValue("min_range", min_range, "must be finite and >= 0");
  } else if (!std::isfinite(max_range) || max_range <= min_range) {
    return common::badValue("max_range", max_range, "must be finite and > min_range");
  } else if (!std::isfinite(no_return_value)) {
    return common::badValue("no_return_value", no_return_value, "must be finite");
  }
  return "";
}

RowSource parseRowSource(const std::string& name) {
  if (name == "auto") return RowSource::kAuto;
  if (name == "ring") return RowSource::kRing;
  if (name == "elevation") return RowSource::kElevation;
  throw std::invalid_argument("row_source = '" + name +
                              "': must be one of 'auto', 'ring', 'elevation'");
}

}  // namespace lidar_active_slam::encoding
