// FrameStack::push against its plain twin: the per-block loop it replaced (normalise each value,
// add the block's values in row-major order, scale by the inverse area, or with any_occupied
// take an occupied block's maximum), bit for bit, on seeded
// random frames with NaN, infinities, signed zeros and values outside the clamps.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_active_slam/policy/observation_stack.hpp"

namespace lidar_active_slam::policy {
namespace {

/// The plain twin: one block at a time, one value at a time.
std::vector<float> pushReference(const nn::InputSpec& spec, const Frame& frame) {
  const int h = spec.height;
  const int w = spec.width;
  const int factor = frame.height / h;
  const nn::InputNormalisation& n = spec.normalisation;
  const auto normalise = [&n](float x) {
    if (!std::isfinite(x)) return static_cast<float>(n.non_finite);
    return static_cast<float>(std::clamp(x / n.divide_by, n.clamp_min, n.clamp_max));
  };
  std::vector<float> out(static_cast<std::size_t>(h) * w);
  const float inv_area = 1.0F / static_cast<float>(factor * factor);
  const bool any_occupied = spec.pooling == "any_occupied";
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      float sum = 0.0F;
      float top = -std::numeric_limits<float>::infinity();
      for (int i = 0; i < factor; ++i) {
        const float* row = frame.values.data() +
                           static_cast<std::size_t>(r * factor + i) * frame.width + c * factor;
        for (int j = 0; j < factor; ++j) {
          sum += normalise(row[j]);
          top = std::max(top, normalise(row[j]));
        }
      }
      out[static_cast<std::size_t>(r) * w + c] =
          any_occupied && top >= 0.75F ? top : sum * inv_area;
    }
  }
  return out;
}

Frame randomFrame(int height, int width, std::mt19937* rng) {
  std::uniform_real_distribution<float> value(-20.0F, 100.0F);
  std::uniform_int_distribution<int> kind(0, 19);
  std::uniform_real_distribution<float> unit(0.0F, 1.0F);
  Frame frame{height, width, std::vector<float>(static_cast<std::size_t>(height) * width)};
  for (float& v : frame.values) {
    switch (kind(*rng)) {
      case 0:
        v = std::numeric_limits<float>::quiet_NaN();
        break;
      case 1:
        v = std::numeric_limits<float>::infinity();
        break;
      case 2:
        v = -std::numeric_limits<float>::infinity();
        break;
      case 3:
        v = -0.0F;
        break;
      case 4:
        v = 0.5F;  // a local map's unknown
        break;
      case 5:
        v = std::numeric_limits<float>::denorm_min();
        break;
      case 6:
      case 7:
      case 8:
        v = unit(*rng);  // inside the map card's clamp
        break;
      default:
        v = value(*rng);
    }
  }
  return frame;
}

TEST(FrameStack, PushEqualsThePlainPerBlockLoopBitForBit) {
  std::mt19937 rng(31);
  // divide_by: the depth card's 80, the map card's 1 (with float bounds: the float path; with
  // 0.1 and 0.9, not floats: the double one), other powers of two and odd divisors. Widths that
  // are and are not whole multiples of the four-block vector steps, both poolings.
  const std::vector<nn::InputNormalisation> normalisations{
      {80.0, 0.0, 1.0, 1.0},  {1.0, 0.0, 1.0, 0.5},     {0.5, -1.0, 3.0, 0.0},
      {3.0, -0.25, 0.7, 2.0}, {1024.0, 0.0, 0.1, -1.0}, {0.1, -5.0, 5.0, 0.25},
      {1.0, 0.1, 0.9, 0.5},   {1.0, -0.5, 0.75, 0.5}};
  for (const nn::InputNormalisation& normalisation : normalisations) {
    for (const int factor : {1, 2, 3, 4}) {
      for (const int width : {24, 13, 6}) {
        for (const std::string pooling : {"mean", "any_occupied"}) {
          nn::InputSpec spec;
          spec.channels = 3;
          spec.height = 16;
          spec.width = width;
          spec.pooling = pooling;
          spec.normalisation = normalisation;
          FrameStack stack(spec, "frame");
          std::vector<std::vector<float>> expected;
          for (int push = 0; push < 4; ++push) {
            const Frame frame = randomFrame(spec.height * factor, spec.width * factor, &rng);
            stack.push(frame);
            expected.insert(expected.begin(), pushReference(spec, frame));
          }
          const nn::Tensor& tensor = stack.tensor();
          const std::size_t plane = static_cast<std::size_t>(spec.height) * spec.width;
          for (int channel = 0; channel < spec.channels; ++channel) {
            const std::vector<float>& want = expected[static_cast<std::size_t>(channel)];
            ASSERT_EQ(
                std::memcmp(tensor.data() + channel * plane, want.data(), plane * sizeof(float)), 0)
                << "divide_by " << normalisation.divide_by << " clamp " << normalisation.clamp_min
                << " " << normalisation.clamp_max << " factor " << factor << " width " << width
                << " pooling " << pooling << " channel " << channel;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace lidar_active_slam::policy
