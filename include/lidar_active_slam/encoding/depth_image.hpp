#pragma once

#include <string>
#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"

namespace lidar_active_slam::encoding {

/// Where a point's image row comes from.
enum class RowSource {
  kAuto,       ///< the ring field when every point has one and rings == height, else elevation
  kRing,       ///< row = height - 1 - ring (exact for a sensor with one row per beam)
  kElevation,  ///< row from asin(z / r), eq. 1
};

/// Cylindrical projection of a scan (paper section III-A, eq. 1). Defaults: a VLP-16 into the
/// paper's 16 x 256 image.
struct DepthImageConfig {
  int height = 16;                    ///< rows, one per beam for a VLP-16
  int width = 256;                    ///< columns over 360 deg of azimuth
  double fov_up = 0.261799387799;     ///< rad, elevation of the highest beam (+15 deg)
  double fov_down = -0.261799387799;  ///< rad, elevation of the lowest beam (-15 deg)
  double min_range = 0.4;   ///< m; closer returns (the robot's own body, dust) are ignored
  double max_range = 80.0;  ///< m; farther returns are ignored
  /// Value of a pixel that no return fell into. The default, max_range, reads "nothing closer than
  /// the sensor's range", which is what an empty beam means to a collision-avoiding policy.
  double no_return_value = 80.0;
  RowSource row_source = RowSource::kAuto;

  /// Empty when the config is usable, otherwise a sentence naming the bad field and its value.
  std::string validate() const;
};

/// A row-major float image: row 0 is the highest beam, column width/2 looks along +x, columns grow
/// clockwise seen from above (to the robot's right), so the image reads like a panorama.
struct DepthImage {
  int height = 0;
  int width = 0;
  std::vector<float> range;  ///< metres, height * width

  float at(int row, int col) const { return range[static_cast<std::size_t>(row * width + col)]; }
};

/// Parses "auto", "ring" or "elevation"; throws std::invalid_argument naming the value otherwise.
RowSource parseRowSource(const std::string& name);

}  // namespace lidar_active_slam::encoding
