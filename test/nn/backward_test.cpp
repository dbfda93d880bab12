// Backward passes against central finite differences of plain double-precision forwards: one
// generic check for every layer type, the dueling head, the concat split, and the whole network
// end to end. Batch forwards against N single forwards.
#include <cmath>
#include <functional>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/layers.hpp"

namespace lidar_active_slam::nn {
namespace {

using Vec = std::vector<double>;
using Params = std::map<const Tensor*, Vec>;

void randomFill(Tensor* t, std::mt19937_64& rng, float lo = -1.0F, float hi = 1.0F) {
  std::uniform_real_distribution<float> u(lo, hi);
  for (std::size_t i = 0; i < t->size(); ++i) (*t)[i] = u(rng);
}

Vec toVec(const Tensor& t) { return Vec(t.data(), t.data() + t.size()); }

// ---- double-precision forwards, straight from the definitions --------------------------------

Vec refConv(const Conv2d& conv, const Vec& x, int batch, const Params& p) {
  const ConvGeometry& g = conv.geometry();
  const Vec& w = p.at(&conv.weight);
  const Vec& b = p.at(&conv.bias);
  const int oh = g.outHeight(), ow = g.outWidth();
  const std::size_t in_size = static_cast<std::size_t>(g.in_channels) * g.in_height * g.in_width;
  Vec y(static_cast<std::size_t>(batch) * g.out_channels * oh * ow);
  for (int n = 0; n < batch; ++n) {
    for (int o = 0; o < g.out_channels; ++o) {
      for (int oy = 0; oy < oh; ++oy) {
        for (int ox = 0; ox < ow; ++ox) {
          double s = b[o];
          for (int c = 0; c < g.in_channels; ++c) {
            for (int i = 0; i < g.kernel_h; ++i) {
              for (int j = 0; j < g.kernel_w; ++j) {
                const int iy = oy * g.stride_h - g.pad_h + i;
                const int ix = ox * g.stride_w - g.pad_w + j;
                if (iy < 0 || iy >= g.in_height || ix < 0 || ix >= g.in_width) continue;
                s += w[((o * g.in_channels + c) * g.kernel_h + i) * g.kernel_w + j] *
                     x[n * in_size + (c * g.in_height + iy) * g.in_width + ix];
              }
            }
          }
          y[((static_cast<std::size_t>(n) * g.out_channels + o) * oh + oy) * ow + ox] = s;
        }
      }
    }
  }
  return y;
}

Vec refAffine(const Vec& w, const Vec& b, int in, int out, const Vec& x, int batch) {
  Vec y(static_cast<std::size_t>(batch) * out);
  for (int n = 0; n < batch; ++n) {
    for (int j = 0; j < out; ++j) {
      double s = b[j];
      for (int i = 0; i < in; ++i) s += w[static_cast<std::size_t>(j) * in + i] * x[n * in + i];
      y[n * out + j] = s;
    }
  }
  return y;
}

Vec refLayer(Layer& layer, const Vec& x, int batch, const Params& p) {
  if (auto* conv = dynamic_cast<Conv2d*>(&layer)) return refConv(*conv, x, batch, p);
  if (auto* lin = dynamic_cast<Linear*>(&layer)) {
    return refAffine(p.at(&lin->weight), p.at(&lin->bias), lin->inFeatures(), lin->outFeatures(), x,
                     batch);
  }
  if (auto* noisy = dynamic_cast<NoisyLinear*>(&layer)) {
    // Eq. 4-5 with the noise of the pass: W = mu + sigma * f_out f_in^T, b = mu_b + sigma_b f_out.
    const int in = noisy->inFeatures(), out = noisy->outFeatures();
    Vec w = p.at(&noisy->weight_mu);
    Vec b = p.at(&noisy->bias_mu);
    if (noisy->noisy()) {
      const Vec& ws = p.at(&noisy->weight_sigma);
      const Vec& bs = p.at(&noisy->bias_sigma);
      for (int j = 0; j < out; ++j) {
        for (int i = 0; i < in; ++i) {
          w[static_cast<std::size_t>(j) * in + i] +=
              ws[static_cast<std::size_t>(j) * in + i] * noisy->noise_out[j] * noisy->noise_in[i];
        }
        b[j] += bs[j] * noisy->noise_out[j];
      }
    }
    return refAffine(w, b, in, out, x, batch);
  }
  if (dynamic_cast<Relu*>(&layer) != nullptr) {
    Vec y = x;
    for (double& v : y) v = v > 0.0 ? v : 0.0;
    return y;
  }
  ADD_FAILURE() << "no reference for " << layer.type();
  return {};
}

Vec refStack(Sequential& stack, Vec x, int batch, const Params& p) {
  for (auto& layer : stack.layers()) x = refLayer(*layer, x, batch, p);
  return x;
}

// Q1 (N x n1) then Q2 (N x n2) of the whole network (eq. 3).
Vec refNetwork(DualBranchQNetwork& net, const Vec& depth, const Vec& map, int batch,
               const Params& p) {
  const Vec d = refStack(net.depthBranch(), depth, batch, p);
  const Vec m = refStack(net.mapBranch(), map, batch, p);
  const std::size_t nd = d.size() / batch, nm = m.size() / batch;
  Vec f;
  for (int n = 0; n < batch; ++n) {
    f.insert(f.end(), d.begin() + n * nd, d.begin() + (n + 1) * nd);
    f.insert(f.end(), m.begin() + n * nm, m.begin() + (n + 1) * nm);
  }
  const Vec v = refStack(net.valueStream(), f, batch, p);
  const Vec a1 = refStack(net.linearAdvantageStream(), f, batch, p);
  const Vec a2 = refStack(net.angularAdvantageStream(), f, batch, p);
  const int n1 = static_cast<int>(a1.size() / batch), n2 = static_cast<int>(a2.size() / batch);
  Vec q(a1.size() + a2.size());
  for (int n = 0; n < batch; ++n) {
    double m1 = 0.0, m2 = 0.0;
    for (int i = 0; i < n1; ++i) m1 += a1[n * n1 + i] / n1;
    for (int i = 0; i < n2; ++i) m2 += a2[n * n2 + i] / n2;
    for (int i = 0; i < n1; ++i) q[n * n1 + i] = v[n] + a1[n * n1 + i] - m1;
    for (int i = 0; i < n2; ++i) q[batch * n1 + n * n2 + i] = v[n] + a2[n * n2 + i] - m2;
  }
  return q;
}

double dot(const Vec& a, const Vec& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// Central difference of loss() in entry i of v (h in double precision).
double numeric(Vec* v, std::size_t i, const std::function<double()>& loss) {
  constexpr double kH = 1e-5;
  const double keep = (*v)[i];
  (*v)[i] = keep + kH;
  const double up = loss();
  (*v)[i] = keep - kH;
  const double down = loss();
  (*v)[i] = keep;
  return (up - down) / (2.0 * kH);
}

// Entries to check: all of a small tensor, else a seeded sample.
std::vector<std::size_t> sample(std::size_t n, std::mt19937_64& rng, std::size_t most = 48) {
  std::vector<std::size_t> out;
  if (n <= most) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (std::size_t k = 0; k < most; ++k) out.push_back(pick(rng));
  return out;
}

// |analytic - numeric| within tol of the larger of 1e-2 and the largest numeric entry checked.
void expectGradient(const Tensor& analytic, Vec* values, const std::function<double()>& loss,
                    std::mt19937_64& rng, const std::string& what, double tol = 2e-3) {
  const std::vector<std::size_t> at = sample(values->size(), rng);
  std::vector<double> num;
  double scale = 1e-2;
  for (const std::size_t i : at) {
    num.push_back(numeric(values, i, loss));
    scale = std::max(scale, std::fabs(num.back()));
  }
  for (std::size_t k = 0; k < at.size(); ++k) {
    ASSERT_NEAR(analytic[at[k]], num[k], tol * scale) << what << " entry " << at[k];
  }
}

// The generic check: L = sum R * layer(X) for random R; the layer's backward against central
// differences of the double forward in every input entry sampled and every parameter tensor.
void checkLayer(Layer& layer, const std::vector<int>& sample_shape, int batch, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (const Parameter& p : layer.parameters()) {
    randomFill(p.value, rng, -0.5F, 0.5F);
    p.grad->fill(0.0F);
  }
  std::vector<int> shape = {batch};
  shape.insert(shape.end(), sample_shape.begin(), sample_shape.end());
  Tensor x(shape);
  randomFill(&x, rng);
  Tensor y;
  layer.forwardBatch(x, &y);
  Tensor r(y.shape());
  randomFill(&r, rng);
  Tensor dx;
  layer.backward(x, y, r, &dx);

  Params p;
  for (const Parameter& q : layer.parameters()) p[q.value] = toVec(*q.value);
  Vec xv = toVec(x);
  const Vec rv = toVec(r);
  const Vec ref = refLayer(layer, xv, batch, p);
  ASSERT_EQ(ref.size(), y.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ASSERT_NEAR(y[i], ref[i], 1e-4 * (1.0 + std::fabs(ref[i]))) << layer.type() << " forward";
  }
  const auto loss = [&] { return dot(rv, refLayer(layer, xv, batch, p)); };
  expectGradient(dx, &xv, loss, rng, layer.type() + " input");
  for (const Parameter& q : layer.parameters()) {
    expectGradient(*q.grad, &p[q.value], loss, rng, layer.type() + " " + q.name);
  }
}

TEST(Backward, ConvolutionsOfManyGeometries) {
  std::mt19937_64 rng(5);
  const std::vector<ConvGeometry> shapes = {
      {2, 9, 17, 5, 3, 4, 2, 3, 0, 0},   // strided in both axes (phase split)
      {3, 8, 8, 4, 3, 3, 1, 1, 1, 1},    // padded
      {1, 7, 13, 3, 2, 5, 1, 4, 0, 2},   // stride 4 with side padding
      {3, 16, 32, 4, 4, 8, 2, 4, 0, 0},  // the depth branch's first shape, small
      {4, 6, 9, 9, 3, 3, 2, 2, 1, 1}};
  int seed = 100;
  for (const ConvGeometry& g : shapes) {
    Conv2d conv(g);
    checkLayer(conv, {g.in_channels, g.in_height, g.in_width}, 3, seed++);
  }
}

// The layers whose weight gradient is implicit (no padding, wide output rows): strided and not,
// several chunks and a short last one, against finite differences.
TEST(Backward, ImplicitWeightGradientConvolutions) {
  const std::vector<ConvGeometry> shapes = {
      {2, 5, 66, 3, 3, 4, 1, 2, 0, 0},   // 3 x 32 output pixels, stride 2 in x
      {3, 9, 64, 5, 4, 8, 2, 4, 0, 0},   // 3 x 15, the depth branch's first stride
      {2, 4, 20, 3, 2, 5, 1, 1, 0, 0}};  // 3 x 16, no phase split
  int seed = 200;
  for (const ConvGeometry& g : shapes) {
    Conv2d conv(g);
    checkLayer(conv, {g.in_channels, g.in_height, g.in_width}, conv.chunkSamples() + 2, seed++);
  }
}

TEST(Backward, LinearNoisyLinearAndRelu) {
  Linear linear(37, 11);
  checkLayer(linear, {37}, 5, 1);
  Linear flat(2 * 3 * 4, 7);  // flattens a (C, H, W) input
  checkLayer(flat, {2, 3, 4}, 4, 2);
  NoisyLinear noisy(29, 13);
  std::mt19937_64 rng(3);
  noisy.resampleNoise(rng);
  noisy.setNoisy(true);  // mu and sigma both reach the output, with this noise fixed
  checkLayer(noisy, {29}, 6, 3);
  NoisyLinear mean(29, 13);
  checkLayer(mean, {29}, 2, 4);  // noise off: the mean weights only (sigma gradients zero)
  Relu relu;
  checkLayer(relu, {3, 5}, 4, 5);
}

// A batch runs in chunks of samples side by side (Conv2d::chunkSamples()): several whole chunks
// and a shorter last one, forward and backward, against the reference and finite differences.
TEST(Backward, ConvolutionChunksWithAShorterLastChunk) {
  Conv2d conv({2, 10, 10, 3, 3, 3, 1, 1, 0, 0});  // 8 x 8 = 64 output pixels a sample
  ASSERT_EQ(conv.chunkSamples(), 4);
  checkLayer(conv, {2, 10, 10}, 11, 12);            // chunks of 4, 4 and 3 samples
  Conv2d strided({3, 9, 40, 4, 3, 4, 2, 4, 0, 0});  // 4 x 10 = 40 pixels: 7 samples a chunk
  ASSERT_EQ(strided.chunkSamples(), 7);
  checkLayer(strided, {3, 9, 40}, 9, 13);
}

TEST(Backward, BatchOfOneEqualsTheSingleSamplePaths) {
  Linear linear(40, 33);
  checkLayer(linear, {40}, 1, 9);
  Conv2d conv({2, 8, 12, 3, 3, 3, 1, 2, 0, 0});
  checkLayer(conv, {2, 8, 12}, 1, 10);
}

TEST(Backward, DuelingAndConcatSplit) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  // Eq. 3: dL/dV = sum dL/dQ, dL/dA_i = dL/dQ_i - mean(dL/dQ), against differences of eq. 3.
  std::vector<float> a(9), dq(9), da(9);
  for (auto* v : {&a, &dq}) {
    for (float& x : *v) x = u(rng);
  }
  float dv = 0.0F;
  duelingBackward(dq.data(), 9, &dv, da.data());
  const auto loss = [&](float value, const std::vector<float>& adv) {
    std::vector<float> q(9);
    duelingAggregate(value, adv.data(), 9, q.data());
    double s = 0.0;
    for (int i = 0; i < 9; ++i) s += double(q[i]) * dq[i];
    return s;
  };
  EXPECT_NEAR(dv, (loss(0.5F + 1e-2F, a) - loss(0.5F - 1e-2F, a)) / 2e-2, 1e-3);
  for (int i = 0; i < 9; ++i) {
    std::vector<float> up = a, down = a;
    up[i] += 1e-2F;
    down[i] -= 1e-2F;
    EXPECT_NEAR(da[i], (loss(0.5F, up) - loss(0.5F, down)) / 2e-2, 1e-3);
  }
  // The split is the concatenation's transpose: <concat(x, y), g> = <x, gx> + <y, gy>.
  Tensor x({3, 4}), y({3, 2}), g({3, 6}), gx({3, 4}), gy({3, 2}), joined;
  for (Tensor* t : {&x, &y, &g}) randomFill(t, rng);
  concatenateBatch({&x, &y}, 3, &joined);
  ASSERT_EQ(joined.shape(), (std::vector<int>{3, 6}));
  for (int n = 0; n < 3; ++n) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(joined[n * 6 + i], x[n * 4 + i]);
    for (int i = 0; i < 2; ++i) EXPECT_EQ(joined[n * 6 + 4 + i], y[n * 2 + i]);
  }
  splitBatch(g, 3, {&gx, &gy});
  double lhs = 0.0, rhs = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) lhs += double(joined[i]) * g[i];
  for (std::size_t i = 0; i < x.size(); ++i) rhs += double(x[i]) * gx[i];
  for (std::size_t i = 0; i < y.size(); ++i) rhs += double(y[i]) * gy[i];
  EXPECT_NEAR(lhs, rhs, 1e-5);
}

// A small card of the compact structure, so that the end-to-end differences run fast.
ModelCard tinyCard() {
  return ModelCard::fromYaml(R"(
name: tiny
architecture: dual_branch_d3qn
noisy_sigma0: 0.5
inputs:
  depth: {shape: [2, 8, 32], encoding: "range", normalisation: {divide_by: 1.0, clamp_min: 0.0, clamp_max: 1.0, non_finite: 1.0}}
  map: {shape: [2, 12, 12], encoding: "occupancy", normalisation: {divide_by: 1.0, clamp_min: 0.0, clamp_max: 1.0, non_finite: 0.5}}
branches:
  depth:
    - {type: conv2d, out: 4, kernel: [3, 4], stride: [2, 2]}
    - {type: relu}
    - {type: conv2d, out: 5, kernel: [2, 3], stride: [1, 2]}
    - {type: relu}
    - {type: linear, out: 12}
    - {type: relu}
  map:
    - {type: conv2d, out: 3, kernel: [4, 4], stride: [2, 2]}
    - {type: relu}
    - {type: conv2d, out: 4, kernel: [3, 3], stride: [1, 1], padding: [1, 1]}
    - {type: relu}
    - {type: linear, out: 10}
    - {type: relu}
streams:
  value: [{type: noisy_linear, out: 8}, {type: relu}, {type: noisy_linear, out: 1}]
  linear_advantage: [{type: noisy_linear, out: 8}, {type: relu}, {type: noisy_linear, out: 9}]
  angular_advantage: [{type: noisy_linear, out: 8}, {type: relu}, {type: noisy_linear, out: 9}]
actions:
  linear: [0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 1.8]
  angular: [-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0]
)",
                             "tiny card");
}

TEST(Backward, WholeNetworkEndToEnd) {
  for (const bool noisy : {false, true}) {
    DualBranchQNetwork net(tinyCard());
    net.initialise(7);
    std::mt19937_64 rng(8);
    net.resampleNoise(rng);
    net.setNoisy(noisy);
    // sigma is small after initialisation; make it matter so its gradients are checked
    for (const Parameter& p : net.parameters()) {
      if (p.name.find("sigma") != std::string::npos) randomFill(p.value, rng, -0.3F, 0.3F);
    }
    const int batch = 3;
    Tensor depth({batch, 2, 8, 32}), map({batch, 2, 12, 12});
    randomFill(&depth, rng, 0.0F, 1.0F);
    randomFill(&map, rng, 0.0F, 1.0F);
    net.zeroGradients();
    const BatchQValues& q = net.forwardBatch(depth, map);
    Tensor r1(q.linear.shape()), r2(q.angular.shape());
    randomFill(&r1, rng);
    randomFill(&r2, rng);
    net.backward(r1, r2);

    Params p;
    for (const Parameter& prm : net.parameters()) p[prm.value] = toVec(*prm.value);
    const Vec dv = toVec(depth), mv = toVec(map);
    Vec rv = toVec(r1);
    const Vec r2v = toVec(r2);
    rv.insert(rv.end(), r2v.begin(), r2v.end());
    const Vec ref = refNetwork(net, dv, mv, batch, p);
    for (std::size_t i = 0; i < q.linear.size(); ++i) {
      ASSERT_NEAR(q.linear[i], ref[i], 1e-4 * (1.0 + std::fabs(ref[i])));
    }
    const auto loss = [&] { return dot(rv, refNetwork(net, dv, mv, batch, p)); };
    for (const Parameter& prm : net.parameters()) {
      const bool sigma = prm.name.find("sigma") != std::string::npos;
      expectGradient(*prm.grad, &p[prm.value], loss, rng, prm.name);
      if (sigma && !noisy) {
        for (std::size_t i = 0; i < prm.grad->size(); ++i) ASSERT_EQ((*prm.grad)[i], 0.0F);
      }
    }
  }
}

TEST(Batch, ForwardEqualsSingleForwardsForBothStreamsAndNoise) {
  DualBranchQNetwork net(ModelCard::fromFile(std::string(LAS_SOURCE_DIR) + "/models/compact.yaml"));
  net.initialise(3);
  std::mt19937_64 rng(4);
  net.resampleNoise(rng);
  for (const bool noisy : {false, true}) {
    net.setNoisy(noisy);
    const int batch = 5;
    Tensor depth({batch, 3, 16, 256}), map({batch, 3, 64, 64});
    randomFill(&depth, rng, 0.0F, 1.0F);
    randomFill(&map, rng, 0.0F, 1.0F);
    const BatchQValues q = net.forwardBatch(depth, map);
    for (int n = 0; n < batch; ++n) {
      Tensor d({3, 16, 256}), m({3, 64, 64});
      std::copy(depth.data() + n * d.size(), depth.data() + (n + 1) * d.size(), d.data());
      std::copy(map.data() + n * m.size(), map.data() + (n + 1) * m.size(), m.data());
      const QValues single = net.forward(d, m);
      for (int i = 0; i < 9; ++i) {
        EXPECT_NEAR(q.linear[n * 9 + i], single.linear[i], 1e-5) << "sample " << n;
        EXPECT_NEAR(q.angular[n * 9 + i], single.angular[i], 1e-5) << "sample " << n;
      }
    }
  }
}

}  // namespace
}  // namespace lidar_active_slam::nn
