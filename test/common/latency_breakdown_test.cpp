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

TEST(LatencyBreakdown, CountsOnlyCompleteChainsAndSaysWhatWasMissing) {
  LatencyBreakdown chain({"scan", "depth image", "cmd_vel"});
  EXPECT_FALSE(chain.complete(7, 1.0)) << "never seen";
  chain.arrived(0, 8, 1.0);
  EXPECT_FALSE(chain.complete(8, 1.1)) << "depth image stage missing";
  chain.arrived(0, 10, 3.0);
  chain.arrived(1, 10, 3.01);
  chain.arrived(1, 10, 3.05);  // a repeat: the first sighting counts
  EXPECT_TRUE(chain.complete(10, 3.02));
  EXPECT_FALSE(chain.complete(10, 3.03)) << "completed twice";
  const auto s = chain.summary();
  EXPECT_EQ(s.samples, 1u);
  EXPECT_EQ(s.decisions, 3u);
  EXPECT_NEAR(s.median_ms, 20.0, 1e-9);
  ASSERT_EQ(s.drops.missing.size(), 3u);
  EXPECT_EQ(s.drops.missing[0], 1u);  // stamp 7
  EXPECT_EQ(s.drops.missing[1], 2u);  // stamps 7 and 8
  EXPECT_EQ(s.drops.missing[2], 0u);
  const std::string text = LatencyBreakdown::describe(s);
  EXPECT_NE(text.find("2 of 3 decisions not counted"), std::string::npos) << text;
  EXPECT_NE(text.find("2 without stage 1"), std::string::npos) << text;
}

// The probe sees the depth image after policy_node did (two subscribers of one topic), even after
// the decision: the chain waits for the late sighting, and the image's time is taken as the
// policy's receipt (it was published before either saw it). Such chains used to be dropped.
TEST(LatencyBreakdown, TakesLateSightingsOfTheProbe) {
  LatencyBreakdown chain({"scan", "depth image", "policy receives", "cmd_vel"});
  chain.arrived(0, 1, 10.000);
  chain.arrived(2, 1, 10.004);               // policy_node's receipt
  EXPECT_FALSE(chain.complete(1, 10.006));   // the probe has not seen the image yet
  EXPECT_TRUE(chain.arrived(1, 1, 10.007));  // now it has: counted
  chain.arrived(0, 2, 10.100);
  chain.arrived(1, 2, 10.103);
  chain.arrived(2, 2, 10.102);  // policy_node before the probe
  EXPECT_TRUE(chain.complete(2, 10.105));
  const auto s = chain.summary();
  ASSERT_EQ(s.samples, 2u);
  EXPECT_EQ(s.decisions, 2u);
  EXPECT_EQ(s.drops.reordered, 2u);
  ASSERT_EQ(s.drops.clamped.size(), 4u);
  EXPECT_EQ(s.drops.clamped[0], 0u);
  EXPECT_EQ(s.drops.clamped[1], 2u);  // the image, in both chains
  EXPECT_EQ(s.drops.clamped[2], 0u);
  EXPECT_NEAR(s.max_ms, 6.0, 1e-6);
  EXPECT_NEAR(s.median_share_ms[0], 3.0, 1e-6);  // scan -> image: 4 and 2 ms
  EXPECT_NEAR(s.median_share_ms[1], 0.0, 1e-6);  // image -> receipt, clamped
  EXPECT_NEAR(s.median_share_ms[2], 2.5, 1e-6);  // receipt -> cmd_vel: 2 and 3 ms
  EXPECT_NE(LatencyBreakdown::describe(s).find("2 counted chains had a sighting after"),
            std::string::npos);
}

// A re-stamping stage seen by the probe after the image (and after the decision) still joins its
// scan: the scan's chain goes on under the new stamp, joined with what the image and the decision
// saw there.
TEST(LatencyBreakdown, JoinsALateRestampedSighting) {
  LatencyBreakdown chain({"scan", "de-skewed", "depth image", "cmd_vel"});
  const std::int64_t shift = 99500000LL, max_shift = 150000000LL, start = 1000000000LL;
  chain.arrived(0, start, 1.000);
  chain.arrived(2, start + shift, 1.130);
  EXPECT_FALSE(chain.complete(start + shift, 1.133));
  EXPECT_TRUE(chain.restamped(1, start + shift, 1.140, max_shift));
  const auto s = chain.summary();
  ASSERT_EQ(s.samples, 1u);
  EXPECT_NEAR(s.median_ms, 133.0, 1e-6);
  EXPECT_NEAR(s.median_share_ms[0], 130.0, 1e-6);  // the cloud taken at the image's sighting
  EXPECT_NEAR(s.median_share_ms[1], 0.0, 1e-6);
  // The entry under the new stamp is not a scan: a restamp never takes it for one.
  chain.arrived(2, 5 * start, 2.0);
  EXPECT_FALSE(chain.restamped(1, 5 * start, 2.01, max_shift));
  EXPECT_EQ(chain.summary().drops.restamp_unmatched, 1u);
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
