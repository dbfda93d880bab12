#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lidar_active_slam/encoding/depth_image.hpp"

namespace lidar_active_slam::encoding {

/// Projects scans to depth images (eq. 1), the nearest return winning each pixel. Holds scratch
/// buffers so that encoding a scan allocates nothing after the first call; not thread-safe.
class DepthImageEncoder {
 public:
  /// Throws std::invalid_argument when config.validate() fails.
  explicit DepthImageEncoder(const DepthImageConfig& config);

  /// Writes the image of scan into image (resized as needed) and returns how many pixels a return
  /// fell into; 0 means the sensor saw nothing usable (blind), not a clear road.
  std::size_t encode(const common::LidarScan& scan, DepthImage* image);

  /// The row of a point at this elevation (rad), clamped into the image.
  int rowOfElevation(double elevation) const;
  /// The column of a point at this azimuth (rad, atan2(y, x)).
  int columnOfAzimuth(double azimuth) const;

  const DepthImageConfig& config() const { return config_; }

 private:
  DepthImageConfig config_;
  float row_top_ = 0.0F;  // elevation of the top edge of row 0
  float rows_per_radian_ = 0.0F;
  std::vector<float> x_, y_, z_;  // the scan in struct-of-arrays form, for vectorised projection
  std::vector<std::int32_t> ring_row_;
  std::vector<std::int32_t> pixel_;
  std::vector<float> point_range_;
  std::vector<float> nearest_;  // height * width pixels and one slot for dropped points
};

/// The obviously-correct twin of DepthImageEncoder::encode (std::atan2, std::asin, one point at a
/// time), the oracle for its tests.
DepthImage encodeDepthImageReference(const DepthImageConfig& config, const common::LidarScan& scan);

}  // namespace lidar_active_slam::encoding
