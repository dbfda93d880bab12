#pragma once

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
/// with row stride ldb and at least cols() readable columns; the tile goes to out ([6][cols()]).
using GemmTile = void (*)(int k, const float* a, const float* b, int ldb, float* out);
/// out[i] = w_i . x for kDotRows rows of `cols` floats (or int8 values) each.
using Dot = void (*)(int cols, const float* const* w, const float* x, float* out);
/// out[i] = q_i . x for the kDotRows rows of one blocked int8 group (QuantizedMatrix layout:
/// `blocks` blocks of kDotRows x 64 values), x fp32 zero-padded to blocks * 64.
using DotInt8 = void (*)(int blocks, const std::int8_t* group, const float* x, float* out);
/// The same in exact int32 arithmetic with x quantised to int16 (|x| <= kInt16InputLimit, so that
/// no int32 lane overflows for up to kMaxInt16Cols columns): int8 -> int16 widening and a pairwise
/// multiply-add cost half the instructions of the int8 -> fp32 conversion.
using DotInt16 = void (*)(int blocks, const std::int8_t* group, const std::int16_t* x,
                          std::int32_t* out);
constexpr int kInt16InputLimit = 2047;
/// Each int32 lane adds cols / 16 pairs of products of at most 127 * 2047.
constexpr int kMaxInt16Cols = 131072;

struct Kernels {
  const char* isa;
  int tile_rows;
  int tile_cols;
  GemmTile gemm_tile;
  Dot dot;
  DotInt8 dot_int8;
  DotInt16 dot_int16;
};

/// The widest set this CPU runs: AVX-512 (6 x 32 tiles), AVX2 + FMA (6 x 16) or portable code.
const Kernels& kernels();
/// The portable kernels, whatever the CPU (for tests of the dispatch itself).
const Kernels& genericKernels();
/// Every set this CPU can run, the portable one first (the tests check each against it).
std::vector<const Kernels*> runnableKernels();

}  // namespace lidar_active_slam::nn::x86
