// A steady-state batch forward and backward allocates nothing: operator new and aligned_alloc
// (the tensors' storage) are counted in this binary (its own executable, so no other test sees
// the replacements), and the activations are checked not to move.
#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include <gtest/gtest.h>

#include "lidar_active_slam/nn/adam.hpp"
#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/feature_network.hpp"

namespace {
std::atomic<long> g_allocations{0};  // the replacement below needs a counter outside any object
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Tensor storage comes from aligned_alloc: counted too (this definition interposes libc's).
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = nullptr;
  return posix_memalign(&p, alignment, size) == 0 ? p : nullptr;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace lidar_active_slam::nn {
namespace {

void randomFill(Tensor* t, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  for (std::size_t i = 0; i < t->size(); ++i) (*t)[i] = u(rng);
}

TEST(SteadyState, ForwardBackwardAndAdamAllocateNothing) {
  const std::string models = std::string(LAS_SOURCE_DIR) + "/models/";
  DualBranchQNetwork net(ModelCard::fromFile(models + "compact.yaml"));
  net.initialise(1);
  std::mt19937_64 rng(2);
  net.resampleNoise(rng);
  net.setNoisy(true);
  FeatureNetwork rnd(ModelCard::fromFile(models + "rnd.yaml"));
  rnd.initialise(3);
  Adam adam;
  adam.addGroup({"online", net.parameters(), 0.0});
  adam.addGroup({"rnd", rnd.parameters(), 0.0});
  const int batch = 8;
  Tensor depth({batch, 3, 16, 256}), map({batch, 3, 64, 64}), g1({batch, 9}), g2({batch, 9});
  Tensor gf({batch, 64});
  for (Tensor* t : {&depth, &map, &g1, &g2, &gf}) randomFill(t, rng);
  const auto pass = [&] {
    adam.zeroGradients();
    net.forwardBatch(depth, map);
    net.backward(g1, g2);
    rnd.forwardBatch(depth);
    rnd.backward(gf);
    adam.step();
  };
  pass();  // sizes every workspace
  pass();
  std::vector<const float*> storage;
  const auto collect = [&] {
    std::vector<const float*> out;
    for (Sequential* s :
         {&net.depthBranch(), &net.mapBranch(), &net.valueStream(), &net.linearAdvantageStream(),
          &net.angularAdvantageStream(), &rnd.stack()}) {
      for (const Tensor& t : s->activations()) out.push_back(t.data());
    }
    return out;
  };
  storage = collect();
  const long before = g_allocations.load();
  pass();
  pass();
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0) << "heap allocations in two steady-state passes";
  EXPECT_EQ(collect(), storage) << "a workspace moved";
}

}  // namespace
}  // namespace lidar_active_slam::nn
