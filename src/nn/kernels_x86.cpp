#include "kernels_x86.hpp"

// GCC 12's AVX-512 headers start results from _mm512_undefined_*(), which its own
// -Wuninitialized flags when inlined into our code (a false positive in the headers).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

// The build is plain -O3 without -march: each fast loop is compiled for its instruction set with
// a target attribute and picked at run time from what the CPU reports.
namespace lidar_active_slam::nn::x86 {

namespace {

// ---- portable ----------------------------------------------------------------------------------

void tileGeneric(int k, const float* a, const float* b, int ldb, float* out) {
  float acc[kTileRows][16] = {};
  for (int p = 0; p < k; ++p) {
    const float* bp = b + static_cast<std::ptrdiff_t>(p) * ldb;
    for (int r = 0; r < kTileRows; ++r) {
      const float ar = a[p * kTileRows + r];
      for (int j = 0; j < 16; ++j) acc[r][j] += ar * bp[j];
    }
  }
  for (int r = 0; r < kTileRows; ++r) {
    for (int j = 0; j < 16; ++j) out[r * 16 + j] = acc[r][j];
  }
}

void dotGeneric(int cols, const float* const* w, const float* x, float* out) {
  for (int i = 0; i < kDotRows; ++i) {
    float s = 0.0F;
    for (int c = 0; c < cols; ++c) s += w[i][c] * x[c];
    out[i] = s;
  }
}

void dotInt8Generic(int blocks, const std::int8_t* group, const float* x, float* out) {
  for (int i = 0; i < kDotRows; ++i) out[i] = 0.0F;
  for (int b = 0; b < blocks; ++b) {
    for (int i = 0; i < kDotRows; ++i) {
      const std::int8_t* w = group + (static_cast<std::size_t>(b) * kDotRows + i) * kBlockCols;
      float s = 0.0F;
      for (int c = 0; c < kBlockCols; ++c) s += static_cast<float>(w[c]) * x[b * kBlockCols + c];
      out[i] += s;
    }
  }
}

void dotInt16Generic(int blocks, const std::int8_t* group, const std::int16_t* x,
                     std::int32_t* out) {
  for (int i = 0; i < kDotRows; ++i) out[i] = 0;
  for (int b = 0; b < blocks; ++b) {
    for (int i = 0; i < kDotRows; ++i) {
      const std::int8_t* w = group + (static_cast<std::size_t>(b) * kDotRows + i) * kBlockCols;
      for (int c = 0; c < kBlockCols; ++c) out[i] += w[c] * x[b * kBlockCols + c];
    }
  }
}

// ---- AVX2 + FMA --------------------------------------------------------------------------------

__attribute__((target("avx2,fma"))) float sum8(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

// 6 x 16: twelve accumulators, two B vectors and one broadcast fill the 16 ymm registers.
__attribute__((target("avx2,fma"))) void tileAvx2(int k, const float* a, const float* b, int ldb,
                                                  float* out) {
  __m256 c[kTileRows][2];
  for (auto& row : c) row[0] = row[1] = _mm256_setzero_ps();
  for (int p = 0; p < k; ++p) {
    const float* bp = b + static_cast<std::ptrdiff_t>(p) * ldb;
    const __m256 b0 = _mm256_loadu_ps(bp);
    const __m256 b1 = _mm256_loadu_ps(bp + 8);
    const float* ap = a + p * kTileRows;
    for (int r = 0; r < kTileRows; ++r) {
      const __m256 ar = _mm256_broadcast_ss(ap + r);
      c[r][0] = _mm256_fmadd_ps(ar, b0, c[r][0]);
      c[r][1] = _mm256_fmadd_ps(ar, b1, c[r][1]);
    }
  }
  for (int r = 0; r < kTileRows; ++r) {
    _mm256_storeu_ps(out + r * 16, c[r][0]);
    _mm256_storeu_ps(out + r * 16 + 8, c[r][1]);
  }
}

__attribute__((target("avx2,fma"))) void dotAvx2(int cols, const float* const* w, const float* x,
                                                 float* out) {
  __m256 s[kDotRows];
  for (auto& v : s) v = _mm256_setzero_ps();
  int c = 0;
  for (; c + 8 <= cols; c += 8) {
    const __m256 xv = _mm256_loadu_ps(x + c);
    for (int i = 0; i < kDotRows; ++i) s[i] = _mm256_fmadd_ps(_mm256_loadu_ps(w[i] + c), xv, s[i]);
  }
  for (int i = 0; i < kDotRows; ++i) {
    float t = sum8(s[i]);
    for (int j = c; j < cols; ++j) t += w[i][j] * x[j];
    out[i] = t;
  }
}

__attribute__((target("avx2,fma"))) void dotInt8Avx2(int blocks, const std::int8_t* group,
                                                     const float* x, float* out) {
  __m256 s[kDotRows];
  for (auto& v : s) v = _mm256_setzero_ps();
  const std::int8_t* w = group;
  for (int b = 0; b < blocks; ++b, x += kBlockCols) {
    for (int j = 0; j < kBlockCols; j += 8) {
      const __m256 xv = _mm256_loadu_ps(x + j);
      for (int i = 0; i < kDotRows; ++i) {
        const __m128i q = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(w + i * kBlockCols + j));
        s[i] = _mm256_fmadd_ps(_mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(q)), xv, s[i]);
      }
    }
    w += kDotRows * kBlockCols;
  }
  for (int i = 0; i < kDotRows; ++i) out[i] = sum8(s[i]);
}

__attribute__((target("avx2"))) std::int32_t sum8i(__m256i v) {
  __m128i s = _mm_add_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4e));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0xb1));
  return _mm_cvtsi128_si32(s);
}

__attribute__((target("avx2"))) void dotInt16Avx2(int blocks, const std::int8_t* group,
                                                  const std::int16_t* x, std::int32_t* out) {
  __m256i s[kDotRows];
  for (auto& v : s) v = _mm256_setzero_si256();
  const std::int8_t* w = group;
  for (int b = 0; b < blocks; ++b, x += kBlockCols, w += kDotRows * kBlockCols) {
    for (int j = 0; j < kBlockCols; j += 16) {
      const __m256i xv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + j));
      for (int i = 0; i < kDotRows; ++i) {
        const __m128i q = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + i * kBlockCols + j));
        s[i] = _mm256_add_epi32(s[i], _mm256_madd_epi16(_mm256_cvtepi8_epi16(q), xv));
      }
    }
  }
  for (int i = 0; i < kDotRows; ++i) out[i] = sum8i(s[i]);
}

// ---- AVX-512 -----------------------------------------------------------------------------------

// 8 x 32: sixteen zmm accumulators keep both FMA pipes busy through their latency, and the
// 32- and 64-channel layers split into whole tiles (measured 20 % faster than 6 x 32).
constexpr int kTileRowsAvx512 = 8;

__attribute__((target("avx512f"))) void tileAvx512(int k, const float* a, const float* b, int ldb,
                                                   float* out) {
  __m512 c[kTileRowsAvx512][2];
  for (auto& row : c) row[0] = row[1] = _mm512_setzero_ps();
  for (int p = 0; p < k; ++p) {
    const float* bp = b + static_cast<std::ptrdiff_t>(p) * ldb;
    const __m512 b0 = _mm512_loadu_ps(bp);
    const __m512 b1 = _mm512_loadu_ps(bp + 16);
    const float* ap = a + p * kTileRowsAvx512;
    for (int r = 0; r < kTileRowsAvx512; ++r) {
      const __m512 ar = _mm512_set1_ps(ap[r]);
      c[r][0] = _mm512_fmadd_ps(ar, b0, c[r][0]);
      c[r][1] = _mm512_fmadd_ps(ar, b1, c[r][1]);
    }
  }
  for (int r = 0; r < kTileRowsAvx512; ++r) {
    _mm512_storeu_ps(out + r * 32, c[r][0]);
    _mm512_storeu_ps(out + r * 32 + 16, c[r][1]);
  }
}

__attribute__((target("avx512f"))) void dotAvx512(int cols, const float* const* w, const float* x,
                                                  float* out) {
  __m512 s[kDotRows];
  for (auto& v : s) v = _mm512_setzero_ps();
  int c = 0;
  for (; c + 16 <= cols; c += 16) {
    const __m512 xv = _mm512_loadu_ps(x + c);
    for (int i = 0; i < kDotRows; ++i) s[i] = _mm512_fmadd_ps(_mm512_loadu_ps(w[i] + c), xv, s[i]);
  }
  for (int i = 0; i < kDotRows; ++i) {
    float t = _mm512_reduce_add_ps(s[i]);
    for (int j = c; j < cols; ++j) t += w[i][j] * x[j];
    out[i] = t;
  }
}

__attribute__((target("avx512f"))) void dotInt8Avx512(int blocks, const std::int8_t* group,
                                                      const float* x, float* out) {
  __m512 s[kDotRows];
  for (auto& v : s) v = _mm512_setzero_ps();
  const std::int8_t* w = group;
  for (int b = 0; b < blocks; ++b, x += kBlockCols) {
    for (int j = 0; j < kBlockCols; j += 16) {
      const __m512 xv = _mm512_loadu_ps(x + j);
      for (int i = 0; i < kDotRows; ++i) {
        const __m128i q = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + i * kBlockCols + j));
        s[i] = _mm512_fmadd_ps(_mm512_cvtepi32_ps(_mm512_cvtepi8_epi32(q)), xv, s[i]);
      }
    }
    w += kDotRows * kBlockCols;
  }
  for (int i = 0; i < kDotRows; ++i) out[i] = _mm512_reduce_add_ps(s[i]);
}

__attribute__((target("avx512f,avx512bw"))) void dotInt16Avx512(int blocks,
                                                                const std::int8_t* group,
                                                                const std::int16_t* x,
                                                                std::int32_t* out) {
  __m512i s[kDotRows];
  for (auto& v : s) v = _mm512_setzero_si512();
  const std::int8_t* w = group;
  for (int b = 0; b < blocks; ++b, x += kBlockCols, w += kDotRows * kBlockCols) {
    const __m512i x0 = _mm512_loadu_si512(x);
    const __m512i x1 = _mm512_loadu_si512(x + 32);
    for (int i = 0; i < kDotRows; ++i) {
      const std::int8_t* wi = w + i * kBlockCols;
      const __m512i w0 =
          _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(wi)));
      const __m512i w1 =
          _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(wi + 32)));
      s[i] = _mm512_add_epi32(
          s[i], _mm512_add_epi32(_mm512_madd_epi16(w0, x0), _mm512_madd_epi16(w1, x1)));
    }
  }
  for (int i = 0; i < kDotRows; ++i) out[i] = _mm512_reduce_add_epi32(s[i]);
}

bool cpuHasAvx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
}

bool cpuHasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

const Kernels kAvx512{"avx512",      kTileRowsAvx512, 32, tileAvx512, dotAvx512,
                      dotInt8Avx512, dotInt16Avx512};
const Kernels kAvx2{"avx2", kTileRows, 16, tileAvx2, dotAvx2, dotInt8Avx2, dotInt16Avx2};

}  // namespace

const Kernels& genericKernels() {
  static const Kernels generic{"generic",      kTileRows,      16, tileGeneric, dotGeneric,
                               dotInt8Generic, dotInt16Generic};
  return generic;
}

const Kernels& kernels() {
  static const Kernels& chosen = cpuHasAvx512() ? kAvx512 : cpuHasAvx2() ? kAvx2 : genericKernels();
  return chosen;
}

std::vector<const Kernels*> runnableKernels() {
  std::vector<const Kernels*> sets = {&genericKernels()};
  if (cpuHasAvx2()) sets.push_back(&kAvx2);
  if (cpuHasAvx512()) sets.push_back(&kAvx512);
  return sets;
}

}  // namespace lidar_active_slam::nn::x86

#pragma GCC diagnostic pop
