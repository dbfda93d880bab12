#include "lidar_active_slam/policy/observation_stack.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace lidar_active_slam::policy {

FrameStack::FrameStack(const nn::InputSpec& spec, std::string name)
    : spec_(spec), name_(std::move(name)) {}

void FrameStack::push(const Frame& frame) {
  const int h = spec_.height;
  const int w = spec_.width;
  const std::string size = std::to_string(frame.height) + " x " + std::to_string(frame.width);
  if (frame.height <= 0 || frame.width <= 0 ||
      frame.values.size() != static_cast<std::size_t>(frame.height) * frame.width) {
    throw std::invalid_argument(name_ + " of " + size + " holds " +
                                std::to_string(frame.values.size()) + " values");
  }
  if (frame.height % h != 0 || frame.width % w != 0 || frame.height / h != frame.width / w) {
    throw std::invalid_argument(name_ + " is " + size + " but the model card wants " +
                                std::to_string(h) + " x " + std::to_string(w) +
                                " (or a whole multiple of it)");
  }
  const int factor = frame.height / h;
  const nn::InputNormalisation& n = spec_.normalisation;
  const auto normalise = [&n](float x) {
    if (!std::isfinite(x)) return static_cast<float>(n.non_finite);
    return static_cast<float>(std::clamp(x / n.divide_by, n.clamp_min, n.clamp_max));
  };
  std::vector<float> out(static_cast<std::size_t>(h) * w);
  const float inv_area = 1.0F / static_cast<float>(factor * factor);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      float sum = 0.0F;
      for (int i = 0; i < factor; ++i) {
        const float* row = frame.values.data() +
                           static_cast<std::size_t>(r * factor + i) * frame.width + c * factor;
        for (int j = 0; j < factor; ++j) sum += normalise(row[j]);
      }
      out[static_cast<std::size_t>(r) * w + c] = sum * inv_area;
    }
  }
  frames_.push_front(std::move(out));
  while (frames_.size() > static_cast<std::size_t>(spec_.channels)) frames_.pop_back();
}

const nn::Tensor& FrameStack::tensor() {
  if (frames_.empty()) throw std::logic_error(name_ + " stack is empty");
  tensor_.reshape({spec_.channels, spec_.height, spec_.width});
  const std::size_t plane = static_cast<std::size_t>(spec_.height) * spec_.width;
  for (int c = 0; c < spec_.channels; ++c) {
    const std::vector<float>& frame = frames_[std::min<std::size_t>(c, frames_.size() - 1)];
    std::memcpy(tensor_.data() + c * plane, frame.data(), plane * sizeof(float));
  }
  return tensor_;
}

}  // namespace lidar_active_slam::policy
