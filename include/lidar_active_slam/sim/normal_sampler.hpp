#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace lidar_active_slam::sim {

/// Standard normal samples by the ziggurat method (Marsaglia and Tsang 2000, in the form of
/// Doornik 2005, "An improved ziggurat method to generate normal random samples": 128 layers of
/// equal area V under the density, the bottom one holding the tail beyond R). One 64-bit draw
/// makes a sample in 98.8 % of the cases (52 bits give u in (-1, 1), the low 7 bits the layer);
/// the wedges and the tail draw more. Deterministic for the generator's state: the same seed
/// gives the same samples. The simulator's range noise: std::normal_distribution, built per
/// firing, drew two uniforms, a log and a square root for every return.
class ZigguratNormal {
 public:
  static constexpr int kLayers = 128;
  static constexpr double kTailStart = 3.442619855899;       ///< R
  static constexpr double kLayerArea = 9.91256303526217e-3;  ///< V, in units of sqrt(2 pi)

  ZigguratNormal();

  double operator()(std::mt19937_64& rng) const {
    const std::uint64_t bits = rng();
    const int layer = static_cast<int>(bits & (kLayers - 1U));
    const double u = uniformSigned(bits);
    if (std::fabs(u) < ratio_[static_cast<std::size_t>(layer)]) {
      return u * edge_[static_cast<std::size_t>(layer)];
    }
    return slowPath(rng, u, layer);
  }

  /// x_0 .. x_128: x_0 = V / f(R) (the bottom layer's width), x_1 = R, ..., x_128 = 0, with
  /// f(x) = exp(-x^2 / 2); layer i spans [0, x_i] below f(x_{i+1}).
  const std::array<double, kLayers + 1>& edges() const { return edge_; }

 private:
  /// (-1, 1) from the top 52 bits, exactly: ((bits >> 12) + 0.5) 2^-51 - 1.
  static double uniformSigned(std::uint64_t bits) {
    return (static_cast<double>(bits >> 12U) + 0.5) * 0x1p-51 - 1.0;
  }
  double slowPath(std::mt19937_64& rng, double u, int layer) const;

  std::array<double, kLayers + 1> edge_{};
  std::array<double, kLayers> ratio_{};  ///< x_{i+1} / x_i: |u| below it lies in the rectangle
};

}  // namespace lidar_active_slam::sim
