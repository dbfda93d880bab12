// The policy on the compact card: observation stacks, dueling action selection on hand-made
// values, the speed cap, and every reason the controller stops the robot.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_active_slam/policy/beta_consistency.hpp"
#include "lidar_active_slam/policy/policy_controller.hpp"

namespace lidar_active_slam::policy {
namespace {

const std::string kModels = std::string(LAS_SOURCE_DIR) + "/models/";

PolicyConfig compactConfig() {
  PolicyConfig config;
  config.model_card = kModels + "compact.yaml";
  return config;
}

Frame constantFrame(int h, int w, float value) {
  return Frame{h, w, std::vector<float>(static_cast<std::size_t>(h) * w, value)};
}

std::string refusal(const PolicyConfig& config) {
  try {
    Policy policy(config);
  } catch (const std::exception& error) {
    return error.what();
  }
  return "no error";
}

TEST(FrameStack, NormalisesAndStacksNewestFirst) {
  nn::InputSpec spec;
  spec.channels = 3;
  spec.height = 2;
  spec.width = 2;
  spec.normalisation = {80.0, 0.0, 1.0, 1.0};
  FrameStack stack(spec, "depth image");
  stack.push(Frame{2, 2, {0.0F, 40.0F, 160.0F, std::numeric_limits<float>::quiet_NaN()}});
  const nn::Tensor& first = stack.tensor();
  EXPECT_FLOAT_EQ(first[0], 0.0F);
  EXPECT_FLOAT_EQ(first[1], 0.5F);
  EXPECT_FLOAT_EQ(first[2], 1.0F);      // clamped
  EXPECT_FLOAT_EQ(first[3], 1.0F);      // NaN: non_finite
  EXPECT_FLOAT_EQ(first[4 + 1], 0.5F);  // one frame fills every channel
  stack.push(constantFrame(2, 2, 8.0F));
  const nn::Tensor& second = stack.tensor();
  EXPECT_FLOAT_EQ(second[0], 0.1F);      // newest in channel 0
  EXPECT_FLOAT_EQ(second[4 + 1], 0.5F);  // the older frame in channel 1
  EXPECT_FLOAT_EQ(second[8 + 1], 0.5F);  // and repeated while the stack fills
  stack.push(constantFrame(2, 2, 16.0F));
  stack.push(constantFrame(2, 2, 24.0F));
  EXPECT_FLOAT_EQ(stack.tensor()[0], 0.3F);
  EXPECT_FLOAT_EQ(stack.tensor()[8], 0.1F);  // the first frame fell out
}

TEST(FrameStack, AveragesALargerMapDownToTheCardSize) {
  nn::InputSpec spec;
  spec.channels = 1;
  spec.height = 1;
  spec.width = 2;
  spec.normalisation = {1.0, 0.0, 1.0, 0.5};
  FrameStack stack(spec, "local map");
  // 2 x 4 -> 1 x 2: left block {0, 1, 0.5, 0.5}, right block {1, 1, 1, NaN -> 0.5}.
  stack.push(Frame{
      2, 4, {0.0F, 1.0F, 1.0F, 1.0F, 0.5F, 0.5F, 1.0F, std::numeric_limits<float>::quiet_NaN()}});
  EXPECT_FLOAT_EQ(stack.tensor()[0], 0.5F);
  EXPECT_FLOAT_EQ(stack.tensor()[1], 0.875F);
}

TEST(FrameStack, AnyOccupiedPoolingShowsASingleOccupiedCell) {
  nn::InputSpec spec;
  spec.channels = 1;
  spec.height = 1;
  spec.width = 2;
  spec.normalisation = {1.0, 0.0, 1.0, 0.5};
  // 4 x 8 -> 1 x 2: the left 4 x 4 block free but one occupied cell (a table leg), the right one
  // half free, half unknown.
  std::vector<float> cells(32, 0.0F);
  cells[1 * 8 + 2] = 1.0F;
  for (int r = 0; r < 4; ++r) {
    for (int c = 6; c < 8; ++c) cells[static_cast<std::size_t>(r * 8 + c)] = 0.5F;
  }
  FrameStack mean(spec, "local map");
  mean.push(Frame{4, 8, cells});
  EXPECT_FLOAT_EQ(mean.tensor()[0], 1.0F / 16.0F);  // the mean hides it: 0.06
  EXPECT_FLOAT_EQ(mean.tensor()[1], 0.25F);
  spec.pooling = "any_occupied";
  FrameStack occupied(spec, "local map");
  occupied.push(Frame{4, 8, cells});
  EXPECT_FLOAT_EQ(occupied.tensor()[0], 1.0F);   // occupied
  EXPECT_FLOAT_EQ(occupied.tensor()[1], 0.25F);  // no occupied cell: still the mean
}

TEST(FrameStack, RefusesFramesThatCannotBecomeTheInput) {
  nn::InputSpec spec;
  spec.height = 16;
  spec.width = 256;
  FrameStack stack(spec, "depth image");
  EXPECT_THROW(stack.push(constantFrame(16, 255, 1.0F)), std::invalid_argument);
  EXPECT_THROW(stack.push(constantFrame(32, 256, 1.0F)), std::invalid_argument);  // not square
  EXPECT_THROW(stack.push(Frame{16, 256, {1.0F}}), std::invalid_argument);
  try {
    stack.push(constantFrame(8, 256, 1.0F));
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(
        std::string(error.what()).find("depth image is 8 x 256 but the model card wants 16 x 256"),
        std::string::npos);
  }
  EXPECT_TRUE(stack.empty());
}

TEST(Policy, DecidesWithCappedSpeedFromTheActionTables) {
  PolicyConfig config = compactConfig();
  config.max_linear_speed = 0.3;
  Policy policy(config);
  policy.observations().depth.push(constantFrame(16, 256, 10.0F));
  policy.observations().map.push(constantFrame(256, 256, 0.5F));
  const Decision d = policy.decide();
  ASSERT_TRUE(d.ok) << d.reason;
  const nn::ModelCard& card = policy.card();
  EXPECT_EQ(d.linear_index, argmax(d.q.linear));
  EXPECT_DOUBLE_EQ(d.chosen_linear_velocity, card.linear_actions[d.linear_index]);
  EXPECT_DOUBLE_EQ(d.linear_velocity, std::min(card.linear_actions[d.linear_index], 0.3));
  EXPECT_EQ(d.speed_capped, card.linear_actions[d.linear_index] > 0.3);
  EXPECT_DOUBLE_EQ(d.angular_velocity, card.angular_actions[d.angular_index]);
  EXPECT_GT(d.inference_ms, 0.0);
}

TEST(Policy, DuelingAndSelectionOnHandMadeValues) {
  // Make the advantage streams' last layers output their biases only: A1 = bias, V = bias.
  Policy policy(compactConfig());
  nn::DualBranchQNetwork& net = policy.network();
  const auto set_output = [](nn::Sequential& stream, const std::vector<float>& values) {
    auto& last = dynamic_cast<nn::NoisyLinear&>(*stream.layers().back());
    last.weight_mu.fill(0.0F);
    for (std::size_t i = 0; i < values.size(); ++i) last.bias_mu[i] = values[i];
  };
  set_output(net.valueStream(), {2.0F});
  set_output(net.linearAdvantageStream(), {0, 1, 2, 3, 9, 3, 2, 1, 0});
  set_output(net.angularAdvantageStream(), {0, 0, 0, 0, 0, 0, 0, 0, 4.5F});
  policy.observations().depth.push(constantFrame(16, 256, 10.0F));
  policy.observations().map.push(constantFrame(64, 64, 0.0F));
  const Decision d = policy.decide();
  ASSERT_TRUE(d.ok);
  EXPECT_FLOAT_EQ(d.q.linear[4], 2.0F + 9.0F - 21.0F / 9.0F);  // eq. 3
  EXPECT_FLOAT_EQ(d.q.angular[0], 2.0F - 0.5F);
  EXPECT_EQ(d.linear_index, 4);
  EXPECT_DOUBLE_EQ(d.linear_velocity, 0.8);  // the 0.8 m/s action
  EXPECT_EQ(d.angular_index, 8);
  EXPECT_NEAR(d.angular_velocity, M_PI / 3.0, 1e-12);
}

TEST(Policy, TheSafetyMaskReplacesAForbiddenChoice) {
  // As above: linear 4 (0.8 m/s) and angular 8 score highest.
  Policy policy(compactConfig());
  nn::DualBranchQNetwork& net = policy.network();
  const auto set_output = [](nn::Sequential& stream, const std::vector<float>& values) {
    auto& last = dynamic_cast<nn::NoisyLinear&>(*stream.layers().back());
    last.weight_mu.fill(0.0F);
    for (std::size_t i = 0; i < values.size(); ++i) last.bias_mu[i] = values[i];
  };
  set_output(net.valueStream(), {2.0F});
  set_output(net.linearAdvantageStream(), {0, 1, 2, 3, 9, 3, 2, 1, 0});
  set_output(net.angularAdvantageStream(), {0, 0, 0, 0, 0, 0, 0, 0, 4.5F});
  policy.observations().depth.push(constantFrame(16, 256, 10.0F));
  policy.observations().map.push(constantFrame(64, 64, 0.0F));
  // Every action with linear index >= 4 forbidden: the best allowed pair is (3, 8).
  std::vector<std::uint8_t> allowed(81, 1);
  for (int i = 4; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) allowed[static_cast<std::size_t>(i * 9 + j)] = 0;
  }
  const Decision d = policy.decide(allowed);
  ASSERT_TRUE(d.ok) << d.reason;
  EXPECT_EQ(d.linear_index, 3);
  EXPECT_EQ(d.angular_index, 8);
  EXPECT_TRUE(d.masked);
  EXPECT_DOUBLE_EQ(d.linear_velocity, policy.card().linear_actions[3]);
  // Nothing allowed: the stop action (slowest linear, smallest turn).
  const Decision stop = policy.decide(std::vector<std::uint8_t>(81, 0));
  ASSERT_TRUE(stop.ok);
  EXPECT_TRUE(stop.all_masked);
  EXPECT_EQ(stop.linear_index, policy.stopLinearIndex());
  EXPECT_EQ(stop.linear_index, 0);
  EXPECT_EQ(stop.angular_index, 4);
  // A mask of the wrong size is no decision.
  const Decision bad = policy.decide(std::vector<std::uint8_t>(80, 1));
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.reason.find("action mask"), std::string::npos);
}

// Review defect: the default cap of 0.8 m/s folded five of the nine linear actions into one, and
// the published decision differed from what was executed. By default every action of the card's
// table is executed as chosen.
TEST(Policy, TheDefaultExecutesTheWholeActionTable) {
  EXPECT_DOUBLE_EQ(PolicyConfig{}.max_linear_speed, 0.0);
  Policy policy(compactConfig());
  auto& last =
      dynamic_cast<nn::NoisyLinear&>(*policy.network().linearAdvantageStream().layers().back());
  last.weight_mu.fill(0.0F);
  policy.observations().depth.push(constantFrame(16, 256, 10.0F));
  policy.observations().map.push(constantFrame(64, 64, 0.0F));
  const nn::ModelCard& card = policy.card();
  for (int i = 0; i < static_cast<int>(card.linear_actions.size()); ++i) {
    last.bias_mu.fill(0.0F);
    last.bias_mu[i] = 5.0F;
    const Decision d = policy.decide();
    ASSERT_TRUE(d.ok) << d.reason;
    EXPECT_EQ(d.linear_index, i);
    EXPECT_DOUBLE_EQ(d.linear_velocity, card.linear_actions[i]);
    EXPECT_DOUBLE_EQ(d.chosen_linear_velocity, card.linear_actions[i]);
    EXPECT_FALSE(d.speed_capped);
  }
  PolicyConfig capped = compactConfig();
  capped.max_linear_speed = -1.0;
  EXPECT_NE(capped.validate().find("max_linear_speed"), std::string::npos);
}

TEST(Policy, NaNOutputsAreNoDecision) {
  Policy policy(compactConfig());
  auto& last = dynamic_cast<nn::NoisyLinear&>(*policy.network().valueStream().layers().back());
  last.bias_mu[0] = std::numeric_limits<float>::quiet_NaN();
  policy.observations().depth.push(constantFrame(16, 256, 10.0F));
  policy.observations().map.push(constantFrame(64, 64, 0.0F));
  const Decision d = policy.decide();
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.reason, "the network returned NaN or infinite Q values");
}

TEST(Policy, NoisyActingChangesWithTheNoise) {
  PolicyConfig config = compactConfig();
  config.noisy = true;
  Policy policy(config);
  policy.observations().depth.push(constantFrame(16, 256, 10.0F));
  policy.observations().map.push(constantFrame(64, 64, 0.5F));
  const Decision a = policy.decide();
  const Decision b = policy.decide();
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_NE(a.q.linear, b.q.linear);
}

TEST(Policy, BadModelsAreRefusedWithTheReason) {
  PolicyConfig config = compactConfig();
  config.model_card = "";
  EXPECT_NE(refusal(config).find("model_card is empty"), std::string::npos);
  config.model_card = "/nonexistent.yaml";
  EXPECT_NE(refusal(config).find("cannot read model card /nonexistent.yaml"), std::string::npos);
  config = compactConfig();
  config.weights = "/nonexistent.safetensors";
  EXPECT_NE(refusal(config).find("cannot open"), std::string::npos);
  // The compact card with weights generated for another card.
  const std::string path = std::filesystem::temp_directory_path() / "las_policy_other.safetensors";
  {
    nn::ModelCard card = nn::ModelCard::fromFile(kModels + "compact.yaml");
    card.map_branch[card.map_branch.size() - 2].out = 128;  // a narrower map feature layer
    nn::DualBranchQNetwork other(card);
    other.saveWeights(path);
  }
  config.weights = path;
  EXPECT_NE(refusal(config).find(
                "tensor 'angular_advantage.0.weight_mu' has shape [128, 384] but the card "
                "wants [128, 512]"),
            std::string::npos)
      << refusal(config);
  std::filesystem::remove(path);
  config = compactConfig();
  config.beta = 2.0;
  EXPECT_NE(refusal(config).find("beta = 2"), std::string::npos);
  config = compactConfig();
  config.linear_precision = "int4";
  EXPECT_NE(refusal(config).find("linear_precision = 'int4'"), std::string::npos);
}

class Controller : public ::testing::Test {
 protected:
  Controller() : policy_(compactConfig()), controller_(&policy_, 0.5) {}
  Policy policy_;
  PolicyController controller_;
  const Frame depth_ = constantFrame(16, 256, 12.0F);
  const Frame map_ = constantFrame(256, 256, 0.5F);
};

TEST_F(Controller, DrivesWhenBothInputsAreFresh) {
  EXPECT_EQ(controller_.onLocalMap(map_, 10.0), "");
  const DriveCommand c = controller_.onDepthImage(depth_, 10.1);
  ASSERT_TRUE(c.publish);
  EXPECT_FALSE(c.stop) << c.stop_reason;
  EXPECT_GT(c.linear, 0.0);
  EXPECT_TRUE(c.decision.ok);
  EXPECT_FALSE(controller_.onTimer(10.2).publish);  // fresh: the timer stays quiet
}

TEST_F(Controller, StopsWithoutAMap) {
  const DriveCommand c = controller_.onDepthImage(depth_, 1.0);
  EXPECT_TRUE(c.publish && c.stop);
  EXPECT_EQ(c.stop_reason, "no local map received yet");
  // Depth images arrive, so the timer leaves the answer to the depth callback.
  EXPECT_FALSE(controller_.onTimer(1.1).publish);
}

TEST_F(Controller, StopsOnAStaleMap) {
  controller_.onLocalMap(map_, 1.0);
  const DriveCommand c = controller_.onDepthImage(depth_, 1.7);
  EXPECT_TRUE(c.stop);
  EXPECT_EQ(c.stop_reason, "the local map is 0.70 s old (max_input_age 0.50 s)");
  // Fresh again: drives from the new map on.
  controller_.onLocalMap(map_, 1.8);
  EXPECT_FALSE(controller_.onDepthImage(depth_, 1.85).stop);
}

TEST_F(Controller, TheTimerStopsTheRobotWhenDepthImagesStop) {
  const DriveCommand none = controller_.onTimer(0.0);
  EXPECT_TRUE(none.publish && none.stop);
  EXPECT_EQ(none.stop_reason, "no depth image received yet");
  controller_.onLocalMap(map_, 5.0);
  EXPECT_FALSE(controller_.onDepthImage(depth_, 5.0).stop);
  EXPECT_FALSE(controller_.onTimer(5.4).publish);
  const DriveCommand late = controller_.onTimer(5.6);
  EXPECT_TRUE(late.publish && late.stop);
  EXPECT_EQ(late.stop_reason, "the depth image is 0.60 s old (max_input_age 0.50 s)");
}

TEST_F(Controller, MalformedInputsStopTheRobot) {
  controller_.onLocalMap(map_, 1.0);
  const DriveCommand bad_depth = controller_.onDepthImage(constantFrame(16, 100, 1.0F), 1.1);
  EXPECT_TRUE(bad_depth.stop);
  EXPECT_NE(bad_depth.stop_reason.find("depth image refused"), std::string::npos);
  EXPECT_NE(controller_.onLocalMap(constantFrame(100, 100, 0.0F), 1.2), "");
  const DriveCommand after_bad_map = controller_.onDepthImage(depth_, 1.25);
  EXPECT_TRUE(after_bad_map.stop);
  EXPECT_NE(after_bad_map.stop_reason.find("the last local map was refused"), std::string::npos);
}

TEST_F(Controller, AFailedForwardPassStopsTheRobot) {
  auto& last = dynamic_cast<nn::NoisyLinear&>(*policy_.network().valueStream().layers().back());
  last.bias_mu[0] = std::numeric_limits<float>::infinity();
  controller_.onLocalMap(map_, 1.0);
  const DriveCommand c = controller_.onDepthImage(depth_, 1.1);
  EXPECT_TRUE(c.publish && c.stop);
  EXPECT_EQ(c.stop_reason, "the network returned NaN or infinite Q values");
  EXPECT_EQ(c.linear, 0.0);
  EXPECT_EQ(c.angular, 0.0);
}

TEST_F(Controller, TimeGoingBackwardsForgetsTheInputsAndStops) {
  controller_.onLocalMap(map_, 100.0);
  ASSERT_FALSE(controller_.onDepthImage(depth_, 100.1).stop);
  // A simulator reset: the clock restarts at 2 s. Without the reset the old map (stamped 100 s on
  // the old timeline) would look fresh for 98 s.
  const DriveCommand reset = controller_.onDepthImage(depth_, 2.0);
  EXPECT_TRUE(reset.publish && reset.stop);
  EXPECT_NE(reset.stop_reason.find("time went backwards by 98.10 s"), std::string::npos)
      << reset.stop_reason;
  const DriveCommand no_map = controller_.onDepthImage(depth_, 2.1);
  EXPECT_TRUE(no_map.stop);
  EXPECT_EQ(no_map.stop_reason, "no local map received yet");
  controller_.onLocalMap(map_, 2.15);
  EXPECT_FALSE(controller_.onDepthImage(depth_, 2.2).stop) << "does not resume after the reset";
  // The timer notices a jump back too, when no input arrives after it.
  const DriveCommand timer = controller_.onTimer(1.0);
  EXPECT_TRUE(timer.publish && timer.stop);
  EXPECT_NE(timer.stop_reason.find("time went backwards"), std::string::npos);
  EXPECT_TRUE(controller_.onTimer(1.1).stop);  // and keeps stopping: no depth image since
}

TEST(ControllerConfig, RefusesABadInputAge) {
  Policy policy(compactConfig());
  EXPECT_THROW(PolicyController(&policy, 0.0), std::invalid_argument);
  EXPECT_THROW(PolicyController(&policy, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::policy
