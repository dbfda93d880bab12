// init_model: writes seeded NoisyNet-initialised weights (eq. 4-5) for a model card, so that the
// 250 MB "paper" weights need not live in the repository and every machine gets the same bytes.
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "lidar_active_slam/nn/dual_branch_network.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: init_model --card models/paper.yaml --seed 1 --out paper.safetensors\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string card_path;
  std::string out_path;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--card") {
      card_path = argv[i + 1];
    } else if (key == "--out") {
      out_path = argv[i + 1];
    } else if (key == "--seed") {
      seed = std::stoull(argv[i + 1]);
    } else {
      return usage();
    }
  }
  if (card_path.empty() || out_path.empty() || argc % 2 == 0) return usage();
  try {
    using lidar_active_slam::nn::DualBranchQNetwork;
    using lidar_active_slam::nn::ModelCard;
    DualBranchQNetwork network(ModelCard::fromFile(card_path));
    network.initialise(seed);
    network.saveWeights(out_path);
    std::printf("init_model: %s (%zu weights, seed %llu) -> %s\n", network.card().name.c_str(),
                network.parameterCount(), static_cast<unsigned long long>(seed), out_path.c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "init_model: %s\n", error.what());
    return 1;
  }
  return 0;
}
