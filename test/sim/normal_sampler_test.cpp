// ZigguratNormal: the table's geometry, determinism for a seed, and the distribution of 2 million
// samples against the standard normal (moments, Kolmogorov-Smirnov, a fine histogram's chi-square,
// both tails), with the limits at about 5 standard errors so that a seeded run that passes is no
// accident and a wrong layer, wedge or tail (a few 1e-3 of the mass) fails.
#include "lidar_active_slam/sim/normal_sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace lidar_active_slam::sim {
namespace {

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double density(double x) { return std::exp(-0.5 * x * x); }

TEST(ZigguratNormal, LayersHaveEqualAreaAndCloseAtTheTop) {
  const ZigguratNormal normal;
  const auto& x = normal.edges();
  const double v = ZigguratNormal::kLayerArea;
  EXPECT_DOUBLE_EQ(x[1], ZigguratNormal::kTailStart);
  EXPECT_EQ(x[ZigguratNormal::kLayers], 0.0);
  // The bottom layer: the rectangle below f(R) out to R plus the tail, sqrt(2 pi) (1 - Phi(R)).
  const double tail = std::sqrt(2.0 * M_PI) * (1.0 - normalCdf(x[1]));
  EXPECT_NEAR(x[1] * density(x[1]) + tail, v, 1e-12);
  EXPECT_NEAR(x[0] * density(x[1]), v, 1e-15);
  for (int i = 1; i < ZigguratNormal::kLayers; ++i) {
    EXPECT_LT(x[i + 1], x[i]);
    if (i + 1 < ZigguratNormal::kLayers) {
      EXPECT_NEAR(x[i] * (density(x[i + 1]) - density(x[i])), v, 1e-12) << "layer " << i;
    }
  }
  // The top layer reaches f(0) = 1 with the same area: R and V belong together.
  const double top = ZigguratNormal::kLayers - 1;
  EXPECT_NEAR(x[ZigguratNormal::kLayers - 1] * (1.0 - density(x[ZigguratNormal::kLayers - 1])), v,
              1e-9)
      << "layer " << top;
}

TEST(ZigguratNormal, SameSeedSameSamples) {
  const ZigguratNormal normal;
  std::mt19937_64 a(5);
  std::mt19937_64 b(5);
  std::mt19937_64 c(6);
  int differ = 0;
  for (int i = 0; i < 10000; ++i) {
    const double x = normal(a);
    ASSERT_EQ(x, normal(b));
    differ += x != normal(c) ? 1 : 0;
  }
  EXPECT_EQ(differ, 10000);
}

TEST(ZigguratNormal, SamplesAreStandardNormal) {
  const ZigguratNormal normal;
  std::mt19937_64 rng(20261218);
  constexpr int kSamples = 2000000;
  const double n = kSamples;
  std::vector<double> samples(kSamples);
  double sum = 0.0;
  for (double& s : samples) {
    s = normal(rng);
    ASSERT_TRUE(std::isfinite(s));
    sum += s;
  }
  const double mean = sum / n;
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (const double s : samples) {
    const double d = s - mean;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
  }
  m2 /= n;
  m3 /= n;
  m4 /= n;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3 / std::pow(m2, 1.5), 0.0, 5.0 * std::sqrt(6.0 / n));
  EXPECT_NEAR(m4 / (m2 * m2) - 3.0, 0.0, 5.0 * std::sqrt(24.0 / n));

  // Chi-square over 400 bins of 0.02 on [-4, 4] and the two tails beyond.
  constexpr int kBins = 400;
  std::vector<double> count(kBins + 2, 0.0);
  for (const double s : samples) {
    int bin = kBins + 1;
    if (s < -4.0) {
      bin = 0;
    } else if (s < 4.0) {
      bin = std::min(1 + static_cast<int>((s + 4.0) / 0.02), kBins);
    }
    count[static_cast<std::size_t>(bin)] += 1.0;
  }
  double chi2 = 0.0;
  for (int b = 0; b < kBins + 2; ++b) {
    const double lo = b == 0 ? -INFINITY : -4.0 + (b - 1) * 0.02;
    const double hi = b == kBins + 1 ? INFINITY : -4.0 + b * 0.02;
    const double expected = n * (normalCdf(hi) - normalCdf(lo));
    const double d = count[static_cast<std::size_t>(b)] - expected;
    chi2 += d * d / expected;
  }
  const double dof = kBins + 1;
  EXPECT_LT(chi2, dof + 5.0 * std::sqrt(2.0 * dof)) << "chi-square " << chi2 << " on " << dof;

  // Both tails beyond R come from the tail sampler; beyond 4.5 is where a wrong one shows.
  double beyond_r = 0.0, beyond_45 = 0.0;
  for (const double s : samples) {
    beyond_r += std::fabs(s) > ZigguratNormal::kTailStart ? 1.0 : 0.0;
    beyond_45 += std::fabs(s) > 4.5 ? 1.0 : 0.0;
  }
  const double p_r = 2.0 * (1.0 - normalCdf(ZigguratNormal::kTailStart));
  const double p_45 = 2.0 * (1.0 - normalCdf(4.5));
  EXPECT_NEAR(beyond_r, n * p_r, 5.0 * std::sqrt(n * p_r));
  EXPECT_NEAR(beyond_45, n * p_45, 5.0 * std::sqrt(n * p_45) + 2.0);

  // Kolmogorov-Smirnov: sqrt(n) D below 1.95 (p = 0.001).
  std::sort(samples.begin(), samples.end());
  double d = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double cdf = normalCdf(samples[static_cast<std::size_t>(i)]);
    d = std::max({d, cdf - i / n, (i + 1) / n - cdf});
  }
  EXPECT_LT(std::sqrt(n) * d, 1.95);
}

TEST(ZigguratNormal, TheTailBeyondRIsTheNormalTail) {
  // 20 million samples leave about 5800 beyond R, all from the tail sampler: their distribution
  // against P(|X| > t | |X| > R) (Kolmogorov-Smirnov) and their signs.
  const ZigguratNormal normal;
  std::mt19937_64 rng(77);
  const double r = ZigguratNormal::kTailStart;
  std::vector<double> tail;
  int negative = 0;
  for (int i = 0; i < 20000000; ++i) {
    const double s = normal(rng);
    if (std::fabs(s) <= r) continue;
    tail.push_back(std::fabs(s));
    negative += s < 0.0 ? 1 : 0;
  }
  const double n = static_cast<double>(tail.size());
  const double expected = 20000000.0 * 2.0 * (1.0 - normalCdf(r));
  EXPECT_NEAR(n, expected, 5.0 * std::sqrt(expected));
  EXPECT_NEAR(negative, n / 2.0, 5.0 * std::sqrt(n / 4.0));
  std::sort(tail.begin(), tail.end());
  const double beyond_r = std::erfc(r / std::sqrt(2.0));
  double d = 0.0;
  for (std::size_t i = 0; i < tail.size(); ++i) {
    const double cdf = 1.0 - std::erfc(tail[i] / std::sqrt(2.0)) / beyond_r;
    d = std::max({d, cdf - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - cdf});
  }
  EXPECT_LT(std::sqrt(n) * d, 1.95);
}

}  // namespace
}  // namespace lidar_active_slam::sim
