#include "lidar_active_slam/encoding/depth_image_view.hpp"

#include <algorithm>
#include <cmath>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::encoding {

std::string DepthViewConfig::validate() const {
  if (!std::isfinite(near_range) || near_range < 0.0) {
    return common::badValue("view_near_range", near_range, "must be >= 0 m");
  }
  if (!std::isfinite(far_range) || far_range <= near_range) {
    return common::badValue("view_far_range", far_range, "must be > view_near_range");
  }
  if (row_scale < 1 || row_scale > 64) {
    return common::badValue("view_row_scale", row_scale, "must be 1 .. 64");
  }
  return "";
}

std::vector<std::uint8_t> drawDepthView(const DepthImage& image, double no_return_value,
                                        const DepthViewConfig& config) {
  constexpr double kBrightest = 255.0;
  constexpr double kDarkest = 40.0;  // still visibly not black, which means "no return"
  const int scale = config.row_scale;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(image.height * scale * image.width), 0);
  const double span = config.far_range - config.near_range;
  for (int row = 0; row < image.height; ++row) {
    std::uint8_t* first = out.data() + static_cast<std::size_t>(row * scale * image.width);
    for (int col = 0; col < image.width; ++col) {
      const double range = image.at(row, col);
      if (!std::isfinite(range) || range >= no_return_value) continue;
      const double t = std::clamp((range - config.near_range) / span, 0.0, 1.0);
      first[col] = static_cast<std::uint8_t>(std::lround(kBrightest - t * (kBrightest - kDarkest)));
    }
    for (int copy = 1; copy < scale; ++copy) {
      std::copy(first, first + image.width, first + copy * image.width);
    }
  }
  return out;
}

}  // namespace lidar_active_slam::encoding
