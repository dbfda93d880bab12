#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

// The instruction-set-specific inner loops behind kernels.cpp (private to the nn module).
namespace lidar_active_slam::nn::x86 {

/// Rows of the GEMM register tile of the portable and AVX2 kernels (AVX-512 uses 8).
constexpr int kTileRows = 6;
/// Rows of W per pass over x in the matrix-vector products: x (up to 200 kB, in L2) is read once
/// per eight rows, not once per row.
constexpr int kDotRows = 8;
/// Columns of one block of the int8 layout (QuantizedMatrix::kBlockCols).
constexpr int kBlockCols = 64;

/// One tile_rows x tile_cols tile of C = A B over the depth k: `a` packed k-major ([k][rows]), `b`
/// with row stride ldb and at least tile_cols readable columns; the tile goes to out
/// ([rows][tile_cols]). The half kernels do the same for tile_cols / 2 columns.
using GemmTile = void (*)(int k, const float* a, const float* b, int ldb, float* out);
/// out[i] = w_i . x for kDotRows rows of `cols` floats (or int8 values) each.
using Dot = void (*)(int cols, const float* const* w, const float* x, float* out);
/// out[i] = q_i . x for the kDotRows rows of one blocked int8 group (QuantizedMatrix layout:
/// `blocks` blocks of kDotRows x 64 values), x fp32 zero-padded to blocks * 64.
using DotInt8 = void (*)(int blocks, const std::int8_t* group, const float* x, float* out);
/// The same in exact integer arithmetic with x quantised to int16 (|x| <= kInt16InputLimit):
/// int8 -> int16 widening and a pairwise multiply-add cost half the instructions of the int8 ->
/// fp32 conversion. The int32 vector lanes are flushed into int64 sums every kFlushBlocks blocks,
/// so the result is exact at any width (a 50176-wide row of same-sign products reaches 1.3e10,
/// six times past int32).
using DotInt16 = void (*)(int blocks, const std::int8_t* group, const std::int16_t* x,
                          std::int64_t* out);
constexpr int kInt16InputLimit = 2047;
/// An int32 lane adds at most kFlushBlocks * 64 / 8 products of at most 127 * 2047 between
/// flushes (8 lanes in AVX2, the narrowest vector set): 256 * 8 * 259969 < 2^31.
constexpr int kFlushBlocks = 256;

/// The two runs of output pixels one implicit-GEMM tile computes (each of one output row):
/// half h reads count[h] (0 to tile_cols / 2) floats at offset[h] past each tap's row and writes
/// output pixels pixel[h], pixel[h] + 1, ...
struct GatherRuns {
  std::ptrdiff_t offset[2];
  int count[2];
  int pixel[2];
};
/// The GEMM tile with B read straight from a convolution's (phase-split) input instead of a
/// patch matrix (an implicit GEMM), bias added on the way into the output: depth step p reads its
/// halves at rows[p] + offset[h] (zeros past a count, nothing read there); out[r * ldo + pixel[h]
/// + j] = (A B)[r][h, j] + bias[r] for r < out_rows, j < count[h], nothing else written. The same
/// products in the same order as GemmTile over the patch matrix those rows form, then the same
/// addition as BiasRow: the same bits.
using GatherTile = void (*)(int k, const float* a, const float* const* rows, const GatherRuns& runs,
                            const float* bias, int out_rows, float* out, std::size_t ldo);
/// out[i * nt_cols + j] = a_i . b_j over k floats, for nt_rows rows of A and nt_cols rows of B
/// (the "A B^T" products: batch Linear forward, convolution weight gradients).
using GemmNtTile = void (*)(int k, const float* const* a, const float* const* b, float* out);
/// The gather tile's products (B read at rows[p] + offset[h], zeros past count[h]) added into
/// rows of their own: dst[r][pixel[h] + j] += (A B)[r][h, j] for r < out_rows, j < count[h],
/// nothing else written; the rows are updated one after another, so they may overlap. A
/// convolution's input gradient: A = W^T, B = dY, each row a kernel tap's place in the
/// (phase-split) input gradient (col2im folded into the tile's stores, no dcols matrix).
using ScatterAddTile = void (*)(int k, const float* a, const float* const* rows,
                                const GatherRuns& runs, int out_rows, float* const* dst);
/// out[i * nt_cols + j] = sum over runs r < count, t < len of a[i][a_off[r] + t] *
/// b[j][b_off[r] + t]: the A B^T tile over runs of equal length at per-run offsets, summed in
/// registers over every run (a convolution's weight gradient straight from dY and the
/// (phase-split) input, one run per output row: no patch matrix).
using GemmNtRunsTile = void (*)(int count, int len, const std::ptrdiff_t* a_off,
                                const std::ptrdiff_t* b_off, const float* const* a,
                                const float* const* b, float* out);
/// dst[i] += src[i] for i < n (col2im's scatter of one kernel tap's row).
using AddRow = void (*)(int n, const float* src, float* dst);
/// dst[i] = src[i] for i < n (im2col's short runs: a call of memcpy costs more than the copy).
using CopyRow = void (*)(int n, const float* src, float* dst);
/// `rows` runs of n floats: dst + r * dst_stride = src + r * src_stride (every output row of one
/// im2col tap in one call).
using CopyRows = void (*)(int rows, int n, const float* src, std::size_t src_stride, float* dst,
                          std::size_t dst_stride);
/// Splits one input row of `width` floats into its `stride` phases (phase p: columns p, p + stride,
/// ...) at dst + p * phase_len: the layout that makes every strided kernel tap a contiguous copy.
using SplitPhases = void (*)(int stride, int width, const float* src, float* dst, int phase_len);

/// out[i] = max(in[i], 0) over n floats, NaN kept (the ReLU forward).
using ReluRow = void (*)(std::size_t n, const float* in, float* out);
/// dx[i] = y[i] > 0 ? dy[i] : 0 over n floats (the ReLU backward from its output).
using ReluGradRow = void (*)(std::size_t n, const float* y, const float* dy, float* dx);
/// dst[i] = src[i] + add (accumulate: dst[i] += src[i] + add) for i < n (a GEMM tile's row into C
/// with its bias).
using BiasRow = void (*)(int n, const float* src, float add, float* dst, bool accumulate);

/// The constants of one Adam step (adam.cpp): gradient scale (clipping), the moments' decay
/// rates, the learning rate and the bias corrections 1 / (1 - beta^t), epsilon.
struct AdamConstants {
  float scale;
  float beta1;
  float beta2;
  float learning_rate;
  float correction1;
  float correction2;
  float epsilon;
};
/// One Adam step over n values: g = scale * grad; m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2;
/// w -= lr (m c1) / (sqrt(v c2) + eps).
using AdamStep = void (*)(std::size_t n, const AdamConstants& k, const float* grad, float* m,
                          float* v, float* w);
/// sum of x[i]^2 over n floats, accumulated in double (the global gradient norm).
using SumSquares = double (*)(std::size_t n, const float* x);

struct Kernels {
  const char* isa;
  int tile_rows;
  int tile_cols;
  GemmTile gemm_tile;
  GemmTile gemm_tile_half;  ///< tile_rows x tile_cols / 2 (a narrow last column block)
  Dot dot;
  DotInt8 dot_int8;
  DotInt16 dot_int16;
  int nt_rows;
  int nt_cols;
  GemmNtTile gemm_nt_tile;
  AddRow add_row;
  CopyRow copy_row;
  SplitPhases split_phases;
  CopyRows copy_rows;
  AdamStep adam_step;
  SumSquares sum_squares;
  ReluRow relu;
  ReluGradRow relu_grad;
  BiasRow bias_row;
  GatherTile gather_tile;
  GemmNtRunsTile gemm_nt_runs_tile;  ///< nt_rows x nt_cols, like gemm_nt_tile
  ScatterAddTile scatter_add_tile;   ///< tile_rows x two runs of tile_cols / 2, like gather_tile
};

/// The largest register tiles of any set (stack buffers are sized by them).
constexpr int kMaxTileFloats = 8 * 32;
constexpr int kMaxNtTileFloats = 4 * 4;

/// The widest set this CPU runs: AVX-512 (8 x 32 tiles), AVX2 + FMA (6 x 16) or portable code.
const Kernels& kernels();
/// The portable kernels, whatever the CPU (for tests of the dispatch itself).
const Kernels& genericKernels();
/// Every set this CPU can run, the portable one first (the tests check each against it).
std::vector<const Kernels*> runnableKernels();

}  // namespace lidar_active_slam::nn::x86
