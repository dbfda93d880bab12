#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/encoding/depth_image.hpp"

namespace lidar_active_slam::encoding {

/// How a depth image is drawn for a person (rviz, rqt_image_view): near is bright, far is dark,
/// no return is black. The 32FC1 image stays the policy's input; this one is only to look at,
/// because 80 m no-return pixels stretch an automatic float scale until everything near is black.
struct DepthViewConfig {
  double near_range = 0.4;  ///< m, drawn white (255)
  double far_range = 20.0;  ///< m and beyond, drawn at the darkest grey (40)
  int row_scale = 4;        ///< each row repeated, so that 16 x 256 does not read as a thin line

  /// Empty when usable, otherwise a sentence naming the bad field.
  std::string validate() const;
};

/// A mono8 picture (height * row_scale rows, width columns, row-major) of `image`. Pixels at or
/// beyond no_return_value (or not finite) are black: nothing was seen there.
std::vector<std::uint8_t> drawDepthView(const DepthImage& image, double no_return_value,
                                        const DepthViewConfig& config);

}  // namespace lidar_active_slam::encoding
