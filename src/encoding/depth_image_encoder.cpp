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
  std::int32_t dropped;  // the pixel index of points that fall in no pixel
  float min_range;
  float max_range;
  float row_top;
  float rows_per_radian;
};

// A float made a valid int index: NaN (a non-finite point's azimuth or elevation) becomes 0,
// values below 0 become 0, above `high` become `high`. A NaN converted to int is undefined
// behaviour (UBSan stopped the encoder on a NaN point); written as selects, so the loops still
// vectorise, and the point itself is dropped by its range test.
inline float clampIndex(float value, float high) {
  const float at_least_zero = value > 0.0F ? value : 0.0F;  // false for NaN
  return at_least_zero < high ? at_least_zero : high;
}

// The column of eq. 1 from the azimuth; columns grow clockwise from the back (azimuth +pi).
inline int columnOf(float azimuth, int width) {
  const float width_f = static_cast<float>(width);
  const int column =
      static_cast<int>(clampIndex((0.5F - azimuth * (0.5F / common::kPiF)) * width_f, width_f));
  return column >= width ? column - width : column;
}

// Eq. 1 for n points; pixel[i] = p.dropped drops a point. The loops are free of branches (bitwise
// &, selects, clamps in float) so that they vectorise; two clones, AVX2 where the CPU has it.
__attribute__((target_clones("avx2", "default"))) void projectByElevation(
    const Projection& p, std::size_t n, const float* __restrict x, const float* __restrict y,
    const float* __restrict z, std::int32_t* __restrict pixel, float* __restrict range) {
  const int width = p.width;
  const std::int32_t dropped = p.dropped;
  const float min_range = p.min_range;
  const float max_range = p.max_range;
  const float row_top = p.row_top;
  const float rows_per_radian = p.rows_per_radian;
  const float last_row = static_cast<float>(p.height) - 0.5F;
  for (std::size_t i = 0; i < n; ++i) {
    const float horizontal = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    const float r = std::sqrt(horizontal * horizontal + z[i] * z[i]);
    const int column = columnOf(common::fastAtan2(y[i], x[i]), width);
    // Elevations beyond the field of view go to the edge rows.
    const float elevation = common::fastAtan2(z[i], horizontal);
    const float row_f = clampIndex((row_top - elevation) * rows_per_radian, last_row);
    const int row = static_cast<int>(row_f);
    const bool valid = (r >= min_range) & (r <= max_range);
    pixel[i] = valid ? row * width + column : dropped;
    range[i] = r;
  }
}

__attribute__((target_clones("avx2", "default"))) void projectByRing(
    const Projection& p, std::size_t n, const float* __restrict x, const float* __restrict y,
    const float* __restrict z, const std::int32_t* __restrict ring_row,
    std::int32_t* __restrict pixel, float* __restrict range) {
  const int width = p.width;
  const int height = p.height;
  const std::int32_t dropped = p.dropped;
  const float min_range = p.min_range;
  const float max_range = p.max_range;
  for (std::size_t i = 0; i < n; ++i) {
    // The same arithmetic as projectByElevation, so that both paths give bit-identical ranges.
    const float horizontal = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    const float r = std::sqrt(horizontal * horizontal + z[i] * z[i]);
    const int column = columnOf(common::fastAtan2(y[i], x[i]), width);
    const int row = ring_row[i];
    const bool valid = (r >= min_range) & (r <= max_range) & (row >= 0) & (row < height);
    pixel[i] = valid ? row * width + column : dropped;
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

std::size_t DepthImageEncoder::encode(const common::LidarScan& scan, DepthImage* image) {
  const std::size_t n = scan.points.size();
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  ring_row_.resize(n);
  pixel_.resize(n);
  point_range_.resize(n);
  const bool may_use_ring = config_.row_source != RowSource::kElevation && scan.has_ring;
  std::uint16_t highest_ring = 0;
  if (may_use_ring) {
    for (std::size_t i = 0; i < n; ++i) {
      const common::LidarPoint& p = scan.points[i];
      x_[i] = p.x;
      y_[i] = p.y;
      z_[i] = p.z;
      ring_row_[i] = config_.height - 1 - static_cast<std::int32_t>(p.ring);
      highest_ring = std::max(highest_ring, p.ring);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const common::LidarPoint& p = scan.points[i];
      x_[i] = p.x;
      y_[i] = p.y;
      z_[i] = p.z;
    }
  }
  // Auto takes the ring path only when every ring has a row, i.e. the image has a row per beam.
  const bool by_ring =
      config_.row_source == RowSource::kRing ||
      (config_.row_source == RowSource::kAuto && may_use_ring && highest_ring < config_.height);
  if (by_ring && !may_use_ring) {
    for (std::size_t i = 0; i < n; ++i) {
      ring_row_[i] = config_.height - 1 - static_cast<std::int32_t>(scan.points[i].ring);
    }
  }

  const std::int32_t pixels = config_.height * config_.width;
  const Projection projection{config_.height,
                              config_.width,
                              pixels,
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

  // Nearest wins, without branches: dropped points all land in the extra last slot.
  constexpr float kNone = std::numeric_limits<float>::infinity();
  nearest_.assign(static_cast<std::size_t>(pixels) + 1, kNone);
  float* nearest = nearest_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t pixel = pixel_[i];
    nearest[pixel] = std::min(nearest[pixel], point_range_[i]);
  }
  image->height = config_.height;
  image->width = config_.width;
  image->range.resize(static_cast<std::size_t>(pixels));
  const auto empty = static_cast<float>(config_.no_return_value);
  std::size_t returns = 0;
  for (std::int32_t i = 0; i < pixels; ++i) {
    const bool hit = nearest[i] != kNone;
    image->range[i] = hit ? nearest[i] : empty;
    returns += hit ? 1U : 0U;
  }
  return returns;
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
