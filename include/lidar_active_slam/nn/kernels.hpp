#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lidar_active_slam::nn {

/// The geometry of one 2-D convolution over a (C, H, W) input.
struct ConvGeometry {
  int in_channels = 1;
  int in_height = 1;
  int in_width = 1;
  int out_channels = 1;
  int kernel_h = 1;
  int kernel_w = 1;
  int stride_h = 1;
  int stride_w = 1;
  int pad_h = 0;
  int pad_w = 0;

  int outHeight() const { return (in_height + 2 * pad_h - kernel_h) / stride_h + 1; }
  int outWidth() const { return (in_width + 2 * pad_w - kernel_w) / stride_w + 1; }
  /// Rows of the im2col matrix: C * kh * kw.
  int patchSize() const { return in_channels * kernel_h * kernel_w; }
  /// Empty, or a sentence naming the field that makes the convolution impossible.
  std::string validate() const;
};

/// The input of a convolution ready for im2col: rows of row_len floats; for a strided one each
/// input row split into its stride_w phases of phase_len floats (columns p, p + s, p + 2s, ...),
/// so that every kernel tap becomes a contiguous copy.
struct PatchSource {
  const float* data;
  std::size_t row_len;
  int phase_len;
};

/// Prepares `input` (C, H, W); a strided convolution keeps its phase-split copy in `scratch`.
PatchSource preparePatches(const float* input, const ConvGeometry& g, std::vector<float>* scratch);

/// Columns [n0, n1) (output pixels, row-major) of the (C*kh*kw) x (OH*OW) patch matrix, zeros
/// where the kernel hangs over the padding; row stride n1 - n0.
void im2colRange(const PatchSource& source, const ConvGeometry& g, int n0, int n1, float* columns);

/// The whole patch matrix, so that the convolution becomes one matrix product. `scratch` (may be
/// null) keeps the phase-split input of a strided convolution between calls.
void im2col(const float* input, const ConvGeometry& g, float* columns,
            std::vector<float>* scratch = nullptr);

/// The left operand of gemmPacked: A (rows x depth) in k-major panels of the tile height.
struct PackedRows {
  int rows = 0;
  int depth = 0;
  int tile_rows = 0;
  std::vector<float> panels;
};
PackedRows packRows(int m, int k, const float* a);

/// C (m x n, row stride ldc) = A B (k x n, row stride ldb) + bias (one per row, may be null).
/// Blocked 8 x 32 (AVX-512) or 6 x 16 (AVX2 + FMA) register tiles with a portable fallback.
void gemmPacked(const PackedRows& a, int n, const float* b, int ldb, const float* bias, float* c,
                int ldc);

/// C (m x n) = A (m x k) B (k x n) + bias (one per row of C, may be null). Row-major throughout.
void gemm(int m, int n, int k, const float* a, const float* b, const float* bias, float* c);

/// y (rows) = W (rows x cols, row-major) x + bias (may be null); eight rows per pass over x.
void gemv(int rows, int cols, const float* w, const float* x, const float* bias, float* y);

/// A weight matrix stored as int8 with one scale per output row (w ~= scale[r] * q[r][c]): a
/// quarter of the fp32 memory traffic for the bandwidth-bound big Linear layers. The values are
/// blocked so that the matrix-vector product reads them as one sequential stream: for each group
/// of kGroupRows rows, for each block of kBlockCols columns, the block of every row of the group
/// (zero-padded past the last row and column).
struct QuantizedMatrix {
  static constexpr int kGroupRows = 8;
  static constexpr int kBlockCols = 64;
  int rows = 0;
  int cols = 0;
  std::vector<std::int8_t> values;
  std::vector<float> scales;

  int groups() const { return (rows + kGroupRows - 1) / kGroupRows; }
  int blocks() const { return (cols + kBlockCols - 1) / kBlockCols; }
  std::size_t offset(int r, int c) const {
    return ((static_cast<std::size_t>(r / kGroupRows) * blocks() + c / kBlockCols) * kGroupRows +
            r % kGroupRows) *
               kBlockCols +
           c % kBlockCols;
  }
  std::int8_t at(int r, int c) const { return values[offset(r, c)]; }
};

/// Symmetric per-row quantisation: scale = max|w| / 127, q = round(w / scale).
QuantizedMatrix quantizeRows(int rows, int cols, const float* w);

/// y = dequantised(W) x + bias (may be null). x is quantised to 12-bit integers for the product
/// (scale max|x| / 2047) and the dot products run exactly in int32: widening int8 to int16 costs
/// half the instructions of converting it to fp32, which keeps the product at memory speed.
/// (8-bit x for AVX-512 VNNI was tried: no faster and it lost agreement with the fp32 decisions.)
void gemvInt8(const QuantizedMatrix& w, const float* x, const float* bias, float* y);
/// The same with fp32 x (used below 32 rows, and beyond 131072 columns where int32 lanes could
/// overflow).
void gemvInt8FloatInput(const QuantizedMatrix& w, const float* x, const float* bias, float* y);

/// Which instruction set the dispatched kernels run with on this CPU ("avx512", "avx2", "generic").
std::string kernelIsa();

}  // namespace lidar_active_slam::nn
