#include "lidar_active_slam/policy/observation_stack.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace lidar_active_slam::policy {

namespace {

/// A normalised map value at least this high is an occupied cell ("any_occupied" pooling).
constexpr float kOccupiedLevel = 0.75F;

/// x / divide_by clamped, NaN and inf -> non_finite (in double, then to float). A power-of-two
/// divisor is a multiplication by its exact inverse: the same real quotient, so the same result.
void normaliseRow(const nn::InputNormalisation& n, const float* in, int count, float* out) {
  const auto finish = [&n](float x, double scaled) {
    return std::isfinite(x) ? static_cast<float>(std::clamp(scaled, n.clamp_min, n.clamp_max))
                            : static_cast<float>(n.non_finite);
  };
  int exponent = 0;
  if (std::fabs(std::frexp(n.divide_by, &exponent)) == 0.5) {
    const double inverse = 1.0 / n.divide_by;
    for (int k = 0; k < count; ++k) out[k] = finish(in[k], static_cast<double>(in[k]) * inverse);
  } else {
    for (int k = 0; k < count; ++k) out[k] = finish(in[k], in[k] / n.divide_by);
  }
}

}  // namespace

FrameStack::FrameStack(const nn::InputSpec& spec, std::string name)
    : spec_(spec),
      name_(std::move(name)),
      slots_(static_cast<std::size_t>(std::max(spec.channels, 1))) {}

void FrameStack::push(const Frame& frame) {
  const int h = spec_.height;
  const int w = spec_.width;
  // The size string is built only on the error paths: a good frame allocates nothing.
  const auto size = [&frame] {
    return std::to_string(frame.height) + " x " + std::to_string(frame.width);
  };
  if (frame.height <= 0 || frame.width <= 0 ||
      frame.values.size() != static_cast<std::size_t>(frame.height) * frame.width) {
    throw std::invalid_argument(name_ + " of " + size() + " holds " +
                                std::to_string(frame.values.size()) + " values");
  }
  if (frame.height % h != 0 || frame.width % w != 0 || frame.height / h != frame.width / w) {
    throw std::invalid_argument(name_ + " is " + size() + " but the model card wants " +
                                std::to_string(h) + " x " + std::to_string(w) +
                                " (or a whole multiple of it)");
  }
  const int factor = frame.height / h;
  const int channels = static_cast<int>(slots_.size());
  const int slot = count_ == 0 ? 0 : (newest_ + 1) % channels;
  std::vector<float>& out = slots_[static_cast<std::size_t>(slot)];
  out.resize(static_cast<std::size_t>(h) * w);
  normalised_.resize(static_cast<std::size_t>(frame.width));
  sums_.resize(static_cast<std::size_t>(w));
  tops_.resize(static_cast<std::size_t>(w));
  const float inv_area = 1.0F / static_cast<float>(factor * factor);
  const bool any_occupied = spec_.pooling == "any_occupied";
  for (int r = 0; r < h; ++r) {
    std::fill(sums_.begin(), sums_.end(), 0.0F);
    std::fill(tops_.begin(), tops_.end(), -std::numeric_limits<float>::infinity());
    for (int i = 0; i < factor; ++i) {
      normaliseRow(spec_.normalisation,
                   frame.values.data() + static_cast<std::size_t>(r * factor + i) * frame.width,
                   frame.width, normalised_.data());
      // Every block's sum runs over its rows, and within a row over its columns, as in the plain
      // per-block loop (pushReference in the test): the same additions in the same order, with the
      // blocks of a row side by side instead of one after the other.
      for (int c = 0; c < w; ++c) {
        float sum = sums_[static_cast<std::size_t>(c)];
        float top = tops_[static_cast<std::size_t>(c)];
        const float* v = normalised_.data() + static_cast<std::size_t>(c) * factor;
        for (int j = 0; j < factor; ++j) {
          sum += v[j];
          top = std::max(top, v[j]);
        }
        sums_[static_cast<std::size_t>(c)] = sum;
        tops_[static_cast<std::size_t>(c)] = top;
      }
    }
    for (int c = 0; c < w; ++c) {
      const float top = tops_[static_cast<std::size_t>(c)];
      out[static_cast<std::size_t>(r) * w + c] =
          any_occupied && top >= kOccupiedLevel ? top
                                                : sums_[static_cast<std::size_t>(c)] * inv_area;
    }
  }
  newest_ = slot;
  count_ = std::min(count_ + 1, channels);
}

const nn::Tensor& FrameStack::tensor() {
  if (count_ == 0) throw std::logic_error(name_ + " stack is empty");
  const std::vector<int>& shape = tensor_.shape();
  if (shape.size() != 3 || shape[0] != spec_.channels || shape[1] != spec_.height ||
      shape[2] != spec_.width) {
    tensor_.reshape({spec_.channels, spec_.height, spec_.width});  // once: a shape allocates
  }
  const std::size_t plane = static_cast<std::size_t>(spec_.height) * spec_.width;
  const int channels = static_cast<int>(slots_.size());
  for (int c = 0; c < spec_.channels; ++c) {
    // Channel c holds the c-th newest frame; the oldest one fills in until the stack is full.
    const int age = std::min(c, count_ - 1);
    const std::vector<float>& frame =
        slots_[static_cast<std::size_t>((newest_ - age + channels) % channels)];
    std::memcpy(tensor_.data() + c * plane, frame.data(), plane * sizeof(float));
  }
  return tensor_;
}

}  // namespace lidar_active_slam::policy
