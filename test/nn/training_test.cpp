// What the trainer needs from the engine: Adam (against a plain double implementation), gradient
// clipping, zeroing, groups; clones and weight copies (exact); the RND feature net card;
// checkpoints (bit-identical resume, named refusals); two threads giving the one-thread results.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "lidar_active_slam/nn/adam.hpp"
#include "lidar_active_slam/nn/checkpoint.hpp"
#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/feature_network.hpp"
#include "lidar_active_slam/nn/layers.hpp"
#include "lidar_active_slam/nn/worker_pool.hpp"

namespace lidar_active_slam::nn {
namespace {

const std::string kModels = std::string(LAS_SOURCE_DIR) + "/models/";

void randomFill(Tensor* t, std::mt19937_64& rng, float lo = -1.0F, float hi = 1.0F) {
  std::uniform_real_distribution<float> u(lo, hi);
  for (std::size_t i = 0; i < t->size(); ++i) (*t)[i] = u(rng);
}

bool bitEqual(const Tensor& a, const Tensor& b) {
  if (a.shape() != b.shape()) return false;
  return std::equal(a.data(), a.data() + a.size(), b.data(),
                    [](float x, float y) { return std::memcmp(&x, &y, sizeof(float)) == 0; });
}

TEST(Adam, StepsMatchThePlainDefinitionWithGroupsAndClipping) {
  std::mt19937_64 rng(1);
  Tensor w1({5}), g1({5}), w2({3, 2}), g2({3, 2});
  randomFill(&w1, rng);
  randomFill(&w2, rng);
  AdamConfig config;
  EXPECT_DOUBLE_EQ(config.learning_rate, 1e-4);  // Table I
  EXPECT_DOUBLE_EQ(config.beta1, 0.9);
  EXPECT_DOUBLE_EQ(config.beta2, 0.999);
  EXPECT_DOUBLE_EQ(config.epsilon, 1e-8);
  config.learning_rate = 1e-2;
  config.max_gradient_norm = 0.5;
  Adam adam(config);
  adam.addGroup({"a", {{"w1", &w1, &g1}}, 0.0});
  adam.addGroup({"b", {{"w2", &w2, &g2}}, 3e-2});
  std::vector<double> p(11), m(11, 0.0), v(11, 0.0);
  for (int i = 0; i < 5; ++i) p[i] = w1[i];
  for (int i = 0; i < 6; ++i) p[5 + i] = w2[i];
  for (int t = 1; t <= 20; ++t) {
    adam.zeroGradients();
    for (std::size_t i = 0; i < g1.size(); ++i) EXPECT_EQ(g1[i], 0.0F);
    randomFill(&g1, rng, -0.4F, 0.4F);
    randomFill(&g2, rng, -0.4F, 0.4F);
    std::vector<double> g(11);
    double norm = 0.0;
    for (int i = 0; i < 5; ++i) g[i] = g1[i];
    for (int i = 0; i < 6; ++i) g[5 + i] = g2[i];
    for (const double x : g) norm += x * x;
    norm = std::sqrt(norm);
    EXPECT_NEAR(adam.step(), norm, 1e-6);
    const double scale = norm > 0.5 ? 0.5 / norm : 1.0;
    for (int i = 0; i < 11; ++i) {
      const double gi = g[i] * scale;
      m[i] = 0.9 * m[i] + 0.1 * gi;
      v[i] = 0.999 * v[i] + 0.001 * gi * gi;
      const double lr = i < 5 ? 1e-2 : 3e-2;
      p[i] -= lr * (m[i] / (1 - std::pow(0.9, t))) /
              (std::sqrt(v[i] / (1 - std::pow(0.999, t))) + 1e-8);
    }
  }
  EXPECT_EQ(adam.stepCount(), 20);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w1[i], p[i], 2e-5);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(w2[i], p[5 + i], 2e-5);
}

TEST(Adam, BadSettingsAndNonFiniteGradientsAreRefused) {
  AdamConfig config;
  config.beta2 = 1.0;
  EXPECT_NE(config.validate().find("beta2"), std::string::npos);
  config = AdamConfig{};
  config.learning_rate = -1.0;
  EXPECT_THROW(Adam{config}, std::invalid_argument);
  Tensor w({2}), g({3});
  Adam adam;
  EXPECT_THROW(adam.addGroup({"x", {{"w", &w, &g}}, 0.0}), std::invalid_argument);
  Tensor g2({2});
  adam.addGroup({"x", {{"w", &w, &g2}}, 0.0});
  EXPECT_THROW(adam.addGroup({"x", {{"w", &w, &g2}}, 0.0}), std::invalid_argument);
  g2[0] = std::numeric_limits<float>::quiet_NaN();
  w[1] = 0.25F;
  EXPECT_THROW(adam.step(), std::runtime_error);
  EXPECT_EQ(w[1], 0.25F);
  EXPECT_EQ(adam.stepCount(), 0);
}

TEST(Networks, ClonesAndWeightCopiesAreExact) {
  DualBranchQNetwork online(ModelCard::fromFile(kModels + "compact.yaml"));
  online.initialise(5);
  DualBranchQNetwork target(online);  // the clone
  auto a = online.namedParameters();
  auto b = target.namedParameters();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(bitEqual(*a[i].second, *b[i].second)) << a[i].first;
    EXPECT_NE(a[i].second->data(), b[i].second->data()) << "a deep copy";
  }
  // Diverge, then sync: exactly equal again, and the Q values too.
  online.initialise(6);
  EXPECT_FALSE(bitEqual(*a[0].second, *b[0].second));
  target.copyWeightsFrom(online);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(bitEqual(*a[i].second, *b[i].second));
  Tensor depth({3, 16, 256}), map({3, 64, 64});
  std::mt19937_64 rng(2);
  randomFill(&depth, rng, 0.0F, 1.0F);
  randomFill(&map, rng, 0.0F, 1.0F);
  const QValues qa = online.forward(depth, map);
  const QValues qb = target.forward(depth, map);
  EXPECT_EQ(qa.linear, qb.linear);
  EXPECT_EQ(qa.angular, qb.angular);
  ModelCard narrower = online.card();
  narrower.depth_branch[6].out = 128;
  DualBranchQNetwork other(narrower);
  EXPECT_THROW(other.copyWeightsFrom(online), std::invalid_argument);
}

TEST(FeatureNetwork, RndCardBuildsTargetAndPredictor) {
  const ModelCard card = ModelCard::fromFile(kModels + "rnd.yaml");
  EXPECT_TRUE(card.isFeatureNet());
  FeatureNetwork target(card), predictor(card);
  target.initialise(2);
  predictor.initialise(3);
  EXPECT_EQ(target.featureCount(), 64);
  EXPECT_GT(target.parameterCount(), 50000U);
  // the same loader: a round trip, and the Q network's weights refused
  const std::string path = ::testing::TempDir() + "/rnd_target.safetensors";
  target.saveWeights(path);
  FeatureNetwork loaded(card);
  loaded.loadWeights(path);
  auto a = target.parameters();
  auto b = loaded.parameters();
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(bitEqual(*a[i].value, *b[i].value));
  EXPECT_THROW(loaded.loadWeights(kModels + "compact.safetensors"), WeightFileError);
  EXPECT_THROW(DualBranchQNetwork{card}, std::invalid_argument);
  EXPECT_THROW(FeatureNetwork{ModelCard::fromFile(kModels + "compact.yaml")},
               std::invalid_argument);
  // The predictor learns the target (eq. 6's error falls) on a fixed batch.
  std::mt19937_64 rng(4);
  Tensor depth({8, 3, 16, 256});
  randomFill(&depth, rng, 0.0F, 1.0F);
  Tensor fixed = target.forwardBatch(depth);
  AdamConfig config;
  config.learning_rate = 1e-3;
  Adam adam(config);
  adam.addGroup({"predictor", predictor.parameters(), 0.0});
  Tensor grad(fixed.shape());
  double first = 0.0, last = 0.0;
  for (int step = 0; step < 60; ++step) {
    const Tensor& f = predictor.forwardBatch(depth);
    double error = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double d = f[i] - fixed[i];
      error += d * d;
      grad[i] = static_cast<float>(2.0 * d / 8.0);
    }
    if (step == 0) first = error;
    last = error;
    adam.zeroGradients();
    predictor.backward(grad);
    adam.step();
  }
  EXPECT_LT(last, 0.2 * first);
}

// One training step of a Q network on a fixed batch toward fixed targets (the loss is a plain
// squared error; the trainer's loss is eq. 10).
void trainStep(DualBranchQNetwork* net, Adam* adam, const Tensor& depth, const Tensor& map,
               const Tensor& target1, const Tensor& target2) {
  const BatchQValues& q = net->forwardBatch(depth, map);
  Tensor g1(q.linear.shape()), g2(q.angular.shape());
  for (std::size_t i = 0; i < g1.size(); ++i) g1[i] = q.linear[i] - target1[i];
  for (std::size_t i = 0; i < g2.size(); ++i) g2[i] = q.angular[i] - target2[i];
  adam->zeroGradients();
  net->backward(g1, g2);
  adam->step();
}

class Checkpoints : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(9);
    depth = Tensor({4, 3, 16, 256});
    map = Tensor({4, 3, 64, 64});
    t1 = Tensor({4, 9});
    t2 = Tensor({4, 9});
    for (Tensor* t : {&depth, &map}) randomFill(t, rng, 0.0F, 1.0F);
    for (Tensor* t : {&t1, &t2}) randomFill(t, rng);
    path = ::testing::TempDir() + "/checkpoint.safetensors";
  }

  Tensor depth, map, t1, t2;
  std::string path;
  const ModelCard card = ModelCard::fromFile(kModels + "compact.yaml");
};

TEST_F(Checkpoints, ResumingContinuesBitForBit) {
  DualBranchQNetwork net(card);
  net.initialise(1);
  Adam adam;
  adam.addGroup({"online", net.parameters(), 0.0});
  for (int i = 0; i < 3; ++i) trainStep(&net, &adam, depth, map, t1, t2);
  Checkpoint save;
  save.addParameters("online", net.parameters());
  save.addOptimiser("adam", &adam);
  save.metadata()["episode"] = "17";
  save.save(path);
  for (int i = 0; i < 3; ++i) trainStep(&net, &adam, depth, map, t1, t2);

  DualBranchQNetwork resumed(card);
  resumed.initialise(99);  // anything: the checkpoint replaces it
  Adam adam2;
  adam2.addGroup({"online", resumed.parameters(), 0.0});
  Checkpoint load;
  load.addParameters("online", resumed.parameters());
  load.addOptimiser("adam", &adam2);
  load.load(path);
  EXPECT_EQ(adam2.stepCount(), 3);
  EXPECT_EQ(load.metadata().at("episode"), "17");
  for (int i = 0; i < 3; ++i) trainStep(&resumed, &adam2, depth, map, t1, t2);
  auto a = net.namedParameters();
  auto b = resumed.namedParameters();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(bitEqual(*a[i].second, *b[i].second)) << a[i].first;
  }
  EXPECT_EQ(adam2.stepCount(), 6);
}

TEST_F(Checkpoints, CorruptOrForeignCheckpointsAreRefusedWithTheReason) {
  DualBranchQNetwork net(card);
  net.initialise(1);
  Adam adam;
  adam.addGroup({"online", net.parameters(), 0.0});
  Checkpoint cp;
  cp.addParameters("online", net.parameters());
  cp.addOptimiser("adam", &adam);
  cp.save(path);
  const auto reason = [&](Checkpoint& c, const std::string& file) -> std::string {
    try {
      c.load(file);
    } catch (const CheckpointError& error) {
      return error.what();
    }
    return "accepted";
  };
  // truncated
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(path + ".cut", std::ios::binary).write(bytes.data(), bytes.size() / 2);
  }
  EXPECT_NE(reason(cp, path + ".cut").find("truncated"), std::string::npos);
  EXPECT_NE(reason(cp, path + ".missing").find("cannot open"), std::string::npos);
  // a weights file is not a checkpoint
  EXPECT_NE(reason(cp, kModels + "compact.safetensors").find("not a checkpoint"),
            std::string::npos);
  // another run's layout: an extra tensor, a missing one, a different shape
  Tensor extra({2});
  Checkpoint more = cp;
  more.addTensor("rnd.running_mean", &extra);
  EXPECT_NE(reason(more, path).find("lacks tensor 'rnd.running_mean'"), std::string::npos);
  more.save(path + ".more");
  EXPECT_NE(reason(cp, path + ".more").find("holds tensor 'rnd.running_mean'"), std::string::npos);
  ModelCard narrower = card;
  narrower.depth_branch[6].out = 128;
  DualBranchQNetwork narrow(narrower);
  Checkpoint other;
  other.addParameters("online", narrow.parameters());
  EXPECT_NE(reason(other, path).find("has shape"), std::string::npos);
  // an optimiser without its step count
  Checkpoint no_adam;
  no_adam.addParameters("online", net.parameters());
  no_adam.save(path + ".noadam");
  EXPECT_NE(reason(cp, path + ".noadam").find("lacks the step count"), std::string::npos);
  // nothing changed by a refused load
  const Tensor before = *net.parameters()[0].value;
  EXPECT_NE(reason(more, path), "accepted");
  EXPECT_TRUE(bitEqual(before, *net.parameters()[0].value));
}

int argmax(const std::vector<float>& q) {
  return static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
}

// An observation with one open azimuth sector in the depth images and one free band in the map;
// the fitted Q values pick that sector (angular) and band (linear), so that decisions vary.
struct Scene {
  int sector = 0;
  int band = 0;
};

Scene randomScene(std::mt19937_64& rng, float* depth, float* map) {
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  Scene scene{static_cast<int>(rng() % 9), static_cast<int>(rng() % 9)};
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 16; ++r) {
      for (int x = 0; x < 256; ++x) {
        const bool open = x * 9 / 256 == scene.sector;
        depth[(c * 16 + r) * 256 + x] = (open ? 0.7F : 0.1F) + 0.3F * u(rng);
      }
    }
    for (int r = 0; r < 64; ++r) {
      for (int x = 0; x < 64; ++x) {
        const bool free = r * 9 / 64 == scene.band;
        map[(c * 64 + r) * 64 + x] = free ? 0.0F : 0.5F * static_cast<float>(1 + rng() % 2);
      }
    }
  }
  return scene;
}

// Review defect: int8 agreement was tested only on untrained weights, where Q values differ by
// 1e-3. Here the compact network is fitted with Adam for 200 steps to Q targets that depend on
// the observation (trained-like weights: moved away from the uniform initialisation, Q values
// apart by about one unit), then int8 and fp32 choose the same actions on at least 99 % of fresh
// observations.
TEST(Int8, AgreesWithFp32OnTrainedWeights) {
  const ModelCard card = ModelCard::fromFile(kModels + "compact.yaml");
  DualBranchQNetwork student(card);
  student.initialise(1);
  std::mt19937_64 rng(12);
  AdamConfig config;
  config.learning_rate = 1e-3;
  Adam adam(config);
  adam.addGroup({"student", student.parameters(), 0.0});
  constexpr int kBatch = 16;
  Tensor depth({kBatch, 3, 16, 256}), map({kBatch, 3, 64, 64});
  Tensor g1({kBatch, 9}), g2({kBatch, 9});
  double first_loss = 0.0, last_loss = 0.0;
  for (int step = 0; step < 200; ++step) {
    std::vector<Scene> scenes;
    for (int n = 0; n < kBatch; ++n) {
      scenes.push_back(
          randomScene(rng, depth.data() + n * 3 * 16 * 256, map.data() + n * 3 * 64 * 64));
    }
    const BatchQValues& q = student.forwardBatch(depth, map);
    double loss = 0.0;
    for (int n = 0; n < kBatch; ++n) {
      for (int i = 0; i < 9; ++i) {
        const float t1 = i == scenes[n].band ? 1.0F : 0.0F;
        const float t2 = i == scenes[n].sector ? 1.0F : 0.0F;
        const float d1 = q.linear[n * 9 + i] - t1, d2 = q.angular[n * 9 + i] - t2;
        g1[n * 9 + i] = d1 / kBatch;
        g2[n * 9 + i] = d2 / kBatch;
        loss += (double(d1) * d1 + double(d2) * d2) / kBatch;
      }
    }
    (step == 0 ? first_loss : last_loss) = loss;
    adam.zeroGradients();
    student.backward(g1, g2);
    adam.step();
  }
  EXPECT_LT(last_loss, 0.5 * first_loss) << "the network did not fit";
  DualBranchQNetwork int8(student);
  int8.setLinearPrecision(WeightPrecision::kInt8);
  int agree = 0, right = 0;
  double worst = 0.0;
  constexpr int kTrials = 400;
  Tensor d({3, 16, 256}), m({3, 64, 64});
  std::set<std::pair<int, int>> chosen;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Scene scene = randomScene(rng, d.data(), m.data());
    const QValues a = student.forward(d, m);
    const QValues b = int8.forward(d, m);
    agree += argmax(a.linear) == argmax(b.linear) && argmax(a.angular) == argmax(b.angular);
    right += argmax(a.angular) == scene.sector;
    chosen.insert({argmax(a.linear), argmax(a.angular)});
    for (int i = 0; i < 9; ++i)
      worst = std::max(worst, double(std::fabs(a.linear[i] - b.linear[i])));
  }
  std::printf(
      "trained int8 vs fp32: %d / %d decisions agree, %zu distinct, %d sectors right, largest "
      "|dQ1| %.3g, loss %.3g -> %.3g\n",
      agree, kTrials, chosen.size(), right, worst, first_loss, last_loss);
  EXPECT_GE(agree, kTrials * 99 / 100);
  EXPECT_GE(chosen.size(), 20U);  // the decisions follow the observation
  EXPECT_GT(worst, 0.0);          // the int8 path really ran
}

TEST(WorkerPool, TwoThreadsGiveTheOneThreadResultsExactly) {
  DualBranchQNetwork one(ModelCard::fromFile(kModels + "compact.yaml"));
  one.initialise(3);
  DualBranchQNetwork two(one);
  WorkerPool pool(2);
  two.setWorkers(&pool);
  std::mt19937_64 rng(5);
  Tensor depth({6, 3, 16, 256}), map({6, 3, 64, 64}), g1({6, 9}), g2({6, 9});
  for (Tensor* t : {&depth, &map}) randomFill(t, rng, 0.0F, 1.0F);
  for (Tensor* t : {&g1, &g2}) randomFill(t, rng);
  for (DualBranchQNetwork* net : {&one, &two}) {
    net->zeroGradients();
    net->forwardBatch(depth, map);
    net->backward(g1, g2);
  }
  EXPECT_TRUE(bitEqual(one.forwardBatch(depth, map).linear, two.forwardBatch(depth, map).linear));
  auto a = one.parameters();
  auto b = two.parameters();
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(bitEqual(*a[i].grad, *b[i].grad)) << a[i].name;
  EXPECT_THROW(WorkerPool{0}, std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::nn
