#include "lidar_active_slam/sim/normal_sampler.hpp"

namespace lidar_active_slam::sim {

namespace {

double density(double x) { return std::exp(-0.5 * x * x); }

/// (0, 1) from the top 52 bits of a draw.
double uniformOpen(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 12U) + 0.5) * 0x1p-52;
}

}  // namespace

ZigguratNormal::ZigguratNormal() {
  double f = density(kTailStart);
  edge_[0] = kLayerArea / f;
  edge_[1] = kTailStart;
  for (int i = 2; i < kLayers; ++i) {
    // Layer i - 1 has area V: x_{i-1} (f(x_i) - f(x_{i-1})) = V.
    edge_[static_cast<std::size_t>(i)] =
        std::sqrt(-2.0 * std::log(kLayerArea / edge_[static_cast<std::size_t>(i - 1)] + f));
    f = density(edge_[static_cast<std::size_t>(i)]);
  }
  edge_[kLayers] = 0.0;
  for (int i = 0; i < kLayers; ++i) {
    ratio_[static_cast<std::size_t>(i)] =
        edge_[static_cast<std::size_t>(i + 1)] / edge_[static_cast<std::size_t>(i)];
  }
}

double ZigguratNormal::slowPath(std::mt19937_64& rng, double u, int layer) const {
  while (true) {
    if (layer == 0) {
      // The tail beyond R (Marsaglia 1964): x = -log(U1) / R, accepted when -2 log(U2) >= x^2.
      double x = 0.0;
      double y = 0.0;
      do {
        x = std::log(uniformOpen(rng)) / kTailStart;
        y = std::log(uniformOpen(rng));
      } while (-2.0 * y < x * x);
      return u < 0.0 ? x - kTailStart : kTailStart - x;
    }
    // The wedge of layer i between x_{i+1} and x_i: accept below the density.
    const double x = u * edge_[static_cast<std::size_t>(layer)];
    const double xi = edge_[static_cast<std::size_t>(layer)];
    const double xi1 = edge_[static_cast<std::size_t>(layer + 1)];
    const double f0 = std::exp(-0.5 * (xi * xi - x * x));
    const double f1 = std::exp(-0.5 * (xi1 * xi1 - x * x));
    if (f1 + uniformOpen(rng) * (f0 - f1) < 1.0) return x;
    // Rejected: a new draw, from the start.
    const std::uint64_t bits = rng();
    layer = static_cast<int>(bits & (kLayers - 1U));
    u = uniformSigned(bits);
    if (std::fabs(u) < ratio_[static_cast<std::size_t>(layer)]) {
      return u * edge_[static_cast<std::size_t>(layer)];
    }
  }
}

}  // namespace lidar_active_slam::sim
