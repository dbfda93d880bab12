// Training checkpoints as they may come from disk (a resumed run): a small run's parameters,
// an extra tensor and Adam's moments and step registered, then any bytes loaded. load() must
// either take the file whole or refuse it (CheckpointError) and change nothing.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "fuzz_files.hpp"
#include "lidar_active_slam/nn/checkpoint.hpp"

namespace {

using lidar_active_slam::nn::Tensor;

bool same(const Tensor& a, const Tensor& b) {
  return a.shape() == b.shape() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace nn = lidar_active_slam::nn;
  Tensor w({2, 3});
  Tensor b({3});
  Tensor gw({2, 3});
  Tensor gb({3});
  Tensor extra({1});
  w.fill(0.5F);
  b.fill(-0.25F);
  extra.fill(7.0F);
  const std::vector<nn::Parameter> parameters = {{"w", &w, &gw}, {"b", &b, &gb}};
  nn::Adam adam;
  adam.addGroup({"net", parameters, 0.0});
  adam.setStepCount(3);
  nn::Checkpoint checkpoint;
  checkpoint.addParameters("net", parameters);
  checkpoint.addTensor("extra", &extra);
  checkpoint.addOptimiser("adam", &adam);
  const Tensor w0 = w;
  const Tensor b0 = b;
  const Tensor extra0 = extra;
  const std::string path = lidar_active_slam::fuzz::writeScratch("run.checkpoint", data, size);
  try {
    checkpoint.load(path);
  } catch (const nn::CheckpointError&) {
    if (!same(w, w0) || !same(b, b0) || !same(extra, extra0) || adam.stepCount() != 3) {
      throw std::logic_error("a refused checkpoint changed the run");
    }
    return 0;
  }
  for (const Tensor* t : {&w, &b, &extra}) {
    for (std::size_t i = 0; i < t->size(); ++i) {
      if (!std::isfinite((*t)[i])) throw std::logic_error("a non-finite value was loaded");
    }
  }
  if (adam.stepCount() < 0) throw std::logic_error("a negative step count was loaded");
  return 0;
}
