// Batch-1, one-thread forward passes of the two cards, fp32 and int8 branch Linear storage, and
// the same networks in OpenCV's dnn module (the reference of the ratio target); batch-64
// forwards; one double-DQN training update (the PyTorch reference is bench/torch_ddqn_update.py,
// run by scripts/bench.sh in the same `make bench`).
#include <algorithm>
#include <map>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "../test/nn/opencv_network.hpp"
#include "lidar_active_slam/nn/adam.hpp"
#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/feature_network.hpp"
#include "lidar_active_slam/nn/worker_pool.hpp"

namespace lidar_active_slam::nn {
namespace {

// One network per card, seeded like init_model --seed 1, with a fixed random observation.
struct Fixture {
  explicit Fixture(const std::string& card_name)
      : network(
            ModelCard::fromFile(std::string(LAS_SOURCE_DIR) + "/models/" + card_name + ".yaml")) {
    network.initialise(1);
    const ModelCard& card = network.card();
    depth.reshape({card.depth_input.channels, card.depth_input.height, card.depth_input.width});
    map.reshape({card.map_input.channels, card.map_input.height, card.map_input.width});
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<float> u(0.0F, 1.0F);
    for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = u(rng);
    for (std::size_t i = 0; i < map.size(); ++i) map[i] = 0.5F * static_cast<float>(rng() % 3);
  }
  DualBranchQNetwork network;
  Tensor depth;
  Tensor map;
};

Fixture& paper() {
  static Fixture f("paper");
  return f;
}
Fixture& compact() {
  static Fixture f("compact");
  return f;
}

void runOurs(benchmark::State& state, Fixture& f, WeightPrecision precision) {
  f.network.setLinearPrecision(precision);
  for (auto _ : state) benchmark::DoNotOptimize(f.network.forward(f.depth, f.map).linear.data());
  f.network.setLinearPrecision(WeightPrecision::kFloat32);
  state.SetLabel(kernelIsa());
}

void runOpenCv(benchmark::State& state, Fixture& f) {
  cv::setNumThreads(1);
  cv::dnn::Net net = testing::buildOpenCvNetwork(f.network);
  testing::forwardOpenCv(net, f.depth, f.map);  // first pass allocates and fuses layers
  for (auto _ : state) {
    benchmark::DoNotOptimize(testing::forwardOpenCv(net, f.depth, f.map).linear.data());
  }
}

void BM_PaperForwardFp32(benchmark::State& state) {
  runOurs(state, paper(), WeightPrecision::kFloat32);
}
void BM_PaperForwardInt8(benchmark::State& state) {
  runOurs(state, paper(), WeightPrecision::kInt8);
}
void BM_OpenCvPaperForward(benchmark::State& state) { runOpenCv(state, paper()); }
void BM_CompactForwardFp32(benchmark::State& state) {
  runOurs(state, compact(), WeightPrecision::kFloat32);
}
void BM_CompactForwardInt8(benchmark::State& state) {
  runOurs(state, compact(), WeightPrecision::kInt8);
}
void BM_OpenCvCompactForward(benchmark::State& state) { runOpenCv(state, compact()); }

// The parts of the paper network, to see where the time goes.
void BM_PaperMapBranchConvs(benchmark::State& state) {
  Sequential& map = paper().network.mapBranch();
  std::vector<Tensor> buffers(6);
  for (auto _ : state) {
    const Tensor* x = &paper().map;
    for (int i = 0; i < 6; ++i) {
      map.layers()[i]->forward(*x, &buffers[i]);
      x = &buffers[i];
    }
    benchmark::DoNotOptimize(buffers[5].data());
  }
}
// One convolution of the map branch (state.range(0): 0, 2, 4 = conv1..3), im2col + GEMM.
void BM_PaperMapConv(benchmark::State& state) {
  Sequential& map = paper().network.mapBranch();
  map.forward(paper().map);
  const int i = static_cast<int>(state.range(0));
  const Tensor& input = i == 0 ? paper().map : map.activations()[i - 1];
  Tensor out;
  for (auto _ : state) {
    map.layers()[i]->forward(input, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
void bigLinear(benchmark::State& state, WeightPrecision precision) {
  auto& linear = dynamic_cast<Linear&>(*paper().network.mapBranch().layers()[6]);
  linear.setPrecision(precision);
  Tensor x({linear.inFeatures()});
  x.fill(0.5F);
  Tensor y;
  for (auto _ : state) {
    linear.forward(x, &y);
    benchmark::DoNotOptimize(y.data());
  }
  linear.setPrecision(WeightPrecision::kFloat32);
  const double bytes = double(linear.inFeatures()) * linear.outFeatures() *
                       (precision == WeightPrecision::kInt8 ? 1.0 : 4.0);
  state.SetBytesProcessed(static_cast<int64_t>(static_cast<double>(state.iterations()) * bytes));
}
void BM_PaperMapLinearFp32(benchmark::State& state) { bigLinear(state, WeightPrecision::kFloat32); }
void BM_PaperMapLinearInt8(benchmark::State& state) { bigLinear(state, WeightPrecision::kInt8); }

// ---- batches ---------------------------------------------------------------------------------

std::string cardPath(const std::string& name) {
  return std::string(LAS_SOURCE_DIR) + "/models/" + name + ".yaml";
}

void uniform(Tensor* t, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  for (std::size_t i = 0; i < t->size(); ++i) (*t)[i] = u(rng);
}

// 64 observations of a card; forwardBatch against 64 single forwards.
struct Batch64 {
  explicit Batch64(const std::string& card_name)
      : network(ModelCard::fromFile(cardPath(card_name))) {
    network.initialise(1);
    const ModelCard& card = network.card();
    const std::vector<int> ds = {card.depth_input.channels, card.depth_input.height,
                                 card.depth_input.width};
    const std::vector<int> ms = {card.map_input.channels, card.map_input.height,
                                 card.map_input.width};
    depth = Tensor({64, ds[0], ds[1], ds[2]});
    map = Tensor({64, ms[0], ms[1], ms[2]});
    std::mt19937_64 rng(5);
    uniform(&depth, rng);
    uniform(&map, rng);
    const std::size_t dn = shapeSize(ds), mn = shapeSize(ms);
    for (std::size_t n = 0; n < 64; ++n) {
      singles_depth.emplace_back(ds);
      singles_map.emplace_back(ms);
      std::copy(depth.data() + n * dn, depth.data() + (n + 1) * dn, singles_depth.back().data());
      std::copy(map.data() + n * mn, map.data() + (n + 1) * mn, singles_map.back().data());
    }
  }
  DualBranchQNetwork network;
  Tensor depth, map;
  std::vector<Tensor> singles_depth, singles_map;
};

Batch64& batch64(const std::string& card) {
  static std::map<std::string, std::unique_ptr<Batch64>> fixtures;
  auto& slot = fixtures[card];
  if (!slot) {
    slot = std::make_unique<Batch64>(card);
    slot->network.forwardBatch(slot->depth, slot->map);  // sizes (and touches) the workspaces
    slot->network.forward(slot->singles_depth[0], slot->singles_map[0]);
  }
  return *slot;
}

void forwardBatch64(benchmark::State& state, const std::string& card) {
  Batch64& b = batch64(card);
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.network.forwardBatch(b.depth, b.map).linear.data());
  }
  state.SetItemsProcessed(state.iterations() * 64);
}

void forwardLoop64(benchmark::State& state, const std::string& card) {
  Batch64& b = batch64(card);
  for (auto _ : state) {
    for (int n = 0; n < 64; ++n) {
      benchmark::DoNotOptimize(
          b.network.forward(b.singles_depth[n], b.singles_map[n]).linear.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * 64);
}

void BM_CompactForwardBatch64(benchmark::State& state) { forwardBatch64(state, "compact"); }
void BM_CompactForwardBatch1Loop64(benchmark::State& state) { forwardLoop64(state, "compact"); }
void BM_PaperForwardBatch64(benchmark::State& state) { forwardBatch64(state, "paper"); }
void BM_PaperForwardBatch1Loop64(benchmark::State& state) { forwardLoop64(state, "paper"); }

// ---- one double-DQN update (eq. 8-10) --------------------------------------------------------

// A replay batch: (s, a1, a2, r, s', done) with PER importance weights.
struct DdqnUpdate {
  DdqnUpdate(const std::string& card_name, int batch_size, int threads)
      : online(ModelCard::fromFile(cardPath(card_name))),
        target(online.card()),
        rnd_target(ModelCard::fromFile(cardPath("rnd"))),
        rnd_predictor(rnd_target.card()),
        batch(batch_size) {
    online.initialise(1);
    target.copyWeightsFrom(online);
    rnd_target.initialise(2);
    rnd_predictor.initialise(3);
    online.setNoisy(true);
    target.setNoisy(true);
    if (threads > 1) {
      pool = std::make_unique<WorkerPool>(threads);
      for (DualBranchQNetwork* n : {&online, &target}) n->setWorkers(pool.get());
      for (FeatureNetwork* n : {&rnd_target, &rnd_predictor}) n->setWorkers(pool.get());
    }
    adam.addGroup({"online", online.parameters(), 0.0});
    adam.addGroup({"rnd_predictor", rnd_predictor.parameters(), 0.0});
    const ModelCard& card = online.card();
    const std::vector<int> ds = {batch, card.depth_input.channels, card.depth_input.height,
                                 card.depth_input.width};
    const std::vector<int> ms = {batch, card.map_input.channels, card.map_input.height,
                                 card.map_input.width};
    for (Tensor* t : {&depth, &next_depth}) *t = Tensor(ds);
    for (Tensor* t : {&map, &next_map}) *t = Tensor(ms);
    std::mt19937_64 data(7);
    for (Tensor* t : {&depth, &next_depth, &map, &next_map}) uniform(t, data);
    for (int n = 0; n < batch; ++n) {
      a1.push_back(static_cast<int>(data() % 9));
      a2.push_back(static_cast<int>(data() % 9));
      reward.push_back(static_cast<float>(data() % 100) / 100.0F - 0.5F);
      done.push_back(data() % 50 == 0 ? 1.0F : 0.0F);
      weight.push_back(0.5F + static_cast<float>(data() % 100) / 200.0F);
    }
    y1 = Tensor({batch});
    y2 = Tensor({batch});
    g1 = Tensor({batch, 9});
    g2 = Tensor({batch, 9});
    g_rnd = Tensor({batch, rnd_target.featureCount()});
    fixed_features = Tensor({batch, rnd_target.featureCount()});
  }

  static int argmax(const float* q, int n) {
    return static_cast<int>(std::max_element(q, q + n) - q);
  }

  // Fresh noise, double-DQN targets (eq. 9), loss eq. 10 and its gradient, the RND predictor's
  // distillation step (eq. 6), one Adam step over both.
  void run() {
    online.resampleNoise(noise);
    target.resampleNoise(noise);
    const BatchQValues& next_online = online.forwardBatch(next_depth, next_map);
    std::vector<int>& best1 = scratch1;
    std::vector<int>& best2 = scratch2;
    best1.resize(batch);
    best2.resize(batch);
    for (int n = 0; n < batch; ++n) {
      best1[n] = argmax(next_online.linear.data() + n * 9, 9);
      best2[n] = argmax(next_online.angular.data() + n * 9, 9);
    }
    const BatchQValues& next_target = target.forwardBatch(next_depth, next_map);
    for (int n = 0; n < batch; ++n) {
      const float keep = 0.99F * (1.0F - done[n]);
      y1[n] = reward[n] + keep * next_target.linear[n * 9 + best1[n]];
      y2[n] = reward[n] + keep * next_target.angular[n * 9 + best2[n]];
    }
    const BatchQValues& q = online.forwardBatch(depth, map);
    g1.fill(0.0F);
    g2.fill(0.0F);
    double loss = 0.0;
    for (int n = 0; n < batch; ++n) {
      const float q1 = q.linear[n * 9 + a1[n]];
      const float q2 = q.angular[n * 9 + a2[n]];
      const float w = weight[n] / static_cast<float>(batch);
      loss += w * (0.4 * (y1[n] - q1) * (y1[n] - q1) + 0.4 * (y2[n] - q2) * (y2[n] - q2) +
                   0.2 * (q1 - q2) * (q1 - q2));
      g1[n * 9 + a1[n]] = w * (-0.8F * (y1[n] - q1) + 0.4F * (q1 - q2));
      g2[n * 9 + a2[n]] = w * (-0.8F * (y2[n] - q2) - 0.4F * (q1 - q2));
    }
    adam.zeroGradients();
    online.backward(g1, g2);
    fixed_features = rnd_target.forwardBatch(next_depth);
    const Tensor& f = rnd_predictor.forwardBatch(next_depth);
    for (std::size_t i = 0; i < f.size(); ++i) {
      g_rnd[i] = 2.0F * (f[i] - fixed_features[i]) / static_cast<float>(f.size());
    }
    rnd_predictor.backward(g_rnd);
    adam.step();
    benchmark::DoNotOptimize(loss);
  }

  DualBranchQNetwork online, target;
  FeatureNetwork rnd_target, rnd_predictor;
  std::unique_ptr<WorkerPool> pool;
  Adam adam;
  int batch;
  std::mt19937_64 noise{11};
  Tensor depth, map, next_depth, next_map, y1, y2, g1, g2, g_rnd, fixed_features;
  std::vector<int> a1, a2, scratch1, scratch2;
  std::vector<float> reward, done, weight;
};

// Built once per (card, threads): Google Benchmark calls a benchmark several times.
DdqnUpdate& updateFixture(const std::string& card, int threads) {
  static std::map<std::pair<std::string, int>, std::unique_ptr<DdqnUpdate>> fixtures;
  auto& slot = fixtures[{card, threads}];
  if (!slot) {
    slot = std::make_unique<DdqnUpdate>(card, 64, threads);
    slot->run();  // sizes the workspaces
  }
  return *slot;
}

void runUpdate(benchmark::State& state, const std::string& card, int threads) {
  DdqnUpdate& update = updateFixture(card, threads);
  for (auto _ : state) update.run();
  state.SetLabel(kernelIsa() + ", " + std::to_string(threads) + " thread(s)");
}

void BM_DdqnUpdateCompactBatch64(benchmark::State& state) { runUpdate(state, "compact", 1); }
void BM_DdqnUpdateCompactBatch64TwoThreads(benchmark::State& state) {
  runUpdate(state, "compact", 2);
}
void BM_DdqnUpdatePaperBatch64(benchmark::State& state) { runUpdate(state, "paper", 1); }

BENCHMARK(BM_CompactForwardBatch64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompactForwardBatch1Loop64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperForwardBatch64)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_PaperForwardBatch1Loop64)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DdqnUpdateCompactBatch64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DdqnUpdateCompactBatch64TwoThreads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DdqnUpdatePaperBatch64)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_PaperForwardFp32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperForwardInt8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvPaperForward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompactForwardFp32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompactForwardInt8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvCompactForward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperMapBranchConvs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperMapConv)->Arg(0)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperMapLinearFp32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperMapLinearInt8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lidar_active_slam::nn

BENCHMARK_MAIN();
