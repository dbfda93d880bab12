// Every fast layer and kernel against its plain reference twin on seeded random tensors.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/kernels.hpp"
#include "lidar_active_slam/nn/layers.hpp"
#include "lidar_active_slam/nn/reference.hpp"
#include "lidar_active_slam/nn/worker_pool.hpp"
// The private per-instruction-set kernels, to test them against the portable ones.
#include "../../src/nn/kernels_x86.hpp"

namespace lidar_active_slam::nn {
namespace {

void randomFill(Tensor* t, std::mt19937_64& rng, float lo = -1.0F, float hi = 1.0F) {
  std::uniform_real_distribution<float> u(lo, hi);
  for (std::size_t i = 0; i < t->size(); ++i) (*t)[i] = u(rng);
}

// Max |a - b| relative to the larger magnitude of the reference (absolute near zero).
void expectClose(const Tensor& fast, const Tensor& ref, double tolerance, const std::string& what) {
  ASSERT_EQ(fast.shape(), ref.shape()) << what;
  double scale = 1.0;
  for (std::size_t i = 0; i < ref.size(); ++i) scale = std::max(scale, std::fabs(double(ref[i])));
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ASSERT_NEAR(fast[i], ref[i], tolerance * scale) << what << " at element " << i;
  }
}

TEST(Conv2d, MatchesTheReferenceOnManyShapes) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> pick(0, 1 << 20);
  int checked = 0;
  for (int trial = 0; trial < 300 && checked < 120; ++trial) {
    ConvGeometry g;
    g.in_channels = 1 + pick(rng) % 5;
    g.in_height = 1 + pick(rng) % 20;
    g.in_width = 1 + pick(rng) % 40;
    g.out_channels = 1 + pick(rng) % 20;  // not a multiple of the 6-row tile, often
    g.kernel_h = 1 + pick(rng) % 5;
    g.kernel_w = 1 + pick(rng) % 9;
    g.stride_h = 1 + pick(rng) % 3;
    g.stride_w = 1 + pick(rng) % 4;
    g.pad_h = pick(rng) % 3;
    g.pad_w = pick(rng) % 3;
    if (!g.validate().empty()) continue;
    Conv2d conv(g);
    randomFill(&conv.weight, rng);
    randomFill(&conv.bias, rng);
    Tensor input({g.in_channels, g.in_height, g.in_width});
    randomFill(&input, rng);
    Tensor out;
    conv.forward(input, &out);
    expectClose(out, reference::conv2d(input, conv.weight, conv.bias, g), 1e-5,
                "conv " + g.validate() + std::to_string(trial));
    ++checked;
  }
  EXPECT_GE(checked, 100);
}

TEST(Conv2d, MatchesTheReferenceOnThePaperShapes) {
  std::mt19937_64 rng(12);
  const std::vector<ConvGeometry> shapes = {
      {3, 16, 256, 32, 4, 8, 2, 4, 0, 0}, {32, 7, 63, 64, 3, 4, 1, 2, 0, 0},
      {64, 5, 30, 64, 3, 3, 1, 1, 0, 0},  {3, 256, 256, 32, 8, 8, 4, 4, 0, 0},
      {32, 63, 63, 64, 4, 4, 2, 2, 0, 0}, {64, 30, 30, 64, 3, 3, 1, 1, 0, 0}};
  for (const ConvGeometry& g : shapes) {
    Conv2d conv(g);
    randomFill(&conv.weight, rng, -0.1F, 0.1F);
    randomFill(&conv.bias, rng);
    Tensor input({g.in_channels, g.in_height, g.in_width});
    randomFill(&input, rng, 0.0F, 1.0F);
    Tensor out;
    conv.forward(input, &out);
    expectClose(out, reference::conv2d(input, conv.weight, conv.bias, g), 1e-5, "paper conv");
  }
}

// The implicit-GEMM forward (no padding, output rows that fill most of a half tile: the cards'
// first two convolutions of each branch) gives the bits of the patch-matrix product it stands
// for (im2col, then the packed GEMM with the bias), alone, in a batch and on two threads.
TEST(Conv2d, ImplicitForwardEqualsThePatchMatrixProduct) {
  std::mt19937_64 rng(14);
  std::vector<ConvGeometry> shapes = {
      {3, 16, 256, 16, 4, 8, 2, 4, 0, 0}, {16, 7, 63, 32, 3, 4, 1, 2, 0, 0},
      {32, 5, 30, 32, 3, 3, 1, 2, 0, 0},  {3, 64, 64, 16, 8, 8, 4, 4, 0, 0},
      {3, 16, 256, 8, 4, 8, 2, 4, 0, 0},  {16, 15, 15, 32, 4, 4, 2, 2, 0, 0},
      {5, 9, 40, 13, 3, 5, 1, 3, 0, 0},   {2, 6, 47, 7, 2, 1, 2, 1, 0, 0}};
  WorkerPool pool(2);
  for (const ConvGeometry& g : shapes) {
    SCOPED_TRACE(std::to_string(g.in_channels) + "x" + std::to_string(g.in_height) + "x" +
                 std::to_string(g.in_width) + " -> " + std::to_string(g.out_channels));
    Conv2d conv(g);
    randomFill(&conv.weight, rng);
    randomFill(&conv.bias, rng);
    constexpr int kBatch = 5;
    Tensor batch({kBatch, g.in_channels, g.in_height, g.in_width});
    randomFill(&batch, rng);
    const int pixels = g.outHeight() * g.outWidth();
    const std::size_t in_size = batch.size() / kBatch;
    const std::size_t out_size = static_cast<std::size_t>(g.out_channels) * pixels;
    const PackedRows packed = packRows(g.out_channels, g.patchSize(), conv.weight.data());
    std::vector<float> want(kBatch * out_size);
    for (int n = 0; n < kBatch; ++n) {
      std::vector<float> columns(static_cast<std::size_t>(g.patchSize()) * pixels);
      im2col(batch.data() + n * in_size, g, columns.data());
      gemmPacked(packed, pixels, columns.data(), pixels, conv.bias.data(),
                 want.data() + n * out_size, pixels);
      Tensor single({g.in_channels, g.in_height, g.in_width});
      std::copy(batch.data() + n * in_size, batch.data() + (n + 1) * in_size, single.data());
      Tensor out;
      conv.forward(single, &out);
      ASSERT_EQ(0, std::memcmp(out.data(), want.data() + n * out_size, out_size * sizeof(float)))
          << "sample " << n;
    }
    Tensor out;
    conv.forwardBatch(batch, &out);
    ASSERT_EQ(0, std::memcmp(out.data(), want.data(), want.size() * sizeof(float))) << "batch";
    conv.setWorkers(&pool);
    out.fill(-1.0F);
    conv.forwardBatch(batch, &out);
    ASSERT_EQ(0, std::memcmp(out.data(), want.data(), want.size() * sizeof(float))) << "threads";
    Tensor single({g.in_channels, g.in_height, g.in_width});
    std::copy(batch.data(), batch.data() + in_size, single.data());
    conv.forward(single, &out);  // one sample, its tiles split over the threads
    ASSERT_EQ(0, std::memcmp(out.data(), want.data(), out_size * sizeof(float))) << "threads, one";
  }
}

// The implicit weight gradient (implicitForward() layers: dW from dY and the input in place, one
// run per output row) against dY cols^T summed in double over the patch matrices, for the
// cards' shapes and odd ones, batches of several chunks; the same bits on one and two threads.
TEST(Conv2d, ImplicitWeightGradientEqualsThePatchMatrixProduct) {
  std::mt19937_64 rng(15);
  const std::vector<ConvGeometry> shapes = {
      {3, 16, 256, 16, 4, 8, 2, 4, 0, 0}, {16, 7, 63, 32, 3, 4, 1, 2, 0, 0},
      {32, 5, 30, 32, 3, 3, 1, 2, 0, 0},  {3, 64, 64, 16, 8, 8, 4, 4, 0, 0},
      {5, 9, 40, 13, 3, 5, 1, 3, 0, 0},   {2, 6, 47, 7, 2, 1, 2, 1, 0, 0},
      {2, 4, 20, 3, 2, 5, 1, 1, 0, 0}};
  WorkerPool pool(2);
  for (const ConvGeometry& g : shapes) {
    SCOPED_TRACE(std::to_string(g.in_channels) + "x" + std::to_string(g.in_height) + "x" +
                 std::to_string(g.in_width) + " -> " + std::to_string(g.out_channels));
    Conv2d conv(g);
    randomFill(&conv.weight, rng);
    randomFill(&conv.bias, rng);
    const int batch = 2 * conv.chunkSamples() + 1;  // two whole chunks and a short one
    Tensor x({batch, g.in_channels, g.in_height, g.in_width});
    randomFill(&x, rng);
    Tensor y;
    conv.forwardBatch(x, &y);
    Tensor dy(y.shape());
    randomFill(&dy, rng);
    const int pixels = g.outHeight() * g.outWidth();
    const int k = g.patchSize();
    const std::size_t in_size = x.size() / batch;
    const std::size_t out_size = static_cast<std::size_t>(g.out_channels) * pixels;
    std::vector<double> want(static_cast<std::size_t>(g.out_channels) * k, 0.0);
    std::vector<float> columns(static_cast<std::size_t>(k) * pixels);
    for (int n = 0; n < batch; ++n) {
      im2col(x.data() + n * in_size, g, columns.data());
      for (int o = 0; o < g.out_channels; ++o) {
        const float* d = dy.data() + n * out_size + static_cast<std::size_t>(o) * pixels;
        for (int q = 0; q < k; ++q) {
          double sum = 0.0;
          for (int j = 0; j < pixels; ++j) sum += double(d[j]) * columns[q * pixels + j];
          want[static_cast<std::size_t>(o) * k + q] += sum;
        }
      }
    }
    conv.weight_grad.fill(0.0F);
    conv.bias_grad.fill(0.0F);
    Tensor dx;
    conv.backward(x, y, dy, &dx);
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_NEAR(conv.weight_grad[i], want[i], 1e-4 * std::max(1.0, std::fabs(want[i]))) << i;
    }
    const Tensor one_thread = conv.weight_grad;
    const Tensor one_thread_dx = dx;
    conv.setWorkers(&pool);
    conv.weight_grad.fill(0.0F);
    conv.backward(x, y, dy, &dx);
    ASSERT_EQ(0, std::memcmp(conv.weight_grad.data(), one_thread.data(),
                             one_thread.size() * sizeof(float)));
    ASSERT_EQ(0, std::memcmp(dx.data(), one_thread_dx.data(), dx.size() * sizeof(float)));
  }
}

// A Conv2d followed by a Relu runs as one pass in a Sequential (Conv2d::forwardRelu): the bits of
// the two layers one after the other, for the implicit and the patch-matrix convolutions, batch
// and single, on one thread and on two (whose parts share a sample's tiles); the backward pass
// after it unchanged.
TEST(Sequential, ConvolutionWithItsReluEqualsTheTwoLayers) {
  std::mt19937_64 rng(16);
  const ConvGeometry first{3, 16, 64, 8, 4, 8, 2, 4, 0, 0};  // implicit (15 x 7 output)
  const ConvGeometry second{8, 7, 15, 6, 3, 4, 1, 2, 0, 0};  // 5 x 6 output: patch matrix
  Sequential stack;
  stack.add(std::make_unique<Conv2d>(first));
  stack.add(std::make_unique<Relu>());
  stack.add(std::make_unique<Conv2d>(second));
  stack.add(std::make_unique<Relu>());
  for (auto& layer : stack.layers()) {
    for (const Parameter& p : layer->parameters()) randomFill(p.value, rng);
  }
  constexpr int kBatch = 3;
  Tensor x({kBatch, 3, 16, 64});
  randomFill(&x, rng);
  // The layers one by one, unfused.
  Tensor a, b, c, want;
  stack.layers()[0]->forwardBatch(x, &a);
  stack.layers()[1]->forwardBatch(a, &b);
  stack.layers()[2]->forwardBatch(b, &c);
  stack.layers()[3]->forwardBatch(c, &want);
  std::size_t negative = 0;
  for (std::size_t i = 0; i < a.size(); ++i) negative += a[i] < 0.0F ? 1 : 0;
  ASSERT_GT(negative, a.size() / 10) << "the ReLU must have something to clip";
  const auto same = [](const Tensor& u, const Tensor& v) {
    return u.shape() == v.shape() && std::memcmp(u.data(), v.data(), u.size() * sizeof(float)) == 0;
  };
  EXPECT_TRUE(same(stack.forwardBatch(x), want)) << "batch";
  EXPECT_TRUE(same(stack.activations()[1], b)) << "the first ReLU's activation";
  Tensor dy(want.shape());
  randomFill(&dy, rng);
  const Tensor dx_fused = stack.backward(dy);
  WorkerPool pool(2);
  stack.setWorkers(&pool);
  EXPECT_TRUE(same(stack.forwardBatch(x), want)) << "two threads";
  EXPECT_TRUE(same(stack.backward(dy), dx_fused)) << "two threads, backward";
  for (int n = 0; n < kBatch; ++n) {
    Tensor single({3, 16, 64});
    std::copy(x.data() + n * single.size(), x.data() + (n + 1) * single.size(), single.data());
    const Tensor& out = stack.forward(single);
    ASSERT_EQ(0, std::memcmp(out.data(), want.data() + n * out.size(), out.size() * sizeof(float)))
        << "single " << n;
  }
  stack.setWorkers(nullptr);
  // The backward pass against the unfused layers' (the fused pass leaves the Conv2d's own
  // activation unused).
  Tensor g3, g2, g1, g0;
  stack.layers()[3]->backward(c, want, dy, &g3);
  stack.layers()[2]->backward(b, c, g3, &g2);
  stack.layers()[1]->backward(a, b, g2, &g1);
  stack.layers()[0]->backward(x, a, g1, &g0);
  EXPECT_TRUE(same(g0, dx_fused)) << "backward";
  // A refused shape leaves the plain forward unfused.
  auto& conv = dynamic_cast<Conv2d&>(*stack.layers()[0]);
  Tensor wrong({kBatch, 3, 16, 63});
  Tensor out;
  EXPECT_THROW(conv.forwardBatchRelu(wrong, &out), std::invalid_argument);
  conv.forwardBatch(x, &out);
  EXPECT_TRUE(same(out, a)) << "the ReLU stayed on after a refused input";
}

TEST(Im2col, SlicesOfColumnsMatchTheWholePatchMatrix) {
  std::mt19937_64 rng(22);
  for (const ConvGeometry& g :
       {ConvGeometry{3, 17, 29, 4, 3, 8, 2, 4, 1, 2}, ConvGeometry{2, 9, 9, 1, 3, 3, 1, 1, 1, 1}}) {
    Tensor input({g.in_channels, g.in_height, g.in_width});
    randomFill(&input, rng);
    const int k = g.patchSize();
    const int n = g.outHeight() * g.outWidth();
    Tensor whole({k, n});
    im2col(input.data(), g, whole.data());
    std::vector<float> scratch;
    const PatchSource source = preparePatches(input.data(), g, &scratch);
    for (int n0 = 0; n0 < n; n0 += 5) {
      const int n1 = std::min(n, n0 + 5);
      std::vector<float> slice(static_cast<std::size_t>(k) * (n1 - n0));
      im2colRange(source, g, n0, n1, slice.data());
      for (int r = 0; r < k; ++r) {
        for (int j = n0; j < n1; ++j) {
          ASSERT_EQ(slice[r * (n1 - n0) + (j - n0)], whole[r * n + j]) << r << ", " << j;
        }
      }
    }
  }
}

TEST(Gemm, PackedProductWritesIntoStridedOutput) {
  std::mt19937_64 rng(23);
  const int m = 7, n = 37, k = 5, ldb = 40, ldc = 50;
  Tensor a({m, k}), b({k, ldb}), c({m, ldc});
  randomFill(&a, rng);
  randomFill(&b, rng);
  c.fill(-9.0F);
  gemmPacked(packRows(m, k, a.data()), n, b.data(), ldb, nullptr, c.data(), ldc);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < ldc; ++j) {
      if (j < n) {
        // Only columns below n exist in b's rows of ldb (ASan found the test reading past them).
        double s = 0.0;
        for (int p = 0; p < k; ++p) s += double(a[i * k + p]) * b[p * ldb + j];
        ASSERT_NEAR(c[i * ldc + j], s, 1e-4);
      } else {
        ASSERT_EQ(c[i * ldc + j], -9.0F);  // past n: untouched
      }
    }
  }
}

TEST(Gemm, MatchesNaiveProductsIncludingEdges) {
  std::mt19937_64 rng(13);
  for (int m : {1, 5, 6, 7, 13, 64}) {
    for (int n : {1, 15, 16, 17, 40, 48, 50}) {
      for (int k : {1, 3, 33}) {
        Tensor a({m, k}), b({k, n}), bias({m}), c({m, n});
        randomFill(&a, rng);
        randomFill(&b, rng);
        randomFill(&bias, rng);
        gemm(m, n, k, a.data(), b.data(), bias.data(), c.data());
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j < n; ++j) {
            double s = bias[i];
            for (int p = 0; p < k; ++p) s += double(a[i * k + p]) * b[p * n + j];
            ASSERT_NEAR(c[i * n + j], s, 1e-4) << m << "x" << n << "x" << k;
          }
        }
      }
    }
  }
}

TEST(Linear, MatchesTheReferenceOnManyShapes) {
  std::mt19937_64 rng(14);
  for (int rows : {1, 3, 4, 9, 64, 130}) {
    for (int cols : {1, 7, 16, 31, 100, 1000}) {
      Linear layer(cols, rows);
      randomFill(&layer.weight, rng);
      randomFill(&layer.bias, rng);
      Tensor input({1, cols});  // any shape with the right size is flattened
      randomFill(&input, rng);
      Tensor out;
      layer.forward(input, &out);
      expectClose(out, reference::linear(input, layer.weight, layer.bias), 1e-5, "linear");
    }
  }
}

// The int8 error bound of one output: weight rounding (at most max|w_r| / 254 per weight) and
// input rounding to 12 bits (at most max|x| / 4094 per input).
double int8Bound(const Tensor& w, int r, const Tensor& x) {
  const int cols = w.dim(1);
  double w_max = 0.0, w_sum = 0.0, x_max = 0.0, x_sum = 0.0;
  for (int c = 0; c < cols; ++c) {
    w_max = std::max(w_max, std::fabs(double(w[r * cols + c])));
    w_sum += std::fabs(w[r * cols + c]);
    x_max = std::max(x_max, std::fabs(double(x[c])));
    x_sum += std::fabs(x[c]);
  }
  return x_sum * w_max / 254.0 + (w_sum + cols * w_max / 254.0) * x_max / 4094.0 + 1e-4;
}

TEST(Linear, Int8StorageStaysCloseToFp32AndFp32StaysExact) {
  std::mt19937_64 rng(15);
  for (int rows : {1, 4, 7, 64}) {
    for (int cols : {5, 16, 63, 64, 300, 5376}) {
      for (const float input_low : {0.0F, -1.0F}) {
        Linear layer(cols, rows);
        randomFill(&layer.weight, rng);
        randomFill(&layer.bias, rng);
        Tensor input({cols});
        randomFill(&input, rng, input_low, 1.0F);
        const Tensor ref = reference::linear(input, layer.weight, layer.bias);
        layer.setPrecision(WeightPrecision::kInt8);
        Tensor out;
        layer.forward(input, &out);
        for (int r = 0; r < rows; ++r) {
          EXPECT_LE(std::fabs(out[r] - ref[r]), int8Bound(layer.weight, r, input))
              << rows << " x " << cols << " from " << input_low;
        }
        // The fp32-input kernel has the weight rounding only.
        const QuantizedMatrix q = quantizeRows(rows, cols, layer.weight.data());
        Tensor y({rows});
        gemvInt8FloatInput(q, input.data(), layer.bias.data(), y.data());
        for (int r = 0; r < rows; ++r) {
          double bound = 1e-4;
          for (int c = 0; c < cols; ++c) bound += std::fabs(input[c]) * q.scales[r] / 2.0;
          EXPECT_LE(std::fabs(y[r] - ref[r]), bound);
        }
        layer.setPrecision(WeightPrecision::kFloat32);
        layer.forward(input, &out);
        expectClose(out, ref, 1e-5, "linear back to fp32");
      }
    }
  }
}

TEST(NoisyLinear, Int8MeanWeightsStayClose) {
  std::mt19937_64 rng(19);
  NoisyLinear layer(2048, 512);
  randomFill(&layer.weight_mu, rng, -0.02F, 0.02F);
  randomFill(&layer.bias_mu, rng, -0.02F, 0.02F);
  Tensor input({2048});
  randomFill(&input, rng, 0.0F, 1.0F);
  const Tensor ref = reference::linear(input, layer.weight_mu, layer.bias_mu);
  layer.setPrecision(WeightPrecision::kInt8);
  Tensor out;
  layer.forward(input, &out);
  for (int r = 0; r < 512; ++r)
    EXPECT_LE(std::fabs(out[r] - ref[r]), int8Bound(layer.weight_mu, r, input));
}

// Every vector kernel set this CPU runs (not only the dispatched one) against the portable one.
void checkKernels(const x86::Kernels& fast) {
  SCOPED_TRACE(fast.isa);
  const x86::Kernels& plain = x86::genericKernels();
  std::mt19937_64 rng(20);
  // The backward kernels: the A B^T tile (dot products of rows) and col2im's row accumulation,
  // against double sums and against the portable twins.
  for (int k : {1, 5, 16, 33, 63, 64, 130, 256, 1000}) {
    std::vector<std::vector<float>> rows_a(fast.nt_rows, std::vector<float>(k)),
        rows_b(fast.nt_cols, std::vector<float>(k));
    const float* pa[4];
    const float* pb[4];
    for (int i = 0; i < fast.nt_rows; ++i) {
      for (float& v : rows_a[i]) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      pa[i] = rows_a[i].data();
    }
    for (int j = 0; j < fast.nt_cols; ++j) {
      for (float& v : rows_b[j]) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      pb[j] = rows_b[j].data();
    }
    float got[x86::kMaxNtTileFloats];
    fast.gemm_nt_tile(k, pa, pb, got);
    for (int i = 0; i < fast.nt_rows; ++i) {
      for (int j = 0; j < fast.nt_cols; ++j) {
        double sum = 0.0;
        for (int p = 0; p < k; ++p) sum += double(rows_a[i][p]) * rows_b[j][p];
        ASSERT_NEAR(got[i * fast.nt_cols + j], sum, 1e-4 * std::max(1.0, std::fabs(sum))) << k;
      }
    }
    std::vector<float> dst(k), twin(k), src(k);
    for (int i = 0; i < k; ++i) {
      src[i] = static_cast<float>(rng() % 1000) / 100.0F;
      dst[i] = twin[i] = static_cast<float>(rng() % 1000) / 10.0F;
    }
    fast.add_row(k, src.data(), dst.data());
    plain.add_row(k, src.data(), twin.data());
    for (int i = 0; i < k; ++i) ASSERT_EQ(dst[i], twin[i]) << k;
    std::vector<float> copy(k + 1, -3.0F);
    fast.copy_row(k, src.data(), copy.data());
    for (int i = 0; i < k; ++i) ASSERT_EQ(copy[i], src[i]) << k;
    ASSERT_EQ(copy[k], -3.0F) << "wrote past the row";
    // Three runs of k floats between strided rows, nothing written between or past them.
    std::vector<float> runs(3 * static_cast<std::size_t>(k + 2), -7.0F);
    fast.copy_rows(3, k, src.data(), 0, runs.data(), k + 2);
    for (int r = 0; r < 3; ++r) {
      for (int i = 0; i < k; ++i) ASSERT_EQ(runs[r * (k + 2) + i], src[i]) << k;
      ASSERT_EQ(runs[r * (k + 2) + k], -7.0F) << "wrote past a run";
      ASSERT_EQ(runs[r * (k + 2) + k + 1], -7.0F) << "wrote past a run";
    }
    if (k >= 4) {
      std::vector<float> a(2 * static_cast<std::size_t>(k / 2), 0.0F), b = a;
      fast.copy_rows(2, k / 2, src.data(), k / 2, a.data(), k / 2);
      plain.copy_rows(2, k / 2, src.data(), k / 2, b.data(), k / 2);
      ASSERT_EQ(a, b);
      for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], src[i]);
    }
    for (const int stride : {1, 2, 3, 4, 5}) {
      const int phase_len = (k + stride - 1) / stride;
      std::vector<float> a(static_cast<std::size_t>(stride) * phase_len + 1, -5.0F), b = a;
      fast.split_phases(stride, k, src.data(), a.data(), phase_len);
      plain.split_phases(stride, k, src.data(), b.data(), phase_len);
      for (int x = 0; x < k; ++x) {
        ASSERT_EQ(a[static_cast<std::size_t>(x % stride) * phase_len + x / stride], src[x]) << k;
      }
      ASSERT_EQ(a, b) << "stride " << stride << " width " << k;
    }
    // The A B^T tile over runs at per-run offsets (the implicit weight gradient): run length k,
    // one to five runs, against double sums and near the portable twin.
    for (const int count : {1, 3, 5}) {
      constexpr std::ptrdiff_t kRunStride = 1100;  // > every k, so runs do not overlap
      std::vector<float> pool_a(4 * kRunStride * 5 + 8), pool_b(pool_a.size());
      for (float& v : pool_a) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      for (float& v : pool_b) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      std::vector<std::ptrdiff_t> a_off(count), b_off(count);
      for (int r = 0; r < count; ++r) {
        a_off[r] = r * kRunStride + r % 3;
        b_off[r] = (count - 1 - r) * kRunStride + 2 * (r % 2);
      }
      const float* ra[4];
      const float* rb[4];
      for (int i = 0; i < 4; ++i) {
        ra[i] = pool_a.data() + i * 5 * kRunStride;
        rb[i] = pool_b.data() + (3 - i) * 5 * kRunStride;
      }
      float run_got[x86::kMaxNtTileFloats];
      float run_twin[x86::kMaxNtTileFloats];
      fast.gemm_nt_runs_tile(count, k, a_off.data(), b_off.data(), ra, rb, run_got);
      plain.gemm_nt_runs_tile(count, k, a_off.data(), b_off.data(), ra, rb, run_twin);
      for (int i = 0; i < fast.nt_rows; ++i) {
        for (int j = 0; j < fast.nt_cols; ++j) {
          double sum = 0.0;
          for (int r = 0; r < count; ++r) {
            for (int t = 0; t < k; ++t) sum += double(ra[i][a_off[r] + t]) * rb[j][b_off[r] + t];
          }
          const double tol = 1e-4 * std::max(1.0, std::fabs(sum));
          ASSERT_NEAR(run_got[i * fast.nt_cols + j], sum, tol) << k << " runs " << count;
          ASSERT_NEAR(run_got[i * fast.nt_cols + j], run_twin[i * 4 + j], 2 * tol) << k;
        }
      }
    }
    // The implicit-GEMM tile with its bias epilogue: the bits of the patch-matrix tile over the
    // panel its rows form (zeros past each half's count) plus the bias, for whole, short and
    // empty halves and fewer output rows than the tile's; nothing else written; near double sums.
    {
      const int half = fast.tile_cols / 2;
      constexpr int kRowLen = 70;
      constexpr std::size_t kLdo = 100;
      std::vector<std::vector<float>> source(k, std::vector<float>(kRowLen));
      std::vector<const float*> rows(k);
      for (int p = 0; p < k; ++p) {
        for (float& v : source[p]) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
        rows[p] = source[p].data();
      }
      std::vector<float> a(static_cast<std::size_t>(k) * fast.tile_rows);
      for (float& v : a) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      std::vector<float> bias(fast.tile_rows);
      for (float& v : bias) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      for (const auto& [c0, c1, out_rows] : {std::tuple<int, int, int>{half, half, fast.tile_rows},
                                             {half, 5, fast.tile_rows},
                                             {7, 0, 3},
                                             {1, half, 1}}) {
        const x86::GatherRuns two_runs{{3, 40}, {c0, c1}, {2, 50}};
        std::vector<float> panel(static_cast<std::size_t>(k) * fast.tile_cols, 0.0F);
        for (int p = 0; p < k; ++p) {
          for (int h = 0; h < 2; ++h) {
            for (int j = 0; j < two_runs.count[h]; ++j) {
              panel[static_cast<std::size_t>(p) * fast.tile_cols + h * half + j] =
                  source[p][two_runs.offset[h] + j];
            }
          }
        }
        alignas(64) float product[x86::kMaxTileFloats];
        fast.gemm_tile(k, a.data(), panel.data(), fast.tile_cols, product);
        std::vector<float> out(fast.tile_rows * kLdo, -4.0F);
        fast.gather_tile(k, a.data(), rows.data(), two_runs, bias.data(), out_rows, out.data(),
                         kLdo);
        for (int r = 0; r < fast.tile_rows; ++r) {
          for (std::size_t x = 0; x < kLdo; ++x) {
            const float got_value = out[r * kLdo + x];
            int h = -1;
            for (int q = 0; q < 2; ++q) {
              if (r < out_rows && static_cast<int>(x) >= two_runs.pixel[q] &&
                  static_cast<int>(x) < two_runs.pixel[q] + two_runs.count[q]) {
                h = q;
              }
            }
            if (h < 0) {
              ASSERT_EQ(got_value, -4.0F) << "wrote outside the runs: row " << r << " at " << x;
              continue;
            }
            const int j = static_cast<int>(x) - two_runs.pixel[h];
            const float want_value = product[r * fast.tile_cols + h * half + j] + bias[r];
            ASSERT_EQ(0, std::memcmp(&got_value, &want_value, sizeof(float)))
                << k << " row " << r << " half " << h << " column " << j;
            double sum = bias[r];
            for (int p = 0; p < k; ++p) {
              sum += double(a[static_cast<std::size_t>(p) * fast.tile_rows + r]) *
                     source[p][two_runs.offset[h] + j];
            }
            ASSERT_NEAR(got_value, sum, 1e-4 * std::max(1.0, std::fabs(sum)));
          }
        }
      }
    }
    // ReLU forward and backward and the GEMM's bias row, bit for bit against the portable loops,
    // with NaN, +-0 and negative values, nothing written past the row.
    std::vector<float> x(k), grad(k);
    for (int i = 0; i < k; ++i) {
      x[i] = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      grad[i] = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
    }
    x[0] = std::numeric_limits<float>::quiet_NaN();
    if (k > 2) {
      x[1] = -0.0F;
      x[2] = 0.0F;
    }
    std::vector<float> r1(k + 1, -2.0F), r2 = r1;
    fast.relu(k, x.data(), r1.data());
    plain.relu(k, x.data(), r2.data());
    ASSERT_TRUE(std::isnan(r1[0])) << "relu dropped NaN";
    ASSERT_EQ(0, std::memcmp(r1.data(), r2.data(), r1.size() * sizeof(float))) << k;
    ASSERT_EQ(r1[k], -2.0F) << "relu wrote past the row";
    fast.relu_grad(k, x.data(), grad.data(), r1.data());
    plain.relu_grad(k, x.data(), grad.data(), r2.data());
    ASSERT_EQ(0, std::memcmp(r1.data(), r2.data(), r1.size() * sizeof(float))) << k;
    ASSERT_EQ(r1[k], -2.0F) << "relu_grad wrote past the row";
    for (const bool accumulate : {false, true}) {
      std::vector<float> b1(k + 1, 0.25F), b2 = b1;
      fast.bias_row(k, grad.data(), 0.125F, b1.data(), accumulate);
      plain.bias_row(k, grad.data(), 0.125F, b2.data(), accumulate);
      ASSERT_EQ(b1, b2) << k;
      ASSERT_EQ(b1[k], 0.25F) << "bias_row wrote past the row";
      ASSERT_EQ(b2[0], (accumulate ? 0.25F : 0.0F) + (grad[0] + 0.125F));
    }
  }
  // Adam's update and the squared norm of the gradients, against the portable loops (the same
  // operations; a fused multiply-add may round the last bit differently), tails included.
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{15}, std::size_t{16}, std::size_t{17}, std::size_t{1000}}) {
    std::vector<float> grad(n), m(n), v(n), w(n);
    for (std::size_t i = 0; i < n; ++i) {
      grad[i] = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      m[i] = static_cast<float>(rng() % 2001) / 10000.0F - 0.1F;
      v[i] = static_cast<float>(rng() % 1000) / 10000.0F;
      w[i] = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
    }
    std::vector<float> m2 = m, v2 = v, w2 = w;
    const x86::AdamConstants k{
        0.7F, 0.9F, 0.999F, 1e-3F, 1.0F / (1.0F - 0.9F * 0.9F), 1.0F / (1.0F - 0.999F * 0.999F),
        1e-8F};
    std::vector<float> guard_m = m;
    guard_m.push_back(-9.0F);  // a value past the end must stay untouched
    fast.adam_step(n, k, grad.data(), guard_m.data(), v.data(), w.data());
    ASSERT_EQ(guard_m[n], -9.0F) << "wrote past the end";
    plain.adam_step(n, k, grad.data(), m2.data(), v2.data(), w2.data());
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_NEAR(guard_m[i], m2[i], 1e-6F * (1.0F + std::fabs(m2[i]))) << n;
      ASSERT_NEAR(v[i], v2[i], 1e-6F * (1.0F + std::fabs(v2[i]))) << n;
      ASSERT_NEAR(w[i], w2[i], 1e-6F) << n;
      ASSERT_NE(w[i], w[i] + 1.0F);  // finite
    }
    double naive = 0.0;
    for (std::size_t i = 0; i < n; ++i) naive += double(grad[i]) * grad[i];
    ASSERT_NEAR(fast.sum_squares(n, grad.data()), naive, 1e-9 * std::max(1.0, naive)) << n;
    ASSERT_NEAR(plain.sum_squares(n, grad.data()), naive, 1e-9 * std::max(1.0, naive)) << n;
  }
  for (int k : {1, 7, 64, 577}) {
    for (const bool half : {false, true}) {
      const int rows = fast.tile_rows;
      const int cols = half ? fast.tile_cols / 2 : fast.tile_cols;
      Tensor a({k * rows}), b({k * cols});
      randomFill(&a, rng);
      randomFill(&b, rng);
      std::vector<float> tile(static_cast<std::size_t>(rows) * cols + 1, -4.0F);
      (half ? fast.gemm_tile_half : fast.gemm_tile)(k, a.data(), b.data(), cols, tile.data());
      ASSERT_EQ(tile.back(), -4.0F) << "wrote past the tile";
      for (int r = 0; r < rows; ++r) {
        for (int j = 0; j < cols; ++j) {
          double sum = 0.0;
          for (int p = 0; p < k; ++p) sum += double(a[p * rows + r]) * b[p * cols + j];
          ASSERT_NEAR(tile[r * cols + j], sum, 1e-4) << k << (half ? " half" : "");
        }
      }
    }
  }
  for (int cols : {1, 15, 64, 129, 1000}) {
    std::vector<std::vector<float>> wf(x86::kDotRows, std::vector<float>(cols));
    const float* wf_rows[x86::kDotRows];
    for (int i = 0; i < x86::kDotRows; ++i) {
      for (float& v : wf[i]) v = static_cast<float>(rng() % 2001) / 1000.0F - 1.0F;
      wf_rows[i] = wf[i].data();
    }
    Tensor x({cols});
    randomFill(&x, rng);
    float a[x86::kDotRows], b[x86::kDotRows];
    fast.dot(cols, wf_rows, x.data(), a);
    plain.dot(cols, wf_rows, x.data(), b);
    for (int i = 0; i < x86::kDotRows; ++i) ASSERT_NEAR(a[i], b[i], 1e-3);
    // One blocked int8 group, against a dot product over the logical layout.
    std::vector<float> flat;
    for (const auto& row : wf) flat.insert(flat.end(), row.begin(), row.end());
    const QuantizedMatrix q = quantizeRows(x86::kDotRows, cols, flat.data());
    std::vector<float> xp(static_cast<std::size_t>(q.blocks()) * 64, 0.0F);
    for (int c = 0; c < cols; ++c) {
      xp[c] = x[c];
    }
    fast.dot_int8(q.blocks(), q.values.data(), xp.data(), a);
    plain.dot_int8(q.blocks(), q.values.data(), xp.data(), b);
    for (int i = 0; i < x86::kDotRows; ++i) {
      double sum = 0.0;
      for (int c = 0; c < cols; ++c) sum += double(q.at(i, c)) * x[c];
      ASSERT_NEAR(a[i], sum, 1e-3 * std::max(1.0, std::fabs(sum)));
      ASSERT_NEAR(b[i], sum, 1e-3 * std::max(1.0, std::fabs(sum)));
    }
    // The int16-input kernels are exact, at the largest allowed inputs too.
    std::vector<std::int16_t> xi(xp.size(), 0);
    for (int c = 0; c < cols; ++c) {
      xi[c] = static_cast<std::int16_t>(static_cast<int>(rng() % (2 * x86::kInt16InputLimit + 1)) -
                                        x86::kInt16InputLimit);
    }
    std::int64_t ia[x86::kDotRows], ib[x86::kDotRows];
    fast.dot_int16(q.blocks(), q.values.data(), xi.data(), ia);
    plain.dot_int16(q.blocks(), q.values.data(), xi.data(), ib);
    for (int i = 0; i < x86::kDotRows; ++i) {
      std::int64_t sum = 0;
      for (int c = 0; c < cols; ++c) sum += std::int64_t(q.at(i, c)) * xi[c];
      ASSERT_EQ(ia[i], sum);
      ASSERT_EQ(ib[i], sum);
    }
  }
}

TEST(Gemm, TransposedProductAndAccumulationMatchNaiveSums) {
  std::mt19937_64 rng(41);
  for (const auto& [m, n, k] : std::vector<std::tuple<int, int, int>>{
           {1, 1, 1}, {3, 5, 7}, {64, 33, 129}, {5, 70, 2500}, {16, 96, 1100}}) {
    Tensor a({m, k}), b({n, k}), c({m, n});
    randomFill(&a, rng);
    randomFill(&b, rng);
    randomFill(&c, rng);
    const Tensor before = c;
    gemmNT(m, n, k, a.data(), k, b.data(), k, c.data(), n, true);
    Tensor fresh({m, n});
    gemmNT(m, n, k, a.data(), k, b.data(), k, fresh.data(), n, false);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) {
        double sum = 0.0;
        for (int p = 0; p < k; ++p) sum += double(a[i * k + p]) * b[j * k + p];
        ASSERT_NEAR(fresh[i * n + j], sum, 1e-4 * std::max(1.0, std::fabs(sum)));
        ASSERT_NEAR(c[i * n + j], before[i * n + j] + sum, 1e-4 * std::max(1.0, std::fabs(sum)));
      }
    }
    // gemmPacked: A packed from its transpose, accumulating into C (the dW += dY^T X of Linear).
    Tensor t({k, m}), bb({k, n}), acc({m, n});
    randomFill(&t, rng);
    randomFill(&bb, rng);
    randomFill(&acc, rng);
    const Tensor acc0 = acc;
    PackedRows packed;
    packRowsTransposed(m, k, t.data(), m, &packed);
    gemmPacked(packed, n, bb.data(), n, nullptr, acc.data(), n, true);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) {
        double sum = acc0[i * n + j];
        for (int p = 0; p < k; ++p) sum += double(t[p * m + i]) * bb[p * n + j];
        ASSERT_NEAR(acc[i * n + j], sum, 1e-4 * std::max(1.0, std::fabs(sum)));
      }
    }
  }
}

// col2im is the adjoint of im2col: <im2col(x), c> = <x, col2im(c)>, and equals a naive scatter.
TEST(Im2col, Col2imIsTheAdjointAndMatchesANaiveScatter) {
  std::mt19937_64 rng(43);
  std::uniform_int_distribution<int> pick(0, 1 << 20);
  int checked = 0;
  for (int trial = 0; trial < 300 && checked < 80; ++trial) {
    ConvGeometry g;
    g.in_channels = 1 + pick(rng) % 4;
    g.in_height = 1 + pick(rng) % 12;
    g.in_width = 1 + pick(rng) % 30;
    g.out_channels = 1;
    g.kernel_h = 1 + pick(rng) % 4;
    g.kernel_w = 1 + pick(rng) % 8;
    g.stride_h = 1 + pick(rng) % 3;
    g.stride_w = 1 + pick(rng) % 4;
    g.pad_h = pick(rng) % 3;
    g.pad_w = pick(rng) % 3;
    if (!g.validate().empty()) continue;
    const int pixels = g.outHeight() * g.outWidth();
    Tensor cols({g.patchSize(), pixels}), grad({g.in_channels, g.in_height, g.in_width});
    randomFill(&cols, rng);
    grad.fill(7.0F);  // overwritten, not accumulated
    std::vector<float> scratch;
    col2im(cols.data(), g, grad.data(), &scratch);
    std::vector<double> naive(grad.size(), 0.0);
    for (int c = 0; c < g.in_channels; ++c) {
      for (int i = 0; i < g.kernel_h; ++i) {
        for (int j = 0; j < g.kernel_w; ++j) {
          const int row = (c * g.kernel_h + i) * g.kernel_w + j;
          for (int oy = 0; oy < g.outHeight(); ++oy) {
            for (int ox = 0; ox < g.outWidth(); ++ox) {
              const int iy = oy * g.stride_h - g.pad_h + i;
              const int ix = ox * g.stride_w - g.pad_w + j;
              if (iy < 0 || iy >= g.in_height || ix < 0 || ix >= g.in_width) continue;
              naive[(c * g.in_height + iy) * g.in_width + ix] +=
                  cols[static_cast<std::size_t>(row) * pixels + oy * g.outWidth() + ox];
            }
          }
        }
      }
    }
    for (std::size_t i = 0; i < grad.size(); ++i) ASSERT_NEAR(grad[i], naive[i], 1e-5) << trial;
    Tensor x(grad.shape()), patches({g.patchSize(), pixels});
    randomFill(&x, rng);
    im2col(x.data(), g, patches.data());
    double lhs = 0.0, rhs = 0.0;
    for (std::size_t i = 0; i < cols.size(); ++i) lhs += double(patches[i]) * cols[i];
    for (std::size_t i = 0; i < x.size(); ++i) rhs += double(x[i]) * grad[i];
    ASSERT_NEAR(lhs, rhs, 1e-4 * std::max(1.0, std::fabs(lhs)));
    ++checked;
  }
  EXPECT_GE(checked, 60);
}

TEST(Kernels, VectorKernelsMatchThePortableOnes) {
  const auto sets = x86::runnableKernels();
  for (const x86::Kernels* set : sets) checkKernels(*set);
  EXPECT_EQ(std::string(sets.back()->isa), kernelIsa());  // the widest one is dispatched
}

// Review defect: the int32 results overflowed past about 8,000 columns of same-sign products
// (74.9 against 322.0 at the map branch's 50,176 columns). Every kernel set, and the layer.
TEST(Int8, SameSignRowsStayExactAtTheMapBranchWidth) {
  constexpr int kCols = 50176;
  constexpr int kRows = 32;  // the int16-input path (fewer rows take the fp32-input one)
  std::mt19937_64 rng(29);
  Linear layer(kCols, kRows);
  randomFill(&layer.weight, rng, 0.0F, 0.0001F);
  layer.weight[3] = 0.00012F;  // every row shares one sign; the scale is set by its largest
  layer.bias.fill(0.0F);
  Tensor input({kCols});
  randomFill(&input, rng, 0.0F, 1.0F);
  const Tensor ref = reference::linear(input, layer.weight, layer.bias);
  layer.setPrecision(WeightPrecision::kInt8);
  Tensor out;
  layer.forward(input, &out);
  for (int r = 0; r < kRows; ++r) {
    ASSERT_GT(ref[r], 1.0F);
    EXPECT_LE(std::fabs(out[r] - ref[r]), int8Bound(layer.weight, r, input)) << "row " << r;
  }
  // The raw integer products of every kernel set at the largest inputs against int64 sums.
  const QuantizedMatrix q = quantizeRows(x86::kDotRows, kCols, layer.weight.data());
  std::vector<std::int16_t> xi(static_cast<std::size_t>(q.blocks()) * 64, 0);
  for (int c = 0; c < kCols; ++c) xi[c] = x86::kInt16InputLimit;
  for (const x86::Kernels* set : x86::runnableKernels()) {
    std::int64_t got[x86::kDotRows];
    set->dot_int16(q.blocks(), q.values.data(), xi.data(), got);
    for (int i = 0; i < x86::kDotRows; ++i) {
      std::int64_t sum = 0;
      for (int c = 0; c < kCols; ++c) sum += std::int64_t(q.at(i, c)) * xi[c];
      ASSERT_GT(sum, std::int64_t(1) << 31);  // past int32 indeed
      EXPECT_EQ(got[i], sum) << set->isa << " row " << i;
    }
  }
}

// Review defect: std::max dropped a NaN input and its integer conversion was undefined.
TEST(Int8, NaNAndInfiniteInputsReachTheOutput) {
  std::mt19937_64 rng(31);
  for (const int rows : {8, 64}) {  // the fp32-input and the int16-input paths
    Linear layer(300, rows);
    randomFill(&layer.weight, rng);
    layer.setPrecision(WeightPrecision::kInt8);
    for (const float bad :
         {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
      for (const int at : {0, 150, 299}) {
        Tensor input({300});
        randomFill(&input, rng);
        input[at] = bad;
        Tensor out;
        layer.forward(input, &out);
        for (int r = 0; r < rows; ++r) {
          EXPECT_FALSE(std::isfinite(out[r])) << rows << " rows, bad input at " << at;
        }
      }
    }
  }
}

TEST(QuantizeRows, RoundsEachRowWithItsOwnScale) {
  const float w[6] = {1.0F, -0.5F, 0.25F, 0.0F, 0.0F, 0.0F};
  const QuantizedMatrix q = quantizeRows(2, 3, w);
  EXPECT_FLOAT_EQ(q.scales[0], 1.0F / 127.0F);
  EXPECT_EQ(q.at(0, 0), 127);
  EXPECT_EQ(q.at(0, 1), -64);  // -63.5 rounds to even
  EXPECT_EQ(q.at(0, 2), 32);
  EXPECT_FLOAT_EQ(q.scales[1], 1.0F);  // an all-zero row keeps a harmless scale
  EXPECT_EQ(q.at(1, 0), 0);
  // Blocked layout: one group of 8 rows x one block of 64 columns, zero-padded.
  EXPECT_EQ(q.values.size(), 8U * 64U);
  EXPECT_EQ(q.offset(1, 2), 64U + 2U);
  const std::vector<float> wide(9 * 130, 0.5F);
  const QuantizedMatrix big = quantizeRows(9, 130, wide.data());
  EXPECT_EQ(big.values.size(), 2U * 3U * 8U * 64U);
  EXPECT_EQ(big.offset(8, 129), ((1 * 3 + 2) * 8 + 0) * 64U + 1U);
  EXPECT_EQ(big.at(8, 129), 127);
}

TEST(NoisyLinear, MeanAndNoisyForwardMatchTheExplicitNoisyMatrix) {
  std::mt19937_64 rng(16);
  for (int rows : {1, 9, 33}) {
    for (int cols : {2, 17, 512}) {
      NoisyLinear layer(cols, rows);
      randomFill(&layer.weight_mu, rng);
      randomFill(&layer.weight_sigma, rng, 0.0F, 0.5F);
      randomFill(&layer.bias_mu, rng);
      randomFill(&layer.bias_sigma, rng, 0.0F, 0.5F);
      layer.resampleNoise(rng);
      Tensor input({cols});
      randomFill(&input, rng);
      Tensor out;
      layer.forward(input, &out);
      expectClose(out, reference::linear(input, layer.weight_mu, layer.bias_mu), 1e-5, "mean");
      layer.setNoisy(true);
      layer.forward(input, &out);
      expectClose(out,
                  reference::noisyLinear(input, layer.weight_mu, layer.weight_sigma, layer.bias_mu,
                                         layer.bias_sigma, layer.noise_in, layer.noise_out),
                  1e-5, "noisy");
    }
  }
}

TEST(NoisyLinear, NoiseIsShapedBySignedSquareRoot) {
  EXPECT_FLOAT_EQ(noiseShape(4.0F), 2.0F);
  EXPECT_FLOAT_EQ(noiseShape(-0.25F), -0.5F);
  EXPECT_FLOAT_EQ(noiseShape(0.0F), 0.0F);
  NoisyLinear layer(4000, 3);
  std::mt19937_64 rng(17);
  layer.resampleNoise(rng);
  // E|f(e)|^2 = E|e| = sqrt(2/pi) for e ~ N(0, 1).
  double mean_square = 0.0;
  for (std::size_t i = 0; i < layer.noise_in.size(); ++i) {
    mean_square += double(layer.noise_in[i]) * layer.noise_in[i];
  }
  EXPECT_NEAR(mean_square / 4000.0, std::sqrt(2.0 / M_PI), 0.03);
}

TEST(Relu, MatchesTheReference) {
  std::mt19937_64 rng(18);
  Tensor input({3, 5, 7});
  randomFill(&input, rng);
  Tensor out;
  Relu().forward(input, &out);
  expectClose(out, reference::relu(input), 0.0, "relu");
}

TEST(Concatenate, MatchesTheReference) {
  std::mt19937_64 rng(24);
  Tensor a({2, 3, 4}), b({5}), c({1, 7});
  for (Tensor* t : {&a, &b, &c}) randomFill(t, rng);
  Tensor out;
  concatenate({&a, &b, &c}, &out);
  expectClose(out, reference::concat({&a, &b, &c}), 0.0, "concat");
  EXPECT_EQ(out.shape(), (std::vector<int>{36}));
}

TEST(Dueling, SubtractsTheMeanAdvantage) {
  const float a[3] = {1.0F, 2.0F, 6.0F};
  float q[3];
  duelingAggregate(10.0F, a, 3, q);
  EXPECT_FLOAT_EQ(q[0], 8.0F);
  EXPECT_FLOAT_EQ(q[1], 9.0F);
  EXPECT_FLOAT_EQ(q[2], 13.0F);
  const std::vector<float> ref = reference::dueling(10.0F, {1.0F, 2.0F, 6.0F});
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(q[i], ref[i]);
}

TEST(Tensor, StorageIsAlignedAndCopiesAreDeep) {
  Tensor a({3, 5});
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % 64, 0U);
  a[4] = 2.0F;
  Tensor b = a;
  b[4] = 3.0F;
  EXPECT_EQ(a[4], 2.0F);
  EXPECT_EQ(b.shape(), (std::vector<int>{3, 5}));
  EXPECT_THROW(Tensor({-1}), std::invalid_argument);
}

// Review defects: copying an empty tensor read from null; a moved-from one kept its size.
TEST(Tensor, EmptyAndMovedFromTensorsAreConsistent) {
  Tensor a;
  EXPECT_EQ(a.size(), 0U);
  Tensor b(a);
  EXPECT_EQ(b.size(), 0U);
  EXPECT_TRUE(b.empty());
  Tensor c({2, 3});
  c = a;
  EXPECT_EQ(c.size(), 0U);
  b.fill(1.0F);  // no elements, nothing written
  Tensor full({4, 5});
  full.fill(2.0F);
  Tensor moved(std::move(full));
  EXPECT_EQ(moved.size(), 20U);
  EXPECT_EQ(moved[19], 2.0F);
  EXPECT_EQ(full.size(), 0U);  // NOLINT(bugprone-use-after-move): the state is the point
  EXPECT_TRUE(full.shape().empty());
  EXPECT_EQ(full.data(), nullptr);
  Tensor copy_of_moved(full);
  EXPECT_EQ(copy_of_moved.size(), 0U);
  Tensor assigned({3});
  assigned = std::move(moved);
  EXPECT_EQ(assigned.size(), 20U);
  EXPECT_EQ(moved.size(), 0U);  // NOLINT(bugprone-use-after-move)
  EXPECT_EQ(moved.data(), nullptr);
  full.reshape({2});  // a moved-from tensor is usable again
  full.fill(1.0F);
  EXPECT_EQ(full[1], 1.0F);
}

TEST(Tensor, KernelsReportTheirInstructionSet) {
  const std::string isa = kernelIsa();
  EXPECT_TRUE(isa == "avx512" || isa == "avx2" || isa == "generic") << isa;
}

}  // namespace
}  // namespace lidar_active_slam::nn
