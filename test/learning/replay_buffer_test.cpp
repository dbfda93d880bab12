#include "lidar_active_slam/learning/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace lidar_active_slam::learning {
namespace {

FrameShape tinyShape() {
  FrameShape s;
  s.depth_height = 2;
  s.depth_width = 3;
  s.map_height = 2;
  s.map_width = 2;
  return s;
}

// The depth value that uint8 code c stands for (square-root scale on [0, 1]).
float depthOfCode(int c) { return static_cast<float>(c * c) / (255.0F * 255.0F); }

// A frame whose every value encodes its step number, so decoded stacks show which frame is where.
FrameId addStepFrames(PrioritisedReplay* replay, int step) {
  const FrameShape& s = replay->shape();
  std::vector<float> depth(s.depthSize(), depthOfCode(step % 256));
  std::vector<float> map(s.mapSize(), static_cast<float>((255 - step % 256)) / 255.0F);
  return replay->addFrames(depth.data(), map.data());
}

TEST(PrioritisedReplay, StoresFramesOnceAndDecodesStacks) {
  PrioritisedReplay replay(tinyShape(), 10, 0.6, 1e-3);
  FrameIdStack stack;
  std::vector<StackIds> stacks;
  for (int step = 0; step < 5; ++step) {
    stack.push(addStepFrames(&replay, step));
    stacks.push_back(stack.ids());
  }
  // The stack after the first frame repeats it; later ones are newest first.
  EXPECT_EQ(stacks[0], (StackIds{0, 0, 0}));
  EXPECT_EQ(stacks[1], (StackIds{1, 0, 0}));
  EXPECT_EQ(stacks[4], (StackIds{4, 3, 2}));
  std::vector<float> depth(3 * 6), map(3 * 4);
  replay.decode(stacks[4], depth.data(), map.data());
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(depth[c * 6], depthOfCode(4 - c), 1e-6);
    EXPECT_NEAR(map[c * 4 + 3], (255 - (4 - c)) / 255.0, 1e-6);
  }
  // Five steps, five frames: nothing copied per stack.
  EXPECT_GE(replay.frameCapacity(), 10U);
}

TEST(PrioritisedReplay, QuantisesWithinHalfAStepAndClampsOutOfRange) {
  FrameShape s = tinyShape();
  s.depth_max = 2.0F;
  PrioritisedReplay replay(s, 4, 0.6, 1e-3);
  std::vector<float> depth = {0.0F, 0.3F, 1.234F, 2.0F, -1.0F, 5.0F};
  std::vector<float> map = {0.5F, 0.25F, std::nanf(""), 1.0F};
  const FrameId id = replay.addFrames(depth.data(), map.data());
  std::vector<float> d(18), m(12);
  replay.decode({id, id, id}, d.data(), m.data());
  // Depth on the square-root scale: within half a code, R (sqrt(t) / 255 + 1 / (4 255^2)).
  for (int i = 0; i < 4; ++i) {
    const double t = depth[i] / 2.0;
    EXPECT_NEAR(d[i], depth[i], 2.0 * (std::sqrt(t) / 255.0 + 0.25 / (255.0 * 255.0)) + 1e-6) << i;
  }
  EXPECT_EQ(d[4], 0.0F);
  EXPECT_EQ(d[5], 2.0F);
  EXPECT_NEAR(m[0], 0.5F, 0.5 / 255.0 + 1e-6);
  EXPECT_EQ(m[2], 0.0F);
}

TEST(PrioritisedReplay, KeepsNearDepthFinerThanALinearCode) {
  // The compact card's 80 m range: a linear uint8 code steps 0.31 m, which makes 0.5 m and 0.6 m
  // from the sensor (the body corner is at 0.42 m) the same value.
  FrameShape s = tinyShape();
  s.depth_max = 1.0F;
  PrioritisedReplay replay(s, 4, 0.6, 1e-3);
  const std::vector<float> metres = {0.5F, 0.6F, 1.0F, 2.0F, 40.0F, 80.0F};
  std::vector<float> depth;
  for (float m : metres) depth.push_back(m / 80.0F);
  std::vector<float> map(4, 0.5F);
  const FrameId id = replay.addFrames(depth.data(), map.data());
  std::vector<float> d(18), m(12);
  replay.decode({id, id, id}, d.data(), m.data());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(d[i] * 80.0F, metres[i], 0.06F) << metres[i];
  EXPECT_GT(d[1] - d[0], 0.05F / 80.0F);
  EXPECT_NEAR(d[4] * 80.0F, 40.0F, 0.4F);
  EXPECT_EQ(d[5], 1.0F);
}

TEST(PrioritisedReplay, ABearingGuidesMinusOneIsCodeZeroAndNearDepthStaysFine) {
  // A card with a bearing guide clamps depth to [-1, 1]: -1 marks the guide, ranges are >= 0.
  FrameShape s = tinyShape();
  s.depth_min = -1.0F;
  s.depth_max = 1.0F;
  PrioritisedReplay replay(s, 4, 0.6, 1e-3);
  std::vector<float> depth = {-1.0F, 0.5F / 80.0F, 0.6F / 80.0F, 0.0F, std::nanf(""), 1.0F};
  std::vector<float> map(4, 0.5F);
  const FrameId id = replay.addFrames(depth.data(), map.data());
  std::vector<float> d(18), m(12);
  replay.decode({id, id, id}, d.data(), m.data());
  EXPECT_EQ(d[0], -1.0F);
  // 254 square-root codes over [0, 1]: 0.5 m and 0.6 m of 80 stay apart, as without the guide.
  EXPECT_NEAR(d[1] * 80.0F, 0.5F, 0.06F);
  EXPECT_NEAR(d[2] * 80.0F, 0.6F, 0.06F);
  EXPECT_GT(d[2] - d[1], 0.05F / 80.0F);
  EXPECT_EQ(d[3], 0.0F);
  EXPECT_EQ(d[4], 0.0F);  // NaN: the bottom of the range, not the guide
  EXPECT_EQ(d[5], 1.0F);
}

TEST(PrioritisedReplay, SamplesByPriorityWithImportanceWeights) {
  PrioritisedReplay replay(tinyShape(), 4, 0.6, 1e-3);
  const FrameId f = addStepFrames(&replay, 0);
  for (int i = 0; i < 4; ++i) {
    Transition t;
    t.state = t.next_state = {f, f, f};
    t.linear_action = static_cast<std::uint8_t>(i);
    replay.add(t);
  }
  // New transitions come in at the running maximum (1 at first).
  for (std::size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(replay.priority(i), 1.0);
  const std::vector<float> delta = {0.0F, 1.0F, 3.0F, -7.0F};
  replay.updatePriorities({0, 1, 2, 3}, delta);
  std::vector<double> p(4);
  double total = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    p[i] = std::pow(std::fabs(delta[i]) + 1e-3, 0.6);
    total += p[i];
    EXPECT_NEAR(replay.priority(i), p[i], 1e-9);
  }
  std::mt19937_64 rng(5);
  std::vector<int> counts(4, 0);
  const int rounds = 20000;
  const double beta = 0.4;
  for (int r = 0; r < rounds; ++r) {
    const ReplayBatch batch = replay.sample(4, beta, rng);
    double max_w = 0.0;
    for (std::size_t b = 0; b < 4; ++b) {
      max_w = std::max(max_w, std::pow(4.0 * p[batch.indices[b]] / total, -beta));
    }
    for (std::size_t b = 0; b < 4; ++b) {
      ++counts[batch.indices[b]];
      EXPECT_EQ(batch.linear_action[b], static_cast<int>(batch.indices[b]));
      const double w = std::pow(4.0 * p[batch.indices[b]] / total, -beta) / max_w;
      ASSERT_NEAR(batch.weights[b], w, 1e-5);
    }
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(counts[i] / (4.0 * rounds), p[i] / total, 0.01) << i;
  }
  // The maximum seen so far is what the next transition gets.
  Transition t;
  t.state = t.next_state = {f, f, f};
  replay.add(t);
  EXPECT_NEAR(replay.priority(0), std::pow(7.001, 0.6), 1e-9);
}

TEST(PrioritisedReplay, StratifiedSamplingCoversEverySlice) {
  PrioritisedReplay replay(tinyShape(), 8, 1.0, 1e-3);
  const FrameId f = addStepFrames(&replay, 0);
  for (int i = 0; i < 8; ++i) {
    Transition t;
    t.state = t.next_state = {f, f, f};
    replay.add(t);
  }
  // Equal priorities and 8 slices: every transition is drawn exactly once.
  std::mt19937_64 rng(1);
  for (int r = 0; r < 50; ++r) {
    ReplayBatch batch = replay.sample(8, 0.4, rng);
    std::sort(batch.indices.begin(), batch.indices.end());
    for (std::size_t i = 0; i < 8; ++i) ASSERT_EQ(batch.indices[i], i);
  }
}

TEST(PrioritisedReplay, RingOverwritesOldestAndNeverServesLostFrames) {
  PrioritisedReplay replay(tinyShape(), 3, 0.6, 1e-3);
  const std::size_t frames = replay.frameCapacity();
  FrameIdStack stack;
  stack.push(addStepFrames(&replay, 0));
  const StackIds first = stack.ids();
  Transition old;
  old.state = old.next_state = first;
  replay.add(old);
  for (std::size_t i = 1; i <= frames; ++i) stack.push(addStepFrames(&replay, static_cast<int>(i)));
  EXPECT_FALSE(replay.holds(first[0]));
  Transition stale;
  stale.state = first;
  stale.next_state = stack.ids();
  EXPECT_THROW(replay.add(stale), std::invalid_argument);
  for (int i = 0; i < 3; ++i) {
    Transition t;
    t.state = t.next_state = stack.ids();
    t.reward = static_cast<float>(i + 1);
    replay.add(t);
  }
  EXPECT_EQ(replay.size(), 3U);
  std::mt19937_64 rng(2);
  const ReplayBatch batch = replay.sample(30, 0.4, rng);
  for (std::size_t b = 0; b < batch.size(); ++b) EXPECT_GT(batch.reward[b], 0.0F);
}

TEST(PrioritisedReplay, RejectsBadArguments) {
  EXPECT_THROW(PrioritisedReplay(tinyShape(), 0, 0.6, 1e-3), std::invalid_argument);
  EXPECT_THROW(PrioritisedReplay(tinyShape(), 4, 1.5, 1e-3), std::invalid_argument);
  EXPECT_THROW(PrioritisedReplay(tinyShape(), 4, 0.6, 0.0), std::invalid_argument);
  PrioritisedReplay replay(tinyShape(), 4, 0.6, 1e-3);
  std::mt19937_64 rng(1);
  EXPECT_THROW(replay.sample(2, 0.4, rng), std::logic_error);
  EXPECT_THROW(replay.updatePriorities({0}, {1.0F, 2.0F}), std::invalid_argument);
  Transition t;
  t.state = t.next_state = {7, 7, 7};  // no frame 7 yet
  EXPECT_THROW(replay.add(t), std::invalid_argument);
}

TEST(NStepAccumulator, SumsDiscountedRewardsAndFlushesAtEpisodeEnd) {
  const double g = 0.9;
  NStepAccumulator acc(3, g);
  auto ids = [](FrameId i) { return StackIds{i, i, i}; };
  EXPECT_TRUE(acc.push(ids(0), 1, 2, 1.0, ids(1), false, false).empty());
  EXPECT_TRUE(acc.push(ids(1), 1, 2, 2.0, ids(2), false, false).empty());
  auto out = acc.push(ids(2), 1, 2, 4.0, ids(3), false, false);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].state, ids(0));
  EXPECT_EQ(out[0].next_state, ids(3));
  EXPECT_NEAR(out[0].reward, 1.0 + g * 2.0 + g * g * 4.0, 1e-5);
  EXPECT_NEAR(out[0].discount, g * g * g, 1e-6);
  // Terminal: the two pending ones and this one come out with discount 0.
  out = acc.push(ids(3), 0, 0, 8.0, ids(4), true, true);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[0].state, ids(1));
  EXPECT_NEAR(out[0].reward, 2.0 + g * 4.0 + g * g * 8.0, 1e-5);
  EXPECT_NEAR(out[2].reward, 8.0, 1e-6);
  for (const Transition& t : out) {
    EXPECT_EQ(t.next_state, ids(4));
    EXPECT_EQ(t.discount, 0.0F);
  }
  // A cut-off episode bootstraps with gamma^m from the last state.
  acc.push(ids(10), 0, 0, 1.0, ids(11), false, false, true);
  out = acc.push(ids(11), 0, 0, 1.0, ids(12), false, true);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[0].discount, g * g, 1e-6);
  EXPECT_NEAR(out[1].discount, g, 1e-6);
  EXPECT_TRUE(out[0].demonstration);
  EXPECT_FALSE(out[1].demonstration);
}

TEST(NStepAccumulator, CarriesTheTeachersLabelOfTheFirstStep) {
  NStepAccumulator acc(2, 0.9);
  auto ids = [](FrameId i) { return StackIds{i, i, i}; };
  // The agent's step with advice (8, 1), then a plain one, then the teacher's own step.
  EXPECT_TRUE(acc.push(ids(0), 3, 4, 1.0, ids(1), false, false, false, {8, 1}).empty());
  auto out = acc.push(ids(1), 5, 6, 1.0, ids(2), false, false);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_TRUE(out[0].demonstration);
  EXPECT_EQ(out[0].linear_action, 3);
  EXPECT_EQ(out[0].expert_linear, 8);
  EXPECT_EQ(out[0].expert_angular, 1);
  out = acc.push(ids(2), 7, 2, 1.0, ids(3), false, true, true);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_FALSE(out[0].demonstration);
  EXPECT_TRUE(out[1].demonstration);
  EXPECT_EQ(out[1].expert_linear, 7);  // a demonstration is labelled with its own action
  EXPECT_EQ(out[1].expert_angular, 2);
  EXPECT_THROW(acc.push(ids(4), 0, 0, 0.0, ids(5), false, false, false, {9, 256}),
               std::invalid_argument);
  EXPECT_THROW(acc.push(ids(4), 0, 0, 0.0, ids(5), false, false, false, {-1, 3}),
               std::invalid_argument);
}

TEST(NStepAccumulator, OneStepIsPlainTd) {
  NStepAccumulator acc(1, 0.99);
  const auto out = acc.push({1, 1, 1}, 3, 4, -2.5, {2, 2, 2}, false, false);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].reward, -2.5F);
  EXPECT_NEAR(out[0].discount, 0.99, 1e-7);
  EXPECT_EQ(out[0].linear_action, 3);
  EXPECT_EQ(out[0].angular_action, 4);
  EXPECT_THROW(NStepAccumulator(0, 0.99), std::invalid_argument);
  EXPECT_THROW(NStepAccumulator(3, 1.5), std::invalid_argument);
  EXPECT_THROW(acc.push({1, 1, 1}, 300, 0, 0.0, {2, 2, 2}, false, false), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::learning
