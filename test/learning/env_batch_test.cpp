// EnvBatch: K environments on the worker thread give bit-identical results to K stepped alone.
#include "lidar_active_slam/learning/env_batch.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "lidar_active_slam/sim/training_world.hpp"

namespace lidar_active_slam::learning {
namespace {

nn::ModelCard card() {
  return nn::ModelCard::fromFile(std::string(LAS_SOURCE_DIR) + "/models/compact.yaml");
}

std::shared_ptr<const sim::World> world() {
  sim::TrainingWorldConfig config;
  config.size_x = 30.0;
  config.size_y = 20.0;
  config.seed = 5;
  config.pedestrians = 2;
  return std::make_shared<const sim::World>(sim::generateTrainingWorld(config));
}

std::vector<float> values(const nn::Tensor& t) { return {t.data(), t.data() + t.size()}; }

TEST(EnvBatch, BitIdenticalToSteppingOneByOne) {
  constexpr int kEnvs = 3;
  ExplorationEnvConfig config;
  config.max_steps = 12;  // the episodes end inside the test; ended ones are skipped
  const auto place = world();
  EnvBatch batch(kEnvs, config, card());
  batch.resetAll(place, 40);
  std::vector<std::unique_ptr<ExplorationEnv>> alone;
  for (int i = 0; i < kEnvs; ++i) {
    alone.push_back(std::make_unique<ExplorationEnv>(config, card()));
    alone.back()->reset(place, 40 + static_cast<std::uint64_t>(i));
  }
  for (int t = 0; t < 15; ++t) {
    std::vector<EnvAction> actions;
    for (int i = 0; i < kEnvs; ++i) actions.push_back({(t + i) % 4, (3 * t + i) % 9});
    const std::vector<EnvStep>& steps = batch.step(actions);
    for (int i = 0; i < kEnvs; ++i) {
      ExplorationEnv& single = *alone[static_cast<std::size_t>(i)];
      const EnvStep& got = steps[static_cast<std::size_t>(i)];
      if (single.done()) {
        EXPECT_TRUE(got.done);
        continue;
      }
      const EnvStep want = single.step(actions[static_cast<std::size_t>(i)].linear_index,
                                       actions[static_cast<std::size_t>(i)].angular_index);
      ASSERT_EQ(got.reward, want.reward) << "env " << i << " step " << t;
      ASSERT_EQ(got.done, want.done);
      ASSERT_EQ(got.info.pose.x, want.info.pose.x);
      ASSERT_EQ(got.info.pose.yaw, want.info.pose.yaw);
      ASSERT_EQ(got.info.explored_area, want.info.explored_area);
      ASSERT_EQ(values(batch.env(i).depthObservation()), values(single.depthObservation()));
      ASSERT_EQ(values(batch.env(i).mapObservation()), values(single.mapObservation()));
    }
  }
  for (int i = 0; i < kEnvs; ++i) EXPECT_TRUE(batch.env(i).done());
}

TEST(EnvBatch, RefusesWrongCountsAndPassesErrorsBack) {
  EXPECT_THROW(EnvBatch(0, ExplorationEnvConfig{}, card()), std::invalid_argument);
  EnvBatch batch(2, ExplorationEnvConfig{}, card());
  batch.resetAll(world(), 1);
  EXPECT_THROW(batch.step({EnvAction{}}), std::invalid_argument);
  EXPECT_THROW(batch.step({EnvAction{0, 0}, EnvAction{42, 0}}), std::out_of_range);
  EXPECT_THROW(batch.wait(), std::logic_error);  // nothing started
  batch.stepAsync({EnvAction{0, 4}, EnvAction{0, 4}});
  // In flight until wait() returns, however fast the worker is: no result is overwritten unseen.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_THROW(batch.stepAsync({EnvAction{0, 4}, EnvAction{0, 4}}), std::logic_error);
  EXPECT_THROW(batch.resetAll(world(), 1), std::logic_error);
  EXPECT_EQ(batch.wait().size(), 2U);
  EXPECT_THROW(batch.wait(), std::logic_error);
  EXPECT_EQ(batch.step({EnvAction{0, 4}, EnvAction{0, 4}}).size(), 2U);
}

}  // namespace
}  // namespace lidar_active_slam::learning
