#include "lidar_active_slam/learning/trainer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "lidar_active_slam/learning/frontier_teacher.hpp"
#include "lidar_active_slam/sim/training_world.hpp"

namespace lidar_active_slam::learning {
namespace {

namespace fs = std::filesystem;

TrainerConfig tinyConfig() {
  TrainerConfig c;
  c.iterations = 48;
  c.episode_steps = 16;
  c.batch_size = 8;
  c.learning_starts = 16;
  c.replay_capacity = 256;
  c.n_step = 2;
  c.steps_per_update = 2;
  c.phase_updates = 4;
  c.environments = 2;
  c.target_sync_updates = 5;
  c.evaluation_episodes = 0;
  c.curriculum_world_sizes = {15.0};
  c.checkpoint_interval = 100000;
  c.log_interval = 16;
  c.beta_consistency = true;
  return c;
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("las_trainer_test_" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<float> weightsOf(nn::DualBranchQNetwork& net) {
  std::vector<float> out;
  for (const auto& [name, t] : net.namedParameters())
    out.insert(out.end(), t->data(), t->data() + t->size());
  return out;
}

TEST(Trainer, OneAndTwoThreadsGiveTheSameRun) {
  TrainerConfig c = tinyConfig();
  Trainer one(c, freshDir("one").string());
  const std::vector<float> initial = weightsOf(one.online());
  one.run();
  c.threads = 2;
  Trainer two(c, freshDir("two").string());
  two.run();
  EXPECT_EQ(one.iteration(), two.iteration());
  EXPECT_GT(one.updates(), 0);
  EXPECT_EQ(one.updates(), two.updates());
  const std::vector<float> a = weightsOf(one.online());
  const std::vector<float> b = weightsOf(two.online());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b) << "the two-thread run differs";
  EXPECT_FALSE(a == initial) << "no update changed the weights";
  for (float x : a) ASSERT_TRUE(std::isfinite(x));
  // The log has a header and rows with finite losses once learning began.
  const auto loss = readCsvColumns(
      (freshDir("none").parent_path() / "las_trainer_test_one" / "training.csv").string(),
      "iteration", "loss");
  ASSERT_FALSE(loss.empty());
  EXPECT_GT(loss.back().second, 0.0);
}

TEST(Trainer, ResumesFromCheckpointAndFromCommittedWeights) {
  const TrainerConfig c = tinyConfig();
  const fs::path first = freshDir("first");
  Trainer a(c, first.string());
  a.run();
  ASSERT_TRUE(fs::exists(first / "checkpoint.safetensors"));
  ASSERT_TRUE(fs::exists(first / "online.safetensors"));
  ASSERT_TRUE(fs::exists(first / "state.txt"));

  Trainer b(c, freshDir("second").string());
  b.resume(first.string());
  EXPECT_EQ(b.iteration(), a.iteration());
  EXPECT_EQ(b.updates(), a.updates());
  EXPECT_EQ(b.episodes(), a.episodes());
  EXPECT_TRUE(weightsOf(b.online()) == weightsOf(a.online()));

  // Only what is committed: the weights and the counters.
  const fs::path committed = freshDir("committed");
  fs::create_directories(committed);
  fs::copy_file(first / "online.safetensors", committed / "online.safetensors");
  fs::copy_file(first / "state.txt", committed / "state.txt");
  TrainerConfig longer = c;
  longer.iterations = a.iteration() + 16;
  Trainer d(longer, freshDir("third").string());
  d.resume(committed.string());
  EXPECT_EQ(d.iteration(), a.iteration());
  EXPECT_TRUE(weightsOf(d.online()) == weightsOf(a.online()));
  d.run();  // refills the replay, then goes on
  EXPECT_GE(d.iteration(), longer.iterations);

  EXPECT_THROW(d.resume(freshDir("empty").string()), std::invalid_argument);
}

// Drives straight on and counts its decisions.
class CountingTeacher : public Teacher {
 public:
  explicit CountingTeacher(int* calls) : calls_(calls) {}
  void reset(const ExplorationEnv&) override {}
  std::pair<int, int> act(ExplorationEnv&) override {
    ++*calls_;
    return {0, 4};
  }

 private:
  int* calls_;
};

TEST(Trainer, DemonstratesAtTheStartOfEveryRunAResumedOneIncluded) {
  TrainerConfig c = tinyConfig();
  c.demonstration_steps = 16;
  c.episode_steps = 8;
  const fs::path first = freshDir("demo_first");
  int calls = 0;
  Trainer a(c, first.string());
  a.setTeacherFactory([&calls] { return std::make_unique<CountingTeacher>(&calls); });
  a.run();
  // Episodes that start before iteration 16 are demonstrated, later ones are not.
  EXPECT_GE(calls, 16);
  EXPECT_LT(calls, a.iteration());

  TrainerConfig longer = c;
  longer.iterations = a.iteration() + 48;
  const int before = calls;
  Trainer b(longer, freshDir("demo_second").string());
  b.setTeacherFactory([&calls] { return std::make_unique<CountingTeacher>(&calls); });
  b.resume(first.string());
  b.run();
  EXPECT_GE(calls - before, 16) << "the resumed run was not seeded with demonstrations";
  EXPECT_LT(calls - before, b.iteration() - a.iteration());
}

TEST(Trainer, TeacherAdvisesOnEveryStepTheAgentTakes) {
  TrainerConfig c = tinyConfig();
  c.teacher_labels = true;
  c.replay_capacity = 4096;  // keeps every transition of the run
  int calls = 0;
  Trainer t(c, freshDir("advice").string());
  t.setTeacherFactory([&calls] { return std::make_unique<CountingTeacher>(&calls); });
  t.run();
  EXPECT_EQ(calls, t.iteration());
  ASSERT_GT(t.replay().size(), 0U);
  int taken_differs = 0;
  for (std::size_t i = 0; i < t.replay().size(); ++i) {
    const Transition& x = t.replay().at(i);
    EXPECT_TRUE(x.demonstration);
    EXPECT_EQ(x.expert_linear, 0);
    EXPECT_EQ(x.expert_angular, 4);
    if (x.linear_action != 0 || x.angular_action != 4) ++taken_differs;
  }
  EXPECT_GT(taken_differs, 0) << "the agent should act itself, not the teacher";
}

// Advises (0, 4) on every other call only.
class HesitantTeacher : public Teacher {
 public:
  void reset(const ExplorationEnv&) override {}
  std::pair<int, int> act(ExplorationEnv&) override {
    ++calls_;
    return {0, 4};
  }
  bool lastActIsAdvice() const override { return calls_ % 2 == 0; }

 private:
  int calls_ = 0;
};

TEST(Trainer, StepsWithoutAdviceStayUnlabelled) {
  TrainerConfig c = tinyConfig();
  c.teacher_labels = true;
  c.replay_capacity = 4096;
  Trainer t(c, freshDir("hesitant").string());
  t.setTeacherFactory([] { return std::make_unique<HesitantTeacher>(); });
  t.run();
  long labelled = 0;
  for (std::size_t i = 0; i < t.replay().size(); ++i) labelled += t.replay().at(i).demonstration;
  const long n = static_cast<long>(t.replay().size());
  EXPECT_GT(labelled, n / 4);
  EXPECT_LT(labelled, n * 3 / 4);
}

TEST(Trainer, DemonstratesAShareOfTheLaterEpisodes) {
  TrainerConfig c = tinyConfig();
  c.iterations = 160;
  c.episode_steps = 8;
  c.demonstration_episode_fraction = 0.5;
  c.replay_capacity = 4096;
  int calls = 0;
  Trainer t(c, freshDir("share").string());
  t.setTeacherFactory([&calls] { return std::make_unique<CountingTeacher>(&calls); });
  t.run();
  // 20 episodes of 8 steps at one half: far from none and from all of them.
  EXPECT_GT(calls, t.iteration() / 6);
  EXPECT_LT(calls, t.iteration() * 5 / 6);
  long labelled = 0;
  for (std::size_t i = 0; i < t.replay().size(); ++i) {
    const Transition& x = t.replay().at(i);
    if (!x.demonstration) continue;
    ++labelled;
    EXPECT_EQ(x.linear_action, x.expert_linear);
    EXPECT_EQ(x.angular_action, x.expert_angular);
  }
  EXPECT_GT(labelled, 0);
}

TEST(Trainer, EvaluatesGreedilyOnHeldOutSeeds) {
  TrainerConfig c = tinyConfig();
  c.episode_steps = 12;
  Trainer t(c, freshDir("eval").string());
  const std::vector<EpisodeSummary> a = t.evaluate(2);
  const std::vector<EpisodeSummary> b = t.evaluate(2);
  ASSERT_EQ(a.size(), 2U);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_GT(a[i].steps, 0);
    EXPECT_LE(a[i].steps, 12);
    // Mean weights and fixed seeds: the same episodes again.
    EXPECT_EQ(a[i].extrinsic_return, b[i].extrinsic_return);
    EXPECT_EQ(a[i].explored_area, b[i].explored_area);
  }
}

TEST(Trainer, StopFileEndsTheRunWithACheckpoint) {
  const fs::path dir = freshDir("stop");
  Trainer t(tinyConfig(), dir.string());
  std::ofstream(dir / "STOP") << "";
  t.run();
  EXPECT_EQ(t.iteration(), tinyConfig().phase_updates * tinyConfig().steps_per_update);
  EXPECT_FALSE(fs::exists(dir / "STOP"));
  EXPECT_TRUE(fs::exists(dir / "checkpoint.safetensors"));
}

TEST(Trainer, RefusesABadConfig) {
  TrainerConfig c = tinyConfig();
  c.batch_size = 0;
  EXPECT_THROW(Trainer(c, freshDir("bad").string()), std::invalid_argument);
  c = tinyConfig();
  c.model_card = "models/no_such_card.yaml";
  EXPECT_THROW(Trainer(c, freshDir("bad").string()), std::invalid_argument);
}

TEST(FrontierTeacher, NearestActionAndAnExploringDemonstration) {
  const std::vector<double> table = {0.1, 0.2, 0.4, 0.6};
  EXPECT_EQ(nearestAction(table, -1.0), 0);
  EXPECT_EQ(nearestAction(table, 0.29), 1);
  EXPECT_EQ(nearestAction(table, 0.31), 2);
  EXPECT_EQ(nearestAction(table, 5.0), 3);
  EXPECT_THROW(nearestAction({}, 0.0), std::invalid_argument);

  TrainerConfig c = tinyConfig();
  const nn::ModelCard card = nn::ModelCard::fromFile(resolvePath(c.model_card));
  ExplorationEnvConfig env_config;
  env_config.max_steps = 120;
  ExplorationEnv env(env_config, card);
  const auto world = std::make_shared<const sim::World>(
      sim::generateTrainingWorld(sim::trainingWorldConfig(5, 16.0, 16.0)));
  env.reset(world, 5);
  FrontierTeacher teacher;
  teacher.reset(env);
  const double start_area = env.info().explored_area;
  int moving = 0;
  int advice = 0;
  double distance = 0.0;
  while (!env.done()) {
    const auto [a1, a2] = teacher.act(env);
    ASSERT_GE(a1, 0);
    ASSERT_LT(a1, 9);
    ASSERT_GE(a2, 0);
    ASSERT_LT(a2, 9);
    if (teacher.lastLinear() > 0.05) ++moving;
    if (teacher.lastActIsAdvice()) ++advice;
    // A stop or a turn on the spot is never advice.
    if (teacher.lastLinear() <= 0.0) {
      EXPECT_FALSE(teacher.lastActIsAdvice());
    }
    const EnvStep s = env.step(a1, a2);
    distance = s.info.path_length;
  }
  // The planner drives somewhere and the map grows well beyond the first view.
  EXPECT_GT(moving, 30);
  EXPECT_GE(advice, moving);  // following a path, every driving command is advice
  EXPECT_GT(distance, 3.0);
  EXPECT_GT(env.info().explored_area, start_area + 20.0);
}

}  // namespace
}  // namespace lidar_active_slam::learning
