// Batch-1, one-thread forward passes of the two cards, fp32 and int8 branch Linear storage, and
// the same networks in OpenCV's dnn module (the reference of the ratio target).
#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "../test/nn/opencv_network.hpp"
#include "lidar_active_slam/nn/dual_branch_network.hpp"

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
