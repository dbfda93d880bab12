#include "lidar_active_slam/learning/trainer_config.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <vector>

namespace lidar_active_slam::learning {
namespace {

TEST(TrainerConfig, DefaultsAreTableOne) {
  const TrainerConfig c;
  EXPECT_EQ(c.validate(), "");
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.episode_steps, 500);
  EXPECT_EQ(c.iterations, 400000);
  EXPECT_DOUBLE_EQ(c.gamma, 0.99);
  EXPECT_DOUBLE_EQ(c.learning_rate, 1e-4);
  EXPECT_DOUBLE_EQ(c.per_alpha, 0.6);
  EXPECT_DOUBLE_EQ(c.per_beta, 0.4);
  EXPECT_DOUBLE_EQ(c.loss_alpha1, 0.4);
  EXPECT_DOUBLE_EQ(c.loss_alpha2, 0.4);
  EXPECT_DOUBLE_EQ(c.loss_alpha3, 0.2);
  EXPECT_DOUBLE_EQ(c.beta_start, 0.001);
  EXPECT_DOUBLE_EQ(c.beta_end, 0.05);
  EXPECT_EQ(c.beta_iterations, 200000);
}

TEST(TrainerConfig, EveryShippedConfigLoads) {
  const std::filesystem::path dir = std::filesystem::path(LAS_SOURCE_DIR) / "config" / "training";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const TrainerConfig c = loadTrainerConfig(entry.path().string());
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(LAS_SOURCE_DIR) / c.model_card));
    ++count;
  }
  EXPECT_GE(count, 6);  // four Table II variants, the paper's scale, the efficient one
}

TEST(TrainerConfig, RoundTripsThroughYaml) {
  TrainerConfig c;
  c.n_step = 3;
  c.rnd = true;
  c.learning_rate = 2.5e-4;
  c.curriculum_world_sizes = {21.0, 30.0};
  c.curriculum_until = {5000};
  c.model_card = "models/paper.yaml";
  const TrainerConfig back = parseTrainerConfig(toYaml(c), "round trip");
  EXPECT_EQ(toYaml(back), toYaml(c));
  // Strings with quotes, backslashes and control characters come back as they were.
  TrainerConfig odd = c;
  odd.model_card = "models/com\"pact\\x.yaml";
  odd.initial_weights = std::string("a\tb\nc") + '\x01' + "\x7f";
  const TrainerConfig odd_back = parseTrainerConfig(toYaml(odd), "round trip");
  EXPECT_EQ(odd_back.model_card, odd.model_card);
  EXPECT_EQ(odd_back.initial_weights, odd.initial_weights);
  EXPECT_DOUBLE_EQ(back.worldSize(0), 21.0);
  EXPECT_DOUBLE_EQ(back.worldSize(4999), 21.0);
  EXPECT_DOUBLE_EQ(back.worldSize(5000), 30.0);
}

TEST(TrainerConfig, RejectsBadFilesWithTheKey) {
  const auto message = [](const std::string& yaml) {
    try {
      parseTrainerConfig(yaml, "test.yaml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("batch_sise: 32").find("unknown key 'batch_sise'"), std::string::npos);
  EXPECT_NE(message("batch_size: many").find("'batch_size'"), std::string::npos);
  EXPECT_NE(message("gamma: 1.5").find("gamma = 1.5"), std::string::npos);
  EXPECT_NE(message("threads: 3").find("threads = 3"), std::string::npos);
  EXPECT_NE(message("curriculum_world_sizes: [16, 20]").find("curriculum_until"),
            std::string::npos);
  EXPECT_NE(message("curriculum_world_sizes: [10]").find("curriculum_world_sizes"),
            std::string::npos);
  EXPECT_NE(message("[1, 2]").find("mapping"), std::string::npos);
  EXPECT_NE(message("a: [").find("not YAML"), std::string::npos);
  EXPECT_NE(message("learning_starts: 10").find("learning_starts"), std::string::npos);
  EXPECT_THROW(loadTrainerConfig("/nonexistent/train.yaml"), std::invalid_argument);
  EXPECT_EQ(message(""), "accepted");
  EXPECT_NE(message("pedestrians: -1").find("pedestrians = -1"), std::string::npos);
  EXPECT_NE(message("pedestrians: 21").find("pedestrians = 21"), std::string::npos);
  EXPECT_NE(message("demonstration_episode_fraction: 1.5").find("demonstration_episode_fraction"),
            std::string::npos);
  EXPECT_NE(message("teacher_labels: sometimes").find("'teacher_labels'"), std::string::npos);
  EXPECT_EQ(message("teacher_labels: true\ndemonstration_episode_fraction: 0.25"), "accepted");
}

TEST(TrainerConfig, PeopleGoIntoTrainingWorldsInTurn) {
  TrainerConfig c;
  for (std::uint64_t seed = 0; seed < 20; ++seed) EXPECT_EQ(c.peopleInWorld(seed), 0);
  c = parseTrainerConfig("pedestrians: 2", "test.yaml");
  EXPECT_EQ(c.pedestrians, 2);
  std::vector<int> seen(3, 0);
  for (std::uint64_t seed = 1000; seed < 1030; ++seed) {
    const int people = c.peopleInWorld(seed);
    ASSERT_GE(people, 0);
    ASSERT_LE(people, 2);
    ++seen[static_cast<std::size_t>(people)];
  }
  EXPECT_EQ(seen, std::vector<int>({10, 10, 10}));
}

}  // namespace
}  // namespace lidar_active_slam::learning
