#include "lidar_active_slam/common/latency_breakdown.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::common {
namespace {

TEST(Quantile, MatchesOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0, 5.0}, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0, 5.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({0.0, 10.0}, 0.9), 9.0);
}

TEST(LatencyBreakdown, SplitsEachChainIntoItsStages) {
  LatencyBreakdown chain({"scan", "depth image", "cmd_vel"});
  // Scan k arrives at 10 k s; depth image 2 + k ms later; cmd_vel 5 ms after that.
  for (int k = 0; k < 5; ++k) {
    const std::int64_t stamp = 1000000000LL * k;
    chain.arrived(0, stamp, 10.0 * k);
    chain.arrived(1, stamp, 10.0 * k + 0.002 + 0.001 * k);
    EXPECT_TRUE(chain.complete(stamp, 10.0 * k + 0.007 + 0.001 * k));
  }
  const auto s = chain.summary();
  EXPECT_EQ(s.samples, 5u);
  EXPECT_NEAR(s.median_ms, 9.0, 1e-9);
  EXPECT_NEAR(s.max_ms, 11.0, 1e-9);
  ASSERT_EQ(s.median_share_ms.size(), 2u);
  EXPECT_NEAR(s.median_share_ms[0], 4.0, 1e-9);
  EXPECT_NEAR(s.median_share_ms[1], 5.0, 1e-9);
  EXPECT_EQ(s.shares[0], "scan -> depth image");
  EXPECT_NE(LatencyBreakdown::describe(s).find("median 9.0 ms"), std::string::npos);
}

TEST(LatencyBreakdown, FollowsAScanThroughAStageThatRestampsIt) {
  // scan -> de-skewed cloud (stamped at the sweep's end, 99.5 ms later) -> image -> cmd_vel.
  LatencyBreakdown chain({"scan", "de-skewed", "depth image", "cmd_vel"});
  const std::int64_t shift = 99500000LL;
  const std::int64_t max_shift = 150000000LL;
  for (int k = 0; k < 3; ++k) {
    const std::int64_t stamp = 100000000LL * k;  // 10 Hz sweeps
    chain.arrived(0, stamp, 0.1 * k + 0.100);
  }
  // The de-skewed cloud of sweep 1 (stamp 0.1 s, end 0.1995 s): the newest open scan at or before
  // its end is sweep 1, not sweep 2 (stamped 0.2 s, after it).
  EXPECT_TRUE(chain.restamped(1, 100000000LL + shift, 0.215, max_shift));
  chain.arrived(2, 100000000LL + shift, 0.218);
  EXPECT_TRUE(chain.complete(100000000LL + shift, 0.223));
  // Sweep 0's cloud after sweep 1's: sweep 1 is closed, so it goes to sweep 0.
  EXPECT_TRUE(chain.restamped(1, shift, 0.230, max_shift));
  chain.arrived(2, shift, 0.231);
  EXPECT_TRUE(chain.complete(shift, 0.232));
  // Nothing open within max_shift before it: refused.
  EXPECT_FALSE(chain.restamped(1, 900000000LL, 0.3, max_shift));
  // Stage 0 cannot be restamped; a stage sees a scan once.
  EXPECT_FALSE(chain.restamped(0, 200000000LL, 0.3, max_shift));
  EXPECT_TRUE(chain.restamped(1, 200000000LL + shift, 0.31, max_shift));
  EXPECT_FALSE(chain.restamped(1, 200000000LL + shift + 1, 0.32, max_shift));
  const auto s = chain.summary();
  ASSERT_EQ(s.samples, 2u);
  EXPECT_NEAR(s.max_ms, 132.0, 1e-6);  // sweep 0: 0.232 - 0.100 s
  EXPECT_NEAR(s.median_ms, 0.5 * (23.0 + 132.0), 1e-6);
}

TEST(LatencyBreakdown, DropsIncompleteAndDisorderedChains) {
  LatencyBreakdown chain({"scan", "depth image", "cmd_vel"});
  EXPECT_FALSE(chain.complete(7, 1.0)) << "never seen";
  chain.arrived(0, 8, 1.0);
  EXPECT_FALSE(chain.complete(8, 1.1)) << "depth image stage missing";
  chain.arrived(0, 9, 2.0);
  chain.arrived(1, 9, 1.5);
  EXPECT_FALSE(chain.complete(9, 2.1)) << "stage before the scan";
  chain.arrived(0, 10, 3.0);
  chain.arrived(1, 10, 3.01);
  chain.arrived(1, 10, 3.05);  // a repeat: the first sighting counts
  EXPECT_TRUE(chain.complete(10, 3.02));
  EXPECT_FALSE(chain.complete(10, 3.03)) << "completed twice";
  EXPECT_EQ(chain.summary().samples, 1u);
  EXPECT_NEAR(chain.summary().median_ms, 20.0, 1e-9);
}

TEST(LatencyBreakdown, KeepsOnlyTheNewestPendingScans) {
  LatencyBreakdown chain({"scan", "cmd_vel"}, 3);
  for (int k = 0; k < 5; ++k) chain.arrived(0, k, k);
  EXPECT_FALSE(chain.complete(0, 10.0));
  EXPECT_FALSE(chain.complete(1, 10.0));
  EXPECT_TRUE(chain.complete(4, 10.0));
  EXPECT_THROW(LatencyBreakdown({"one"}), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::common
