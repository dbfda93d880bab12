// The independent check: the same network and weights in OpenCV's dnn module give the same Q
// values (relative error at most 1e-4) for both architectures.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "opencv_network.hpp"

namespace lidar_active_slam::nn {
namespace {

const std::string kModels = std::string(LAS_SOURCE_DIR) + "/models/";

// Relative error of the Q vector: max |ours - opencv| / max |opencv|.
double relativeError(const std::vector<float>& ours, const std::vector<float>& theirs) {
  double diff = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    diff = std::max(diff, double(std::fabs(ours[i] - theirs[i])));
    scale = std::max(scale, double(std::fabs(theirs[i])));
  }
  return diff / scale;
}

void crossCheck(DualBranchQNetwork& net, int observations) {
  cv::dnn::Net reference = testing::buildOpenCvNetwork(net);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  const ModelCard& card = net.card();
  Tensor depth({card.depth_input.channels, card.depth_input.height, card.depth_input.width});
  Tensor map({card.map_input.channels, card.map_input.height, card.map_input.width});
  for (int t = 0; t < observations; ++t) {
    for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = u(rng);
    for (std::size_t i = 0; i < map.size(); ++i) map[i] = 0.5F * static_cast<float>(rng() % 3);
    const QValues ours = net.forward(depth, map);
    const QValues theirs = testing::forwardOpenCv(reference, depth, map);
    ASSERT_EQ(ours.linear.size(), theirs.linear.size());
    ASSERT_EQ(ours.angular.size(), theirs.angular.size());
    EXPECT_LE(relativeError(ours.linear, theirs.linear), 1e-4) << card.name << " obs " << t;
    EXPECT_LE(relativeError(ours.angular, theirs.angular), 1e-4) << card.name << " obs " << t;
  }
}

TEST(OpenCvCrossCheck, CompactNetworkGivesTheSameQValues) {
  DualBranchQNetwork net(ModelCard::fromFile(kModels + "compact.yaml"));
  net.loadWeights(kModels + "compact.safetensors");
  crossCheck(net, 20);
}

TEST(OpenCvCrossCheck, PaperNetworkGivesTheSameQValues) {
  DualBranchQNetwork net(ModelCard::fromFile(kModels + "paper.yaml"));
  net.initialise(1);  // what init_model --seed 1 writes
  crossCheck(net, 5);
}

}  // namespace
}  // namespace lidar_active_slam::nn
