#include "lidar_active_slam/encoding/depth_image_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lidar_active_slam/common/fast_math.hpp"

namespace lidar_active_slam::encoding {
namespace {

// Rows are centred on the beams: eq. 1 with the vertical field of view widened by half a row at
// each end, so that a VLP-16's beams (2 deg apart) fall in the middle of their rows and the
// elevation path agrees with the ring path even under range noise.
double rowHeight(const DepthImageConfig& config) {
  return config.height > 1 ? (config.fov_up - config.fov_down) / (config.height - 1)
                           : config.fov_up - config.fov_down;
}

struct Projection {
  int height;
  int width;
  float min_range;
  float max_range;
  float row_top;
  float rows_per_radian;
};

// Eq. 1 for n points; pixel[i] = -1 drops a point. Two clones: AVX2 where the CPU has it.
__attribute__((target_clones("avx2", "default"))) void projectByElevation(
    const Projection& p, std::size_t n, const float* x, const float* y, const float* z,
    std::int32_t* pixel, float* range) {
  const float columns_per_turn = static_cast<float>(p.width);
  for (std::size_t i = 0; i < n; ++i) {
    const float horizontal = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    const float r = std::sqrt(horizontal * horizontal + z[i] * z[i]);
    const float azimuth = common::fastAtan2(y[i], x[i]);
    int column = static_cast<int>((0.5F - azimuth * (0.5F / common::kPiF)) * columns_per_turn);
    column = column >= p.width ? column - p.width : column;
    const float elevation = common::fastAtan2(z[i], horizontal);
    int row = static_cast<int>((p.row_top - elevation) * p.rows_per_radian);
    row = row < 0 ? 0 : (row >= p.height ? p.height - 1 : row);
    const bool valid = r >= p.min_range && r <= p.max_range;
    pixel[i] = valid ? row * p.width + column : -1;
    range[i] = r;
  }
}

__attribute__((target_clones("avx2", "default"))) void projectByRing(
    const Projection& p, std::size_t n, const float* x, const float* y, const float* z,
    const std::int32_t* ring_row, std::int32_t* pixel, float* range) {
  const float columns_per_turn = static_cast<float>(p.width);
  for (std::size_t i = 0; i < n; ++i) {
    // The same arithmetic as projectByElevation, so that both paths give bit-identical ranges.
    const float horizontal = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    const float r = std::sqrt(horizontal * horizontal + z[i] * z[i]);
    const float azimuth = common::fastAtan2(y[i], x[i]);
    int column = static_cast<int>((0.5F - azimuth * (0.5F / common::kPiF)) * columns_per_turn);
    column = column >= p.width ? column - p.width : column;
    const int row = ring_row[i];
    const bool valid = r >= p.min_range && r <= p.max_range && row >= 0 && row < p.height;
    pixel[i] = valid ? row * p.width + column : -1;
    range[i] = r;
  }
}

}  // namespace

DepthImageEncoder::DepthImageEncoder(const DepthImageConfig& config) : config_(config) {
  const std::string why = config_.validate();
  if (!why.empty()) {
    throw std::invalid_argument("depth image config: " + why);
  }
  const double row = rowHeight(config_);
  row_top_ = static_cast<float>(config_.fov_up + 0.5 * row);
  rows_per_radian_ = static_cast<float>(1.0 / row);
}

int DepthImageEncoder::rowOfElevation(double elevation) const {
  const int row = static_cast<int>(std::floor((row_top_ - elevation) * rows_per_radian_));
  return std::clamp(row, 0, config_.height - 1);
}

int DepthImageEncoder::columnOfAzimuth(double azimuth) const {
  const int column = static_cast<int>(std::floor(0.5 * (1.0 - azimuth / M_PI) * config_.width));
  return ((column % config_.width) + config_.width) % config_.width;
}

bool DepthImageEncoder::useRing(const common::LidarScan& scan) const {
  switch (config_.row_source) {
    case RowSource::kRing:
      return true;
    case RowSource::kElevation:
      return false;
    case RowSource::kAuto:
      break;
  }
  if (!scan.has_ring) return false;
  return std::all_of(scan.points.begin(), scan.points.end(),
                     [this](const common::LidarPoint& p) { return p.ring < config_.height; });
}

void DepthImageEncoder::encode(const common::LidarScan& scan, DepthImage* image) {
  const std::size_t n = scan.points.size();
  const bool by_ring = useRing(scan);
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  pixel_.resize(n);
  point_range_.resize(n);
  if (by_ring) ring_row_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const common::LidarPoint& p = scan.points[i];
    x_[i] = p.x;
    y_[i] = p.y;
    z_[i] = p.z;
    if (by_ring) ring_row_[i] = config_.height - 1 - static_cast<std::int32_t>(p.ring);
  }
  const Projection projection{config_.height,
                              config_.width,
                              static_cast<float>(config_.min_range),
                              static_cast<float>(config_.max_range),
                              row_top_,
                              rows_per_radian_};
  if (by_ring) {
    projectByRing(projection, n, x_.data(), y_.data(), z_.data(), ring_row_.data(), pixel_.data(),
                  point_range_.data());
  } else {
    projectByElevation(projection, n, x_.data(), y_.data(), z_.data(), pixel_.data(),
                       point_range_.data());
  }

  image->height = config_.height;
  image->width = config_.width;
  image->range.assign(static_cast<std::size_t>(config_.height * config_.width),
                      std::numeric_limits<float>::infinity());
  float* out = image->range.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t pixel = pixel_[i];
    if (pixel >= 0 && point_range_[i] < out[pixel]) out[pixel] = point_range_[i];
  }
  const auto empty = static_cast<float>(config_.no_return_value);
  for (float& value : image->range) {
    if (value == std::numeric_limits<float>::infinity()) value = empty;
  }
}

DepthImage encodeDepthImageReference(const DepthImageConfig& config,
                                     const common::LidarScan& scan) {
  DepthImageEncoder geometry(config);
  bool by_ring = config.row_source == RowSource::kRing;
  if (config.row_source == RowSource::kAuto && scan.has_ring) {
    by_ring = true;
    for (const common::LidarPoint& p : scan.points) by_ring = by_ring && p.ring < config.height;
  }
  DepthImage image;
  image.height = config.height;
  image.width = config.width;
  image.range.assign(static_cast<std::size_t>(config.height * config.width),
                     static_cast<float>(config.no_return_value));
  std::vector<bool> hit(image.range.size(), false);
  for (const common::LidarPoint& p : scan.points) {
    const double r = std::sqrt(double{p.x} * p.x + double{p.y} * p.y + double{p.z} * p.z);
    if (r < config.min_range || r > config.max_range) continue;
    int row = 0;
    if (by_ring) {
      row = config.height - 1 - static_cast<int>(p.ring);
      if (row < 0 || row >= config.height) continue;
    } else {
      row = geometry.rowOfElevation(std::asin(p.z / r));
    }
    const int column = geometry.columnOfAzimuth(std::atan2(double{p.y}, double{p.x}));
    const std::size_t pixel = static_cast<std::size_t>(row * config.width + column);
    if (!hit[pixel] || r < image.range[pixel]) {
      image.range[pixel] = static_cast<float>(r);
      hit[pixel] = true;
    }
  }
  return image;
}

}  // namespace lidar_active_slam::encoding
