#include "lidar_active_slam/nn/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "kernels_x86.hpp"
#include "lidar_active_slam/nn/worker_pool.hpp"

namespace lidar_active_slam::nn {

namespace {

using x86::kDotRows;

// Applies `dot` to kDotRows fp32 rows at a time; a last partial group repeats its final row.
template <typename W, typename Dot>
void rowGroups(int rows, int cols, const W* w, const float* x, Dot dot, float* y) {
  const std::size_t stride = static_cast<std::size_t>(cols);
  float out[kDotRows];
  for (int r = 0; r < rows; r += kDotRows) {
    const W* group[kDotRows];
    for (int i = 0; i < kDotRows; ++i) group[i] = w + std::min(r + i, rows - 1) * stride;
    dot(cols, group, x, out);
    for (int i = 0; i < kDotRows && r + i < rows; ++i) y[r + i] = out[i];
  }
}

}  // namespace

std::string ConvGeometry::validate() const {
  const auto positive = [](const char* name, int value) -> std::string {
    return value > 0 ? "" : std::string(name) + " = " + std::to_string(value) + ": must be > 0";
  };
  for (const auto& [name, value] : {std::pair<const char*, int>{"in_channels", in_channels},
                                    {"in_height", in_height},
                                    {"in_width", in_width},
                                    {"out_channels", out_channels},
                                    {"kernel_h", kernel_h},
                                    {"kernel_w", kernel_w},
                                    {"stride_h", stride_h},
                                    {"stride_w", stride_w}}) {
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

PatchSource preparePatches(const float* input, const ConvGeometry& g, std::vector<float>* scratch) {
  const int sw = g.stride_w;
  PatchSource source{input, static_cast<std::size_t>(g.in_width), g.in_width};
  if (sw == 1) return source;
  // A strided tap reads every sw-th input column. Splitting each input row once into its sw
  // phases (columns p, p + sw, p + 2 sw, ...) turns every tap into a contiguous copy.
  source.phase_len = (g.in_width + sw - 1) / sw;
  source.row_len = static_cast<std::size_t>(sw) * source.phase_len;
  scratch->resize(static_cast<std::size_t>(g.in_channels) * g.in_height * source.row_len);
  const x86::SplitPhases split = x86::kernels().split_phases;
  for (int r = 0; r < g.in_channels * g.in_height; ++r) {
    split(sw, g.in_width, input + static_cast<std::size_t>(r) * g.in_width,
          scratch->data() + static_cast<std::size_t>(r) * source.row_len, source.phase_len);
  }
  source.data = scratch->data();
  return source;
}

void im2colRange(const PatchSource& source, const ConvGeometry& g, int n0, int n1, float* columns,
                 std::size_t ld) {
  // Hoisted: the compiler cannot prove that the stores below leave `g` alone, and outHeight()
  // divides (an idiv per output row was a third of this function's time).
  const int oh = g.outHeight();
  const int ow = g.outWidth();
  const int sw = g.stride_w;
  const int sh = g.stride_h;
  const int pad_h = g.pad_h;
  const int in_height = g.in_height;
  const std::size_t width = ld != 0 ? ld : static_cast<std::size_t>(n1 - n0);
  const x86::CopyRow copy_row = x86::kernels().copy_row;
  const x86::CopyRows copy_rows = x86::kernels().copy_rows;
  // Output column ox reads input column ox * sw + shift = (ox + offset) * sw + phase, shift =
  // kj - pad_w; phase and offset step with kj (no division per tap: the taps of the small late
  // layers copy only a few floats each).
  const int phase0 = ((-g.pad_w % sw) + sw) % sw;
  const int offset0 = (-g.pad_w - phase0) / sw;
  float* row = columns;
  for (int c = 0; c < g.in_channels; ++c) {
    const float* plane = source.data + static_cast<std::size_t>(c) * g.in_height * source.row_len;
    for (int ki = 0; ki < g.kernel_h; ++ki) {
      int phase = phase0;
      int offset = offset0;
      for (int kj = 0; kj < g.kernel_w; ++kj, row += width) {
        if (kj > 0 && ++phase == sw) {
          phase = 0;
          ++offset;
        }
        const int shift = kj - g.pad_w;
        int ox_begin = 0;
        while (ox_begin < ow && ox_begin * sw + shift < 0) ++ox_begin;
        int ox_end = ow;
        while (ox_end > ox_begin && (ox_end - 1) * sw + shift >= g.in_width) --ox_end;
        const float* base =
            plane +
            (sw > 1 ? static_cast<std::ptrdiff_t>(phase) * source.phase_len + offset : shift);
        const int iy_first = ki - pad_h;
        if (n0 == 0 && n1 == oh * ow && ox_begin == 0 && ox_end == ow && iy_first >= 0 &&
            (oh - 1) * sh + iy_first < in_height) {
          // The whole matrix and a tap that never meets the padding (every tap of the cards'
          // layers): all its output rows in one call.
          copy_rows(oh, ow, base + static_cast<std::size_t>(iy_first) * source.row_len,
                    static_cast<std::size_t>(sh) * source.row_len, row,
                    static_cast<std::size_t>(ow));
          continue;
        }
        if (n0 == 0 && n1 == oh * ow) {
          // The whole matrix (the layers' case): output rows in turn, short runs copied inline
          // (a call per run would cost more than the copy for the 4- to 15-wide maps).
          float* dst = row;
          for (int oy = 0; oy < oh; ++oy, dst += ow) {
            const int iy = oy * sh - pad_h + ki;
            if (iy < 0 || iy >= in_height) {
              for (int x = 0; x < ow; ++x) dst[x] = 0.0F;
              continue;
            }
            const float* src = base + static_cast<std::size_t>(iy) * source.row_len;
            for (int x = 0; x < ox_begin; ++x) dst[x] = 0.0F;
            if (ox_end - ox_begin >= 8) {
              copy_row(ox_end - ox_begin, src + ox_begin, dst + ox_begin);
            } else {
              for (int x = ox_begin; x < ox_end; ++x) dst[x] = src[x];
            }
            for (int x = ox_end; x < ow; ++x) dst[x] = 0.0F;
          }
          continue;
        }
        // One output row at a time, clipped to [n0, n1).
        for (int p = n0; p < n1;) {
          const int oy = p / ow;
          const int x0 = p - oy * ow;
          const int x1 = std::min(ow, x0 + (n1 - p));
          float* dst = row + (p - n0) - x0;  // dst[ox] is output column ox of this row
          p += x1 - x0;
          const int iy = oy * g.stride_h - g.pad_h + ki;
          if (iy < 0 || iy >= g.in_height) {
            std::fill(dst + x0, dst + x1, 0.0F);
            continue;
          }
          const float* src =
              plane + static_cast<std::size_t>(iy) * source.row_len +
              (sw > 1 ? static_cast<std::ptrdiff_t>(phase) * source.phase_len + offset : shift);
          const int copy_begin = std::clamp(ox_begin, x0, x1);
          const int copy_end = std::clamp(ox_end, copy_begin, x1);
          for (int x = x0; x < copy_begin; ++x) dst[x] = 0.0F;
          copy_row(copy_end - copy_begin, src + copy_begin, dst + copy_begin);
          for (int x = copy_end; x < x1; ++x) dst[x] = 0.0F;
        }
      }
    }
  }
}

void im2col(const float* input, const ConvGeometry& g, float* columns, std::vector<float>* scratch,
            std::size_t ld) {
  std::vector<float> local;
  const PatchSource source = preparePatches(input, g, scratch != nullptr ? scratch : &local);
  im2colRange(source, g, 0, g.outHeight() * g.outWidth(), columns, ld);
}

void col2im(const float* columns, const ConvGeometry& g, float* grad_input,
            std::vector<float>* scratch, std::size_t ld) {
  const x86::Kernels& kern = x86::kernels();
  const int oh = g.outHeight();
  const int ow = g.outWidth();
  const int sw = g.stride_w;
  if (ld == 0) ld = static_cast<std::size_t>(oh) * ow;
  // The same layout im2col reads: for a strided convolution each input row split into phases.
  const int phase_len = sw > 1 ? (g.in_width + sw - 1) / sw : g.in_width;
  const std::size_t row_len = static_cast<std::size_t>(sw > 1 ? sw * phase_len : g.in_width);
  const std::size_t plane_rows = static_cast<std::size_t>(g.in_channels) * g.in_height;
  float* target = grad_input;
  if (sw > 1) {
    scratch->resize(plane_rows * row_len);
    target = scratch->data();
  }
  std::fill(target, target + plane_rows * row_len, 0.0F);
  const int phase0 = ((-g.pad_w % sw) + sw) % sw;  // stepped with kj as in im2colRange
  const int offset0 = (-g.pad_w - phase0) / sw;
  const float* row = columns;
  for (int c = 0; c < g.in_channels; ++c) {
    float* plane = target + static_cast<std::size_t>(c) * g.in_height * row_len;
    for (int ki = 0; ki < g.kernel_h; ++ki) {
      int phase = phase0;
      int offset = offset0;
      for (int kj = 0; kj < g.kernel_w; ++kj, row += ld) {
        if (kj > 0 && ++phase == sw) {
          phase = 0;
          ++offset;
        }
        const int shift = kj - g.pad_w;
        int ox_begin = 0;
        while (ox_begin < ow && ox_begin * sw + shift < 0) ++ox_begin;
        int ox_end = ow;
        while (ox_end > ox_begin && (ox_end - 1) * sw + shift >= g.in_width) --ox_end;
        if (ox_end <= ox_begin) continue;
        for (int oy = 0; oy < oh; ++oy) {
          const int iy = oy * g.stride_h - g.pad_h + ki;
          if (iy < 0 || iy >= g.in_height) continue;  // a padding tap: no input to reach
          float* dst = plane + static_cast<std::size_t>(iy) * row_len +
                       (sw > 1 ? static_cast<std::ptrdiff_t>(phase) * phase_len + offset : shift);
          kern.add_row(ox_end - ox_begin, row + static_cast<std::size_t>(oy) * ow + ox_begin,
                       dst + ox_begin);
        }
      }
    }
  }
  if (sw > 1) mergePhases(target, g, grad_input);
}

void mergePhases(const float* phases, const ConvGeometry& g, float* grad_input) {
  const int sw = g.stride_w;
  const int phase_len = (g.in_width + sw - 1) / sw;
  const std::size_t row_len = static_cast<std::size_t>(sw) * phase_len;
  const std::size_t plane_rows = static_cast<std::size_t>(g.in_channels) * g.in_height;
  for (std::size_t r = 0; r < plane_rows; ++r) {
    const float* src = phases + r * row_len;
    float* dst = grad_input + r * g.in_width;
    for (int p = 0; p < sw; ++p) {
      const float* phase = src + static_cast<std::size_t>(p) * phase_len;
      int j = 0;
      for (int x = p; x < g.in_width; x += sw) dst[x] = phase[j++];
    }
  }
}

void packRows(int m, int k, const float* a, int lda, PackedRows* packed) {
  // k-major panels of the tile height (zero rows past m), so the tile reads A linearly.
  packed->rows = m;
  packed->depth = k;
  packed->tile_rows = x86::kernels().tile_rows;
  const int tile_rows = packed->tile_rows;
  const int row_blocks = (m + tile_rows - 1) / tile_rows;
  packed->panels.resize(static_cast<std::size_t>(row_blocks) * k * tile_rows);
  for (int blk = 0; blk < row_blocks; ++blk) {
    float* panel = packed->panels.data() + static_cast<std::size_t>(blk) * k * tile_rows;
    for (int r = 0; r < tile_rows; ++r) {
      const int row = blk * tile_rows + r;
      if (row >= m) {
        for (int p = 0; p < k; ++p) panel[p * tile_rows + r] = 0.0F;
        continue;
      }
      const float* src = a + static_cast<std::size_t>(row) * lda;
      for (int p = 0; p < k; ++p) panel[p * tile_rows + r] = src[p];
    }
  }
}

void packRowsTransposed(int m, int k, const float* t, int ldt, PackedRows* packed) {
  packed->rows = m;
  packed->depth = k;
  packed->tile_rows = x86::kernels().tile_rows;
  const int tile_rows = packed->tile_rows;
  const int row_blocks = (m + tile_rows - 1) / tile_rows;
  packed->panels.resize(static_cast<std::size_t>(row_blocks) * k * tile_rows);
  for (int blk = 0; blk < row_blocks; ++blk) {
    float* panel = packed->panels.data() + static_cast<std::size_t>(blk) * k * tile_rows;
    const int rows = std::min(tile_rows, m - blk * tile_rows);
    for (int p = 0; p < k; ++p) {
      // A[row][p] = T[p][row]: one contiguous run of T per depth step.
      const float* src = t + static_cast<std::size_t>(p) * ldt + blk * tile_rows;
      float* dst = panel + static_cast<std::size_t>(p) * tile_rows;
      int r = 0;
      for (; r < rows; ++r) dst[r] = src[r];
      for (; r < tile_rows; ++r) dst[r] = 0.0F;
    }
  }
}

PackedRows packRows(int m, int k, const float* a) {
  PackedRows packed;
  packRows(m, k, a, k, &packed);
  return packed;
}

void gemmPacked(const PackedRows& a, int n, const float* b, int ldb, const float* bias, float* c,
                int ldc, bool accumulate, GemmWorkspace* workspace, WorkerPool* pool) {
  const x86::Kernels& kern = x86::kernels();
  const int tile_cols = kern.tile_cols;
  const int m = a.rows;
  const int k = a.depth;
  const int tile_rows = kern.tile_rows;
  if (a.tile_rows != tile_rows) throw std::logic_error("gemmPacked: A packed for another tile");
  const int row_blocks = (m + tile_rows - 1) / tile_rows;
  const int col_blocks = (n + tile_cols - 1) / tile_cols;
  GemmWorkspace local;
  GemmWorkspace& ws = workspace != nullptr ? *workspace : local;
  // The last, partial column block, zero-padded to a whole tile, or to a half tile when it fits
  // one (the half-width kernel then computes it: a 16-pixel layer wastes nothing); copied once,
  // before the parts.
  const int edge_cols = n % tile_cols;
  const int edge_width = edge_cols <= tile_cols / 2 ? tile_cols / 2 : tile_cols;
  if (edge_cols != 0) {
    ws.edge.resize(static_cast<std::size_t>(k) * edge_width);
    const int j0 = n - edge_cols;
    for (int p = 0; p < k; ++p) {
      float* dst = ws.edge.data() + static_cast<std::size_t>(p) * edge_width;
      std::memcpy(dst, b + static_cast<std::size_t>(p) * ldb + j0, edge_cols * sizeof(float));
      std::fill(dst + edge_cols, dst + edge_width, 0.0F);
    }
  }
  const float* edge = ws.edge.data();
  const auto columns = [&](int cb0, int cb1) {
    alignas(64) float tile[x86::kMaxTileFloats];
    for (int cb = cb0; cb < cb1; ++cb) {
      const int j0 = cb * tile_cols;
      const int cols = std::min(tile_cols, n - j0);
      const bool at_edge = cols < tile_cols;
      const float* bp = at_edge ? edge : b + j0;
      const int ld = at_edge ? edge_width : ldb;
      const int tile_width = at_edge ? edge_width : tile_cols;
      const x86::GemmTile product = tile_width == tile_cols ? kern.gemm_tile : kern.gemm_tile_half;
      for (int blk = 0; blk < row_blocks; ++blk) {
        product(k, a.panels.data() + static_cast<std::size_t>(blk) * k * tile_rows, bp, ld, tile);
        const int rows = std::min(tile_rows, m - blk * tile_rows);
        for (int r = 0; r < rows; ++r) {
          const int row = blk * tile_rows + r;
          const float add = bias != nullptr ? bias[row] : 0.0F;
          kern.bias_row(cols, tile + r * tile_width, add,
                        c + static_cast<std::size_t>(row) * ldc + j0, accumulate);
        }
      }
    }
  };
  const int parts = pool != nullptr ? std::min(pool->threads(), col_blocks) : 1;
  runParts(pool, parts,
           [&](int part) { columns(col_blocks * part / parts, col_blocks * (part + 1) / parts); });
}

void gemm(int m, int n, int k, const float* a, const float* b, const float* bias, float* c) {
  gemmPacked(packRows(m, k, a), n, b, n, bias, c, n);
}

void gemmNT(int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c,
            int ldc, bool accumulate, WorkerPool* pool) {
  const x86::Kernels& kern = x86::kernels();
  const int tr = kern.nt_rows;
  const int tc = kern.nt_cols;
  // A block of kBlockK columns of every row of A stays in L2 while the rows of B stream past.
  constexpr int kBlockK = 1024;
  const int col_groups = (n + tc - 1) / tc;
  const auto rowsOfB = [&](int g0, int g1) {
    alignas(64) float tile[x86::kMaxNtTileFloats];
    const float* ap[4];
    const float* bp[4];
    if (!accumulate) {
      for (int i = 0; i < m; ++i) {
        float* row = c + static_cast<std::size_t>(i) * ldc;
        std::fill(row + g0 * tc, row + std::min(n, g1 * tc), 0.0F);
      }
    }
    for (int k0 = 0; k0 < k; k0 += kBlockK) {
      const int kk = std::min(kBlockK, k - k0);
      for (int g = g0; g < g1; ++g) {
        const int j0 = g * tc;
        const int cols = std::min(tc, n - j0);
        for (int j = 0; j < tc; ++j) {
          bp[j] = b + static_cast<std::size_t>(std::min(j0 + j, n - 1)) * ldb + k0;
        }
        for (int i0 = 0; i0 < m; i0 += tr) {
          const int rows = std::min(tr, m - i0);
          for (int i = 0; i < tr; ++i) {
            ap[i] = a + static_cast<std::size_t>(std::min(i0 + i, m - 1)) * lda + k0;
          }
          kern.gemm_nt_tile(kk, ap, bp, tile);
          for (int i = 0; i < rows; ++i) {
            float* dst = c + static_cast<std::size_t>(i0 + i) * ldc + j0;
            for (int j = 0; j < cols; ++j) dst[j] += tile[i * tc + j];
          }
        }
      }
    }
  };
  const int parts = pool != nullptr ? std::min(pool->threads(), col_groups) : 1;
  runParts(pool, parts,
           [&](int part) { rowsOfB(col_groups * part / parts, col_groups * (part + 1) / parts); });
}

void gemv(int rows, int cols, const float* w, const float* x, const float* bias, float* y) {
  rowGroups(rows, cols, w, x, x86::kernels().dot, y);
  if (bias != nullptr) {
    for (int r = 0; r < rows; ++r) y[r] += bias[r];
  }
}

QuantizedMatrix quantizeRows(int rows, int cols, const float* w) {
  static_assert(QuantizedMatrix::kGroupRows == kDotRows, "one group per kernel call");
  static_assert(QuantizedMatrix::kBlockCols == x86::kBlockCols, "one layout");
  QuantizedMatrix q;
  q.rows = rows;
  q.cols = cols;
  q.values.assign(static_cast<std::size_t>(q.groups()) * q.blocks() * QuantizedMatrix::kGroupRows *
                      QuantizedMatrix::kBlockCols,
                  0);
  q.scales.resize(rows);
  for (int r = 0; r < rows; ++r) {
    const float* wr = w + static_cast<std::size_t>(r) * cols;
    float largest = 0.0F;
    for (int c = 0; c < cols; ++c) largest = std::max(largest, std::fabs(wr[c]));
    const float scale = largest > 0.0F ? largest / 127.0F : 1.0F;
    q.scales[r] = scale;
    for (int c = 0; c < cols; ++c) {
      const float v = std::nearbyint(wr[c] / scale);
      q.values[q.offset(r, c)] = static_cast<std::int8_t>(std::clamp(v, -127.0F, 127.0F));
    }
  }
  return q;
}

namespace {

// Runs `dot` over every row group; `finish(row, raw)` turns a raw dot product into y[row].
template <typename X, typename Raw, typename Dot, typename Finish>
void overGroups(const QuantizedMatrix& w, const X* x_padded, Dot dot, Finish finish) {
  const std::size_t group_size = static_cast<std::size_t>(w.blocks()) *
                                 QuantizedMatrix::kGroupRows * QuantizedMatrix::kBlockCols;
  Raw out[kDotRows];
  for (int g = 0; g < w.groups(); ++g) {
    dot(w.blocks(), w.values.data() + g * group_size, x_padded, out);
    for (int i = 0; i < kDotRows && g * kDotRows + i < w.rows; ++i)
      finish(g * kDotRows + i, out[i]);
  }
}

}  // namespace

void gemvInt8(const QuantizedMatrix& w, const float* x, const float* bias, float* y) {
  const x86::Kernels& kern = x86::kernels();
  const std::size_t padded_cols =
      static_cast<std::size_t>(w.blocks()) * QuantizedMatrix::kBlockCols;
  float largest = 0.0F;
  float poison = 0.0F;  // 0 * x is NaN exactly when x is NaN or infinite; std::max would drop NaN
  for (int c = 0; c < w.cols; ++c) {
    largest = std::max(largest, std::fabs(x[c]));
    poison += 0.0F * x[c];
  }
  if (!std::isfinite(poison)) {
    // A non-finite input has no integer image (its conversion is undefined): the output says so,
    // so that the policy's stop-on-NaN fires as it does in fp32.
    std::fill(y, y + w.rows, std::numeric_limits<float>::quiet_NaN());
    return;
  }
  // Few rows do not repay quantising x.
  if (w.rows < 32) {
    gemvInt8FloatInput(w, x, bias, y);
    return;
  }
  // x as 12-bit integers (error at most max|x| / 4094 per input, 16 times below the weights'
  // rounding), then exact integer dot products.
  const float input_scale = largest > 0.0F ? largest / x86::kInt16InputLimit : 1.0F;
  const float inverse = 1.0F / input_scale;
  std::vector<std::int16_t> xq(padded_cols, 0);
  for (int c = 0; c < w.cols; ++c) {
    // Round half away from zero with a truncating conversion: this loop vectorises, unlike
    // nearbyint(), and it runs once per input of the 50176-wide layer.
    const float v = x[c] * inverse;
    xq[c] = static_cast<std::int16_t>(static_cast<int>(v + std::copysign(0.5F, v)));
  }
  overGroups<std::int16_t, std::int64_t>(
      w, xq.data(), kern.dot_int16, [&](int r, std::int64_t raw) {
        y[r] = static_cast<float>(static_cast<double>(raw) * (w.scales[r] * input_scale)) +
               (bias != nullptr ? bias[r] : 0.0F);
      });
}

void gemvInt8FloatInput(const QuantizedMatrix& w, const float* x, const float* bias, float* y) {
  std::vector<float> padded(static_cast<std::size_t>(w.blocks()) * QuantizedMatrix::kBlockCols,
                            0.0F);
  std::copy(x, x + w.cols, padded.begin());
  overGroups<float, float>(w, padded.data(), x86::kernels().dot_int8, [&](int r, float raw) {
    y[r] = raw * w.scales[r] + (bias != nullptr ? bias[r] : 0.0F);
  });
}

std::string kernelIsa() { return x86::kernels().isa; }

}  // namespace lidar_active_slam::nn
