// FrameStack::push allocates nothing once the stack is full (it used to allocate a frame per push).
// Counting allocations needs a replaced global operator new: the counter is this binary's only
// global, and it counts only while a test asks it to.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "lidar_active_slam/policy/observation_stack.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (counting.load()) ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace lidar_active_slam::policy {
namespace {

TEST(FrameStack, PushAllocatesNothingOnceFull) {
  nn::InputSpec spec;
  spec.channels = 3;
  spec.height = 64;
  spec.width = 64;
  FrameStack stack(spec, "local map");
  Frame frame{256, 256, std::vector<float>(256 * 256, 0.5F)};
  for (int i = 0; i < 3; ++i) stack.push(frame);
  stack.tensor();
  allocations = 0;
  counting = true;
  for (int i = 0; i < 10; ++i) {
    frame.values[static_cast<std::size_t>(i)] = 1.0F;
    stack.push(frame);
    stack.tensor();
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  // The counter works: a vector allocates.
  counting = true;
  std::vector<float> probe(10);
  counting = false;
  EXPECT_GT(allocations.load(), 0);
  EXPECT_EQ(probe.size(), 10U);
}

}  // namespace
}  // namespace lidar_active_slam::policy
