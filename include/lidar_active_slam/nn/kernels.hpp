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
/// where the kernel hangs over the padding; row stride `ld` (0: n1 - n0). A batch writes each
/// sample's columns side by side into one wide matrix (ld = N * OH * OW).
void im2colRange(const PatchSource& source, const ConvGeometry& g, int n0, int n1, float* columns,
                 std::size_t ld = 0);

/// The whole patch matrix, so that the convolution becomes one matrix product. `scratch` (may be
/// null) keeps the phase-split input of a strided convolution between calls.
void im2col(const float* input, const ConvGeometry& g, float* columns,
            std::vector<float>* scratch = nullptr, std::size_t ld = 0);

/// The adjoint of im2col (its backward pass): grad_input (C, H, W) = im2col^T(columns), columns of
/// row stride ld (0: OH * OW). Each kernel tap's row is added back as one contiguous run into the
/// stride-phase-split layout that im2col reads (`scratch`), which is then merged back into
/// (C, H, W); padding taps are dropped.
void col2im(const float* columns, const ConvGeometry& g, float* grad_input,
            std::vector<float>* scratch, std::size_t ld = 0);

/// grad_input (C, H, W) from the stride-phase-split layout of preparePatches (row_len, phase_len
/// as there): the last step of col2im.
void mergePhases(const float* phases, const ConvGeometry& g, float* grad_input);

/// The left operand of gemmPacked: A (rows x depth) in k-major panels of the tile height.
struct PackedRows {
  int rows = 0;
  int depth = 0;
  int tile_rows = 0;
  std::vector<float> panels;
};
PackedRows packRows(int m, int k, const float* a);
/// The same into `out`, reusing its storage; A has row stride lda.
void packRows(int m, int k, const float* a, int lda, PackedRows* out);
/// Packs A = T^T where T is (k x m, row stride ldt): W^T for a backward pass without a transposed
/// copy.
void packRowsTransposed(int m, int k, const float* t, int ldt, PackedRows* out);

/// Scratch of the GEMMs, kept by the caller so that a steady-state pass allocates nothing.
struct GemmWorkspace {
  std::vector<float> edge;  // the last, partial column block of B, zero-padded
  std::vector<float> tile;
};

class WorkerPool;

/// C (m x n, row stride ldc) = A B (k x n, row stride ldb) + bias (one per row, may be null);
/// accumulate: C += A B + bias. Blocked 8 x 32 (AVX-512) or 6 x 16 (AVX2 + FMA) register tiles
/// with a portable fallback. `pool` (may be null) splits the column blocks over its threads.
void gemmPacked(const PackedRows& a, int n, const float* b, int ldb, const float* bias, float* c,
                int ldc, bool accumulate = false, GemmWorkspace* workspace = nullptr,
                WorkerPool* pool = nullptr);

/// C (m x n) = A (m x k) B (k x n) + bias (one per row of C, may be null). Row-major throughout.
void gemm(int m, int n, int k, const float* a, const float* b, const float* bias, float* c);

/// C (m x n, row stride ldc) = A B^T (+ C when accumulate): A (m x k, row stride lda), B (n x k,
/// row stride ldb): dot products of rows, vectorised along k, in register tiles of rows of A x
/// rows of B, k blocked so that the block of A stays in cache. Every row of B is read once from
/// memory whatever m is: the batch forward Y = X W^T of a Linear layer, and dW += dY cols^T of
/// a convolution. `pool` (may be null) splits the rows of B over its threads.
void gemmNT(int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c,
            int ldc, bool accumulate = false, WorkerPool* pool = nullptr);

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
/// (scale max|x| / 2047) and the dot products run exactly in integers (int32 vector lanes flushed
/// into int64 sums, exact at any width): widening int8 to int16 costs half the instructions of
/// converting it to fp32, which keeps the product at memory speed. A NaN or infinite input makes
/// every output NaN (it has no integer image).
/// (8-bit x for AVX-512 VNNI was tried: no faster and it lost agreement with the fp32 decisions.)
void gemvInt8(const QuantizedMatrix& w, const float* x, const float* bias, float* y);
/// The same with fp32 x (used below 32 rows).
void gemvInt8FloatInput(const QuantizedMatrix& w, const float* x, const float* bias, float* y);

/// Which instruction set the dispatched kernels run with on this CPU ("avx512", "avx2", "generic").
std::string kernelIsa();

}  // namespace lidar_active_slam::nn
