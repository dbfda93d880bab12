#include "lidar_active_slam/nn/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

// The kernels are written once with GCC vector extensions and compiled three times
// (target_clones): the build is plain -O3 without -march, so the loader picks the widest
// instruction set the CPU has at run time.
#define LAS_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))

namespace lidar_active_slam::nn {

namespace {

typedef float V16 __attribute__((vector_size(64), aligned(4), may_alias));
typedef signed char V16i8 __attribute__((vector_size(16), aligned(1), may_alias));

constexpr int kTileRows = 6;
constexpr int kTileCols = 16;

// A macro, not a function: a vector return value would change the ABI of the default clone.
#define LAS_LOAD_V16(p) (*reinterpret_cast<const V16*>(p))

// One 6 x 16 tile of C over the whole depth k. `a` is packed k-major ([k][6]); `b` has row stride
// ldb. Results go to `tile` ([6][16]); the caller adds the bias and clips to the matrix edge.
LAS_KERNEL_CLONES
void gemmTile(int k, const float* a, const float* b, int ldb, float* tile) {
  V16 c0 = {}, c1 = {}, c2 = {}, c3 = {}, c4 = {}, c5 = {};
  for (int p = 0; p < k; ++p) {
    const V16 bv = LAS_LOAD_V16(b + static_cast<std::ptrdiff_t>(p) * ldb);
    const float* ap = a + p * kTileRows;
    c0 += ap[0] * bv;
    c1 += ap[1] * bv;
    c2 += ap[2] * bv;
    c3 += ap[3] * bv;
    c4 += ap[4] * bv;
    c5 += ap[5] * bv;
  }
  std::memcpy(tile + 0 * kTileCols, &c0, sizeof(V16));
  std::memcpy(tile + 1 * kTileCols, &c1, sizeof(V16));
  std::memcpy(tile + 2 * kTileCols, &c2, sizeof(V16));
  std::memcpy(tile + 3 * kTileCols, &c3, sizeof(V16));
  std::memcpy(tile + 4 * kTileCols, &c4, sizeof(V16));
  std::memcpy(tile + 5 * kTileCols, &c5, sizeof(V16));
}

// Four dot products with one pass over x; returns them in out[0..3].
LAS_KERNEL_CLONES
void dot4(int cols, const float* w0, const float* w1, const float* w2, const float* w3,
          const float* x, float* out) {
  V16 s0 = {}, s1 = {}, s2 = {}, s3 = {};
  int c = 0;
  for (; c + kTileCols <= cols; c += kTileCols) {
    const V16 xv = LAS_LOAD_V16(x + c);
    s0 += LAS_LOAD_V16(w0 + c) * xv;
    s1 += LAS_LOAD_V16(w1 + c) * xv;
    s2 += LAS_LOAD_V16(w2 + c) * xv;
    s3 += LAS_LOAD_V16(w3 + c) * xv;
  }
  float r0 = 0.0F, r1 = 0.0F, r2 = 0.0F, r3 = 0.0F;
  for (int i = 0; i < kTileCols; ++i) {
    r0 += s0[i];
    r1 += s1[i];
    r2 += s2[i];
    r3 += s3[i];
  }
  for (; c < cols; ++c) {
    r0 += w0[c] * x[c];
    r1 += w1[c] * x[c];
    r2 += w2[c] * x[c];
    r3 += w3[c] * x[c];
  }
  out[0] = r0;
  out[1] = r1;
  out[2] = r2;
  out[3] = r3;
}

LAS_KERNEL_CLONES
void dot4Int8(int cols, const std::int8_t* w0, const std::int8_t* w1, const std::int8_t* w2,
              const std::int8_t* w3, const float* x, float* out) {
  V16 s0 = {}, s1 = {}, s2 = {}, s3 = {};
  int c = 0;
  for (; c + kTileCols <= cols; c += kTileCols) {
    const V16 xv = LAS_LOAD_V16(x + c);
    s0 += __builtin_convertvector(*reinterpret_cast<const V16i8*>(w0 + c), V16) * xv;
    s1 += __builtin_convertvector(*reinterpret_cast<const V16i8*>(w1 + c), V16) * xv;
    s2 += __builtin_convertvector(*reinterpret_cast<const V16i8*>(w2 + c), V16) * xv;
    s3 += __builtin_convertvector(*reinterpret_cast<const V16i8*>(w3 + c), V16) * xv;
  }
  float r0 = 0.0F, r1 = 0.0F, r2 = 0.0F, r3 = 0.0F;
  for (int i = 0; i < kTileCols; ++i) {
    r0 += s0[i];
    r1 += s1[i];
    r2 += s2[i];
    r3 += s3[i];
  }
  for (; c < cols; ++c) {
    r0 += static_cast<float>(w0[c]) * x[c];
    r1 += static_cast<float>(w1[c]) * x[c];
    r2 += static_cast<float>(w2[c]) * x[c];
    r3 += static_cast<float>(w3[c]) * x[c];
  }
  out[0] = r0;
  out[1] = r1;
  out[2] = r2;
  out[3] = r3;
}

}  // namespace

std::string ConvGeometry::validate() const {
  const auto positive = [](const char* name, int value) -> std::string {
    return value > 0 ? "" : std::string(name) + " = " + std::to_string(value) + ": must be > 0";
  };
  for (const auto& [name, value] :
       {std::pair<const char*, int>{"in_channels", in_channels}, {"in_height", in_height},
        {"in_width", in_width}, {"out_channels", out_channels}, {"kernel_h", kernel_h},
        {"kernel_w", kernel_w}, {"stride_h", stride_h}, {"stride_w", stride_w}}) {
    const std::string why = positive(name, value);
    if (!why.empty()) return why;
  }
  if (pad_h < 0 || pad_w < 0) return "padding must be >= 0";
  if (in_height + 2 * pad_h < kernel_h) {
    return "kernel_h = " + std::to_string(kernel_h) + " is taller than the padded input (" +
           std::to_string(in_height + 2 * pad_h) + " rows)";
  }
  if (in_width + 2 * pad_w < kernel_w) {
    return "kernel_w = " + std::to_string(kernel_w) + " is wider than the padded input (" +
           std::to_string(in_width + 2 * pad_w) + " columns)";
  }
  return "";
}

void im2col(const float* input, const ConvGeometry& g, float* columns) {
  const int oh = g.outHeight();
  const int ow = g.outWidth();
  const std::size_t n = static_cast<std::size_t>(oh) * ow;
  float* row = columns;
  for (int c = 0; c < g.in_channels; ++c) {
    const float* plane = input + static_cast<std::size_t>(c) * g.in_height * g.in_width;
    for (int ki = 0; ki < g.kernel_h; ++ki) {
      for (int kj = 0; kj < g.kernel_w; ++kj, row += n) {
        // The output columns whose input column lies inside the image, found once per kernel tap.
        const int shift = kj - g.pad_w;
        int ox_begin = 0;
        while (ox_begin < ow && ox_begin * g.stride_w + shift < 0) ++ox_begin;
        int ox_end = ow;
        while (ox_end > ox_begin && (ox_end - 1) * g.stride_w + shift >= g.in_width) --ox_end;
        for (int oy = 0; oy < oh; ++oy) {
          float* dst = row + static_cast<std::size_t>(oy) * ow;
          const int iy = oy * g.stride_h - g.pad_h + ki;
          if (iy < 0 || iy >= g.in_height) {
            std::fill(dst, dst + ow, 0.0F);
            continue;
          }
          const float* src = plane + static_cast<std::size_t>(iy) * g.in_width + shift;
          std::fill(dst, dst + ox_begin, 0.0F);
          if (g.stride_w == 1) {
            std::memcpy(dst + ox_begin, src + ox_begin, (ox_end - ox_begin) * sizeof(float));
          } else {
            for (int ox = ox_begin; ox < ox_end; ++ox) dst[ox] = src[ox * g.stride_w];
          }
          std::fill(dst + ox_end, dst + ow, 0.0F);
        }
      }
    }
  }
}

void gemm(int m, int n, int k, const float* a, const float* b, const float* bias, float* c) {
  // A packed into k-major panels of six rows (zero rows past m), so the tile reads it linearly.
  const int row_blocks = (m + kTileRows - 1) / kTileRows;
  std::vector<float> packed(static_cast<std::size_t>(row_blocks) * k * kTileRows, 0.0F);
  for (int r = 0; r < m; ++r) {
    float* panel = packed.data() + static_cast<std::size_t>(r / kTileRows) * k * kTileRows;
    for (int p = 0; p < k; ++p) panel[p * kTileRows + r % kTileRows] = a[static_cast<std::size_t>(r) * k + p];
  }
  std::vector<float> edge;  // the last, partial column block, zero-padded to 16 columns
  float tile[kTileRows * kTileCols];
  for (int j0 = 0; j0 < n; j0 += kTileCols) {
    const int cols = std::min(kTileCols, n - j0);
    const float* bp = b + j0;
    int ldb = n;
    if (cols < kTileCols) {
      edge.assign(static_cast<std::size_t>(k) * kTileCols, 0.0F);
      for (int p = 0; p < k; ++p) {
        std::memcpy(edge.data() + static_cast<std::size_t>(p) * kTileCols,
                    b + static_cast<std::size_t>(p) * n + j0, cols * sizeof(float));
      }
      bp = edge.data();
      ldb = kTileCols;
    }
    for (int blk = 0; blk < row_blocks; ++blk) {
      gemmTile(k, packed.data() + static_cast<std::size_t>(blk) * k * kTileRows, bp, ldb, tile);
      const int rows = std::min(kTileRows, m - blk * kTileRows);
      for (int r = 0; r < rows; ++r) {
        const int row = blk * kTileRows + r;
        const float add = bias != nullptr ? bias[row] : 0.0F;
        float* dst = c + static_cast<std::size_t>(row) * n + j0;
        for (int j = 0; j < cols; ++j) dst[j] = tile[r * kTileCols + j] + add;
      }
    }
  }
}

void gemv(int rows, int cols, const float* w, const float* x, const float* bias, float* y) {
  const std::size_t stride = static_cast<std::size_t>(cols);
  int r = 0;
  float out[4];
  for (; r + 4 <= rows; r += 4) {
    const float* w0 = w + r * stride;
    dot4(cols, w0, w0 + stride, w0 + 2 * stride, w0 + 3 * stride, x, out);
    for (int i = 0; i < 4; ++i) y[r + i] = out[i] + (bias != nullptr ? bias[r + i] : 0.0F);
  }
  for (; r < rows; ++r) {
    const float* wr = w + r * stride;
    dot4(cols, wr, wr, wr, wr, x, out);
    y[r] = out[0] + (bias != nullptr ? bias[r] : 0.0F);
  }
}

QuantizedMatrix quantizeRows(int rows, int cols, const float* w) {
  QuantizedMatrix q;
  q.rows = rows;
  q.cols = cols;
  q.values.resize(static_cast<std::size_t>(rows) * cols);
  q.scales.resize(rows);
  for (int r = 0; r < rows; ++r) {
    const float* wr = w + static_cast<std::size_t>(r) * cols;
    float largest = 0.0F;
    for (int c = 0; c < cols; ++c) largest = std::max(largest, std::fabs(wr[c]));
    const float scale = largest > 0.0F ? largest / 127.0F : 1.0F;
    q.scales[r] = scale;
    std::int8_t* qr = q.values.data() + static_cast<std::size_t>(r) * cols;
    for (int c = 0; c < cols; ++c) {
      const float v = std::nearbyint(wr[c] / scale);
      qr[c] = static_cast<std::int8_t>(std::clamp(v, -127.0F, 127.0F));
    }
  }
  return q;
}

void gemvInt8(const QuantizedMatrix& w, const float* x, const float* bias, float* y) {
  const std::size_t stride = static_cast<std::size_t>(w.cols);
  const std::int8_t* base = w.values.data();
  int r = 0;
  float out[4];
  for (; r + 4 <= w.rows; r += 4) {
    const std::int8_t* w0 = base + r * stride;
    dot4Int8(w.cols, w0, w0 + stride, w0 + 2 * stride, w0 + 3 * stride, x, out);
    for (int i = 0; i < 4; ++i) {
      y[r + i] = out[i] * w.scales[r + i] + (bias != nullptr ? bias[r + i] : 0.0F);
    }
  }
  for (; r < w.rows; ++r) {
    const std::int8_t* wr = base + r * stride;
    dot4Int8(w.cols, wr, wr, wr, wr, x, out);
    y[r] = out[0] * w.scales[r] + (bias != nullptr ? bias[r] : 0.0F);
  }
}

std::string kernelIsa() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq")) {
    return "avx512";
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "avx2";
  return "generic";
}

}  // namespace lidar_active_slam::nn
