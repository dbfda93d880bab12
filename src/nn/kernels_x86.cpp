#include "kernels_x86.hpp"

#include <algorithm>
#include <cmath>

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

template <int Cols>
void tileGenericOf(int k, const float* a, const float* b, int ldb, float* out) {
  float acc[kTileRows][Cols] = {};
  for (int p = 0; p < k; ++p) {
    const float* bp = b + static_cast<std::ptrdiff_t>(p) * ldb;
    for (int r = 0; r < kTileRows; ++r) {
      const float ar = a[p * kTileRows + r];
      for (int j = 0; j < Cols; ++j) acc[r][j] += ar * bp[j];
    }
  }
  for (int r = 0; r < kTileRows; ++r) {
    for (int j = 0; j < Cols; ++j) out[r * Cols + j] = acc[r][j];
  }
}

void tileGeneric(int k, const float* a, const float* b, int ldb, float* out) {
  tileGenericOf<16>(k, a, b, ldb, out);
}

void tileGenericHalf(int k, const float* a, const float* b, int ldb, float* out) {
  tileGenericOf<8>(k, a, b, ldb, out);
}

void gatherTileGeneric(int k, const float* a, const float* const* rows, const GatherRuns& runs,
                       const float* bias, int out_rows, float* out, std::size_t ldo) {
  constexpr int kHalf = 8;
  float acc[kTileRows][2 * kHalf] = {};
  for (int p = 0; p < k; ++p) {
    for (int h = 0; h < 2; ++h) {
      const float* bp = rows[p] + runs.offset[h];
      float b[kHalf];
      for (int j = 0; j < kHalf; ++j) b[j] = j < runs.count[h] ? bp[j] : 0.0F;
      for (int r = 0; r < kTileRows; ++r) {
        const float ar = a[p * kTileRows + r];
        for (int j = 0; j < kHalf; ++j) acc[r][h * kHalf + j] += ar * b[j];
      }
    }
  }
  for (int r = 0; r < out_rows; ++r) {
    for (int h = 0; h < 2; ++h) {
      float* dst = out + r * ldo + runs.pixel[h];
      for (int j = 0; j < runs.count[h]; ++j) dst[j] = acc[r][h * kHalf + j] + bias[r];
    }
  }
}

void scatterAddTileGeneric(int k, const float* a, const float* const* rows, const GatherRuns& runs,
                           int out_rows, float* const* dst) {
  constexpr int kHalf = 8;
  float acc[kTileRows][2 * kHalf] = {};
  for (int p = 0; p < k; ++p) {
    for (int h = 0; h < 2; ++h) {
      const float* bp = rows[p] + runs.offset[h];
      float b[kHalf];
      for (int j = 0; j < kHalf; ++j) b[j] = j < runs.count[h] ? bp[j] : 0.0F;
      for (int r = 0; r < kTileRows; ++r) {
        const float ar = a[p * kTileRows + r];
        for (int j = 0; j < kHalf; ++j) acc[r][h * kHalf + j] += ar * b[j];
      }
    }
  }
  for (int r = 0; r < out_rows; ++r) {
    for (int h = 0; h < 2; ++h) {
      float* d = dst[r] + runs.pixel[h];
      for (int j = 0; j < runs.count[h]; ++j) d[j] += acc[r][h * kHalf + j];
    }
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
                     std::int64_t* out) {
  // int64 throughout: exact at any width and no signed overflow (undefined behaviour).
  for (int i = 0; i < kDotRows; ++i) out[i] = 0;
  for (int b = 0; b < blocks; ++b) {
    for (int i = 0; i < kDotRows; ++i) {
      const std::int8_t* w = group + (static_cast<std::size_t>(b) * kDotRows + i) * kBlockCols;
      std::int64_t s = 0;
      for (int c = 0; c < kBlockCols; ++c) s += w[c] * x[b * kBlockCols + c];
      out[i] += s;
    }
  }
}

void ntTileGeneric(int k, const float* const* a, const float* const* b, float* out) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      float s = 0.0F;
      for (int p = 0; p < k; ++p) s += a[i][p] * b[j][p];
      out[i * 4 + j] = s;
    }
  }
}

void ntRunsTileGeneric(int count, int len, const std::ptrdiff_t* a_off, const std::ptrdiff_t* b_off,
                       const float* const* a, const float* const* b, float* out) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      float s = 0.0F;
      for (int r = 0; r < count; ++r) {
        const float* ar = a[i] + a_off[r];
        const float* br = b[j] + b_off[r];
        for (int t = 0; t < len; ++t) s += ar[t] * br[t];
      }
      out[i * 4 + j] = s;
    }
  }
}

void addRowGeneric(int n, const float* src, float* dst) {
  for (int i = 0; i < n; ++i) dst[i] += src[i];
}

void copyRowGeneric(int n, const float* src, float* dst) {
  for (int i = 0; i < n; ++i) dst[i] = src[i];
}

void copyRowsGeneric(int rows, int n, const float* src, std::size_t src_stride, float* dst,
                     std::size_t dst_stride) {
  for (int r = 0; r < rows; ++r, src += src_stride, dst += dst_stride) {
    for (int i = 0; i < n; ++i) dst[i] = src[i];
  }
}

void splitPhasesGeneric(int stride, int width, const float* src, float* dst, int phase_len) {
  for (int p = 0; p < stride; ++p) {
    float* phase = dst + static_cast<std::size_t>(p) * phase_len;
    int j = 0;
    for (int x = p; x < width; x += stride) phase[j++] = src[x];
  }
}

void adamStepGeneric(std::size_t n, const AdamConstants& k, const float* grad, float* m, float* v,
                     float* w) {
  for (std::size_t i = 0; i < n; ++i) {
    const float g = grad[i] * k.scale;
    m[i] = k.beta1 * m[i] + (1.0F - k.beta1) * g;
    v[i] = k.beta2 * v[i] + (1.0F - k.beta2) * g * g;
    w[i] -=
        k.learning_rate * (m[i] * k.correction1) / (std::sqrt(v[i] * k.correction2) + k.epsilon);
  }
}

double sumSquaresGeneric(std::size_t n, const float* x) {
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += static_cast<double>(x[i]) * x[i];
  return sum;
}

void reluGeneric(std::size_t n, const float* in, float* out) {
  // (x < 0) ? 0 : x keeps NaN, unlike a comparison the other way round.
  for (std::size_t i = 0; i < n; ++i) out[i] = in[i] < 0.0F ? 0.0F : in[i];
}

void reluGradGeneric(std::size_t n, const float* y, const float* dy, float* dx) {
  for (std::size_t i = 0; i < n; ++i) dx[i] = y[i] > 0.0F ? dy[i] : 0.0F;
}

void biasRowGeneric(int n, const float* src, float add, float* dst, bool accumulate) {
  if (accumulate) {
    for (int j = 0; j < n; ++j) dst[j] += src[j] + add;
  } else {
    for (int j = 0; j < n; ++j) dst[j] = src[j] + add;
  }
}

// ---- AVX2 + FMA --------------------------------------------------------------------------------

// 6 x 8: the half tile, one vector per row.
__attribute__((target("avx2,fma"))) void tileAvx2Half(int k, const float* a, const float* b,
                                                      int ldb, float* out) {
  __m256 c[kTileRows];
  for (auto& row : c) row = _mm256_setzero_ps();
  for (int p = 0; p < k; ++p) {
    const __m256 b0 = _mm256_loadu_ps(b + static_cast<std::ptrdiff_t>(p) * ldb);
    const float* ap = a + p * kTileRows;
    for (int r = 0; r < kTileRows; ++r)
      c[r] = _mm256_fmadd_ps(_mm256_broadcast_ss(ap + r), b0, c[r]);
  }
  for (int r = 0; r < kTileRows; ++r) _mm256_storeu_ps(out + r * 8, c[r]);
}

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

// 6 x (8 + 8): tileAvx2 with each half of B a masked load from its own row. Named
// accumulators, not an array: with the row pointer loaded from memory every depth step, GCC 12
// kept an accumulator array on the stack and stored all of it each step (3 x slower).
#define LAS_GATHER_ROWS(X) X(0) X(1) X(2) X(3) X(4) X(5)
__attribute__((target("avx2,fma"))) void gatherTileAvx2(int k, const float* a,
                                                        const float* const* rows,
                                                        const GatherRuns& runs, const float* bias,
                                                        int out_rows, float* out, std::size_t ldo) {
  static_assert(kTileRows == 6, "one accumulator pair per tile row");
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i m0 = _mm256_cmpgt_epi32(_mm256_set1_epi32(runs.count[0]), lane);
  const __m256i m1 = _mm256_cmpgt_epi32(_mm256_set1_epi32(runs.count[1]), lane);
  const std::ptrdiff_t o0 = runs.offset[0];
  const std::ptrdiff_t o1 = runs.offset[1];
#define LAS_ZERO(r) __m256 c##r##0 = _mm256_setzero_ps(), c##r##1 = _mm256_setzero_ps();
  LAS_GATHER_ROWS(LAS_ZERO)
#undef LAS_ZERO
  for (int p = 0; p < k; ++p) {
    const float* row = rows[p];
    const __m256 b0 = _mm256_maskload_ps(row + o0, m0);
    const __m256 b1 = _mm256_maskload_ps(row + o1, m1);
    const float* ap = a + p * kTileRows;
#define LAS_FMA(r)                                   \
  {                                                  \
    const __m256 ar = _mm256_broadcast_ss(ap + (r)); \
    c##r##0 = _mm256_fmadd_ps(ar, b0, c##r##0);      \
    c##r##1 = _mm256_fmadd_ps(ar, b1, c##r##1);      \
  }
    LAS_GATHER_ROWS(LAS_FMA)
#undef LAS_FMA
  }
  float* out0 = out + runs.pixel[0];
  float* out1 = out + runs.pixel[1];
#define LAS_STORE(r)                                                      \
  if ((r) < out_rows) {                                                   \
    const __m256 add = _mm256_broadcast_ss(bias + (r));                   \
    _mm256_maskstore_ps(out0 + (r)*ldo, m0, _mm256_add_ps(c##r##0, add)); \
    _mm256_maskstore_ps(out1 + (r)*ldo, m1, _mm256_add_ps(c##r##1, add)); \
  }
  LAS_GATHER_ROWS(LAS_STORE)
#undef LAS_STORE
}

__attribute__((target("avx2,fma"))) void scatterAddTileAvx2(int k, const float* a,
                                                            const float* const* rows,
                                                            const GatherRuns& runs, int out_rows,
                                                            float* const* dst) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i m0 = _mm256_cmpgt_epi32(_mm256_set1_epi32(runs.count[0]), lane);
  const __m256i m1 = _mm256_cmpgt_epi32(_mm256_set1_epi32(runs.count[1]), lane);
  const std::ptrdiff_t o0 = runs.offset[0];
  const std::ptrdiff_t o1 = runs.offset[1];
#define LAS_ZERO(r) __m256 c##r##0 = _mm256_setzero_ps(), c##r##1 = _mm256_setzero_ps();
  LAS_GATHER_ROWS(LAS_ZERO)
#undef LAS_ZERO
  for (int p = 0; p < k; ++p) {
    const float* row = rows[p];
    const __m256 b0 = _mm256_maskload_ps(row + o0, m0);
    const __m256 b1 = _mm256_maskload_ps(row + o1, m1);
    const float* ap = a + p * kTileRows;
#define LAS_FMA(r)                                   \
  {                                                  \
    const __m256 ar = _mm256_broadcast_ss(ap + (r)); \
    c##r##0 = _mm256_fmadd_ps(ar, b0, c##r##0);      \
    c##r##1 = _mm256_fmadd_ps(ar, b1, c##r##1);      \
  }
    LAS_GATHER_ROWS(LAS_FMA)
#undef LAS_FMA
  }
#define LAS_ADD(r)                                                                   \
  if ((r) < out_rows) {                                                              \
    float* d0 = dst[r] + runs.pixel[0];                                              \
    _mm256_maskstore_ps(d0, m0, _mm256_add_ps(_mm256_maskload_ps(d0, m0), c##r##0)); \
    float* d1 = dst[r] + runs.pixel[1];                                              \
    _mm256_maskstore_ps(d1, m1, _mm256_add_ps(_mm256_maskload_ps(d1, m1), c##r##1)); \
  }
  LAS_GATHER_ROWS(LAS_ADD)
#undef LAS_ADD
}
#undef LAS_GATHER_ROWS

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

__attribute__((target("avx2"))) std::int64_t sum8i(__m256i v) {
  // Widened before adding: eight lanes near 2^31 would overflow an int32 sum.
  const __m256i lo = _mm256_cvtepi32_epi64(_mm256_castsi256_si128(v));
  const __m256i hi = _mm256_cvtepi32_epi64(_mm256_extracti128_si256(v, 1));
  const __m256i s = _mm256_add_epi64(lo, hi);
  const __m128i t = _mm_add_epi64(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
  return _mm_cvtsi128_si64(t) + _mm_extract_epi64(t, 1);
}

__attribute__((target("avx2"))) void dotInt16Avx2(int blocks, const std::int8_t* group,
                                                  const std::int16_t* x, std::int64_t* out) {
  for (int i = 0; i < kDotRows; ++i) out[i] = 0;
  const std::int8_t* w = group;
  for (int b0 = 0; b0 < blocks; b0 += kFlushBlocks) {
    const int b1 = std::min(blocks, b0 + kFlushBlocks);
    __m256i s[kDotRows];
    for (auto& v : s) v = _mm256_setzero_si256();
    for (int b = b0; b < b1; ++b, x += kBlockCols, w += kDotRows * kBlockCols) {
      for (int j = 0; j < kBlockCols; j += 16) {
        const __m256i xv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + j));
        for (int i = 0; i < kDotRows; ++i) {
          const __m128i q =
              _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + i * kBlockCols + j));
          s[i] = _mm256_add_epi32(s[i], _mm256_madd_epi16(_mm256_cvtepi8_epi16(q), xv));
        }
      }
    }
    for (int i = 0; i < kDotRows; ++i) out[i] += sum8i(s[i]);
  }
}

// 4 x 3: twelve accumulators, three B vectors and one A vector fill the 16 ymm registers.
__attribute__((target("avx2,fma"))) void ntTileAvx2(int k, const float* const* a,
                                                    const float* const* b, float* out) {
  __m256 c[4][3];
  for (auto& row : c) row[0] = row[1] = row[2] = _mm256_setzero_ps();
  int p = 0;
  for (; p + 8 <= k; p += 8) {
    const __m256 b0 = _mm256_loadu_ps(b[0] + p);
    const __m256 b1 = _mm256_loadu_ps(b[1] + p);
    const __m256 b2 = _mm256_loadu_ps(b[2] + p);
    for (int i = 0; i < 4; ++i) {
      const __m256 ai = _mm256_loadu_ps(a[i] + p);
      c[i][0] = _mm256_fmadd_ps(ai, b0, c[i][0]);
      c[i][1] = _mm256_fmadd_ps(ai, b1, c[i][1]);
      c[i][2] = _mm256_fmadd_ps(ai, b2, c[i][2]);
    }
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      float s = sum8(c[i][j]);
      for (int q = p; q < k; ++q) s += a[i][q] * b[j][q];
      out[i * 3 + j] = s;
    }
  }
}

// 4 x 3 as ntTileAvx2; a run's tail is a masked load (zeros past len).
__attribute__((target("avx2,fma"))) void ntRunsTileAvx2(int count, int len,
                                                        const std::ptrdiff_t* a_off,
                                                        const std::ptrdiff_t* b_off,
                                                        const float* const* a,
                                                        const float* const* b, float* out) {
  __m256 c[4][3];
  for (auto& row : c) row[0] = row[1] = row[2] = _mm256_setzero_ps();
  const int full = len / 8 * 8;
  const __m256i tail =
      _mm256_cmpgt_epi32(_mm256_set1_epi32(len - full), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  for (int r = 0; r < count; ++r) {
    const float* ar[4] = {a[0] + a_off[r], a[1] + a_off[r], a[2] + a_off[r], a[3] + a_off[r]};
    const float* br[3] = {b[0] + b_off[r], b[1] + b_off[r], b[2] + b_off[r]};
    for (int p = 0; p < full; p += 8) {
      const __m256 b0 = _mm256_loadu_ps(br[0] + p);
      const __m256 b1 = _mm256_loadu_ps(br[1] + p);
      const __m256 b2 = _mm256_loadu_ps(br[2] + p);
      for (int i = 0; i < 4; ++i) {
        const __m256 ai = _mm256_loadu_ps(ar[i] + p);
        c[i][0] = _mm256_fmadd_ps(ai, b0, c[i][0]);
        c[i][1] = _mm256_fmadd_ps(ai, b1, c[i][1]);
        c[i][2] = _mm256_fmadd_ps(ai, b2, c[i][2]);
      }
    }
    if (full < len) {
      const __m256 b0 = _mm256_maskload_ps(br[0] + full, tail);
      const __m256 b1 = _mm256_maskload_ps(br[1] + full, tail);
      const __m256 b2 = _mm256_maskload_ps(br[2] + full, tail);
      for (int i = 0; i < 4; ++i) {
        const __m256 ai = _mm256_maskload_ps(ar[i] + full, tail);
        c[i][0] = _mm256_fmadd_ps(ai, b0, c[i][0]);
        c[i][1] = _mm256_fmadd_ps(ai, b1, c[i][1]);
        c[i][2] = _mm256_fmadd_ps(ai, b2, c[i][2]);
      }
    }
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) out[i * 3 + j] = sum8(c[i][j]);
  }
}

__attribute__((target("avx2,fma"))) void copyRowAvx2(int n, const float* src, float* dst) {
  int i = 0;
  for (; i + 8 <= n; i += 8) _mm256_storeu_ps(dst + i, _mm256_loadu_ps(src + i));
  for (; i < n; ++i) dst[i] = src[i];
}

__attribute__((target("avx2,fma"))) void addRowAvx2(int n, const float* src, float* dst) {
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    _mm256_storeu_ps(dst + i, _mm256_add_ps(_mm256_loadu_ps(dst + i), _mm256_loadu_ps(src + i)));
  }
  for (; i < n; ++i) dst[i] += src[i];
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

// 8 x 16: the half tile (a last column block of at most 16 columns), one vector per row.
__attribute__((target("avx512f"))) void tileAvx512Half(int k, const float* a, const float* b,
                                                       int ldb, float* out) {
  __m512 c[kTileRowsAvx512];
  for (auto& row : c) row = _mm512_setzero_ps();
  for (int p = 0; p < k; ++p) {
    const __m512 b0 = _mm512_loadu_ps(b + static_cast<std::ptrdiff_t>(p) * ldb);
    const float* ap = a + p * kTileRowsAvx512;
    for (int r = 0; r < kTileRowsAvx512; ++r) {
      c[r] = _mm512_fmadd_ps(_mm512_set1_ps(ap[r]), b0, c[r]);
    }
  }
  for (int r = 0; r < kTileRowsAvx512; ++r) _mm512_storeu_ps(out + r * 16, c[r]);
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

__attribute__((target("avx512f,avx512bw"))) std::int64_t sum16i(__m512i v) {
  const __m512i lo = _mm512_cvtepi32_epi64(_mm512_castsi512_si256(v));
  const __m512i hi = _mm512_cvtepi32_epi64(_mm512_extracti64x4_epi64(v, 1));
  return _mm512_reduce_add_epi64(_mm512_add_epi64(lo, hi));
}

__attribute__((target("avx512f,avx512bw"))) void dotInt16Avx512(int blocks,
                                                                const std::int8_t* group,
                                                                const std::int16_t* x,
                                                                std::int64_t* out) {
  for (int i = 0; i < kDotRows; ++i) out[i] = 0;
  const std::int8_t* w = group;
  for (int b0 = 0; b0 < blocks; b0 += kFlushBlocks) {
    const int b1 = std::min(blocks, b0 + kFlushBlocks);
    __m512i s[kDotRows];
    for (auto& v : s) v = _mm512_setzero_si512();
    for (int b = b0; b < b1; ++b, x += kBlockCols, w += kDotRows * kBlockCols) {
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
    for (int i = 0; i < kDotRows; ++i) out[i] += sum16i(s[i]);
  }
}

// Four accumulators to four sums at once (a transpose-add tree), not sixteen reductions: out[i *
// 4 + j] = the lanes of c[i][j] added.
__attribute__((target("avx512f"))) inline void storeSums4x4(const __m512 (&c)[4][4], float* out) {
  for (int i = 0; i < 4; ++i) {
    const __m512 s01 =
        _mm512_add_ps(_mm512_unpacklo_ps(c[i][0], c[i][1]), _mm512_unpackhi_ps(c[i][0], c[i][1]));
    const __m512 s23 =
        _mm512_add_ps(_mm512_unpacklo_ps(c[i][2], c[i][3]), _mm512_unpackhi_ps(c[i][2], c[i][3]));
    const __m512 d =
        _mm512_add_ps(_mm512_shuffle_ps(s01, s23, 0x44), _mm512_shuffle_ps(s01, s23, 0xEE));
    const __m512 e = _mm512_add_ps(d, _mm512_shuffle_f32x4(d, d, 0x4E));
    const __m512 f = _mm512_add_ps(e, _mm512_shuffle_f32x4(e, e, 0xB1));
    _mm_storeu_ps(out + i * 4, _mm512_castps512_ps128(f));
  }
}

// 4 x 4: sixteen accumulators; the tail of k is a masked load, so no scalar loop remains.
__attribute__((target("avx512f"))) void ntTileAvx512(int k, const float* const* a,
                                                     const float* const* b, float* out) {
  __m512 c[4][4];
  for (auto& row : c) row[0] = row[1] = row[2] = row[3] = _mm512_setzero_ps();
  int p = 0;
  for (; p + 16 <= k; p += 16) {
    const __m512 b0 = _mm512_loadu_ps(b[0] + p);
    const __m512 b1 = _mm512_loadu_ps(b[1] + p);
    const __m512 b2 = _mm512_loadu_ps(b[2] + p);
    const __m512 b3 = _mm512_loadu_ps(b[3] + p);
    for (int i = 0; i < 4; ++i) {
      const __m512 ai = _mm512_loadu_ps(a[i] + p);
      c[i][0] = _mm512_fmadd_ps(ai, b0, c[i][0]);
      c[i][1] = _mm512_fmadd_ps(ai, b1, c[i][1]);
      c[i][2] = _mm512_fmadd_ps(ai, b2, c[i][2]);
      c[i][3] = _mm512_fmadd_ps(ai, b3, c[i][3]);
    }
  }
  if (p < k) {  // the tail: masked loads, zeros past k
    const __mmask16 m = static_cast<__mmask16>((1U << (k - p)) - 1);
    const __m512 b0 = _mm512_maskz_loadu_ps(m, b[0] + p);
    const __m512 b1 = _mm512_maskz_loadu_ps(m, b[1] + p);
    const __m512 b2 = _mm512_maskz_loadu_ps(m, b[2] + p);
    const __m512 b3 = _mm512_maskz_loadu_ps(m, b[3] + p);
    for (int i = 0; i < 4; ++i) {
      const __m512 ai = _mm512_maskz_loadu_ps(m, a[i] + p);
      c[i][0] = _mm512_fmadd_ps(ai, b0, c[i][0]);
      c[i][1] = _mm512_fmadd_ps(ai, b1, c[i][1]);
      c[i][2] = _mm512_fmadd_ps(ai, b2, c[i][2]);
      c[i][3] = _mm512_fmadd_ps(ai, b3, c[i][3]);
    }
  }
  storeSums4x4(c, out);
}

// 4 x 4 as ntTileAvx512 over runs at per-run offsets; every load is masked (zeros past len), so
// one loop takes whole steps and the tail. Named accumulators: with an array GCC 12 kept them on
// the stack across the runs (stored and reloaded every run).
__attribute__((target("avx512f"))) void ntRunsTileAvx512(int count, int len,
                                                         const std::ptrdiff_t* a_off,
                                                         const std::ptrdiff_t* b_off,
                                                         const float* const* a,
                                                         const float* const* b, float* out) {
  __m512 c00 = _mm512_setzero_ps(), c01 = c00, c02 = c00, c03 = c00;
  __m512 c10 = c00, c11 = c00, c12 = c00, c13 = c00;
  __m512 c20 = c00, c21 = c00, c22 = c00, c23 = c00;
  __m512 c30 = c00, c31 = c00, c32 = c00, c33 = c00;
  const float* const a0 = a[0];
  const float* const a1 = a[1];
  const float* const a2 = a[2];
  const float* const a3 = a[3];
  const float* const b0 = b[0];
  const float* const b1 = b[1];
  const float* const b2 = b[2];
  const float* const b3 = b[3];
  const __mmask16 tail = static_cast<__mmask16>((1U << (len % 16)) - 1);
  for (int r = 0; r < count; ++r) {
    const std::ptrdiff_t oa = a_off[r];
    const std::ptrdiff_t ob = b_off[r];
    for (int p = 0; p < len; p += 16) {
      const __mmask16 m = len - p >= 16 ? static_cast<__mmask16>(0xffff) : tail;
      const __m512 x0 = _mm512_maskz_loadu_ps(m, a0 + oa + p);
      const __m512 x1 = _mm512_maskz_loadu_ps(m, a1 + oa + p);
      const __m512 x2 = _mm512_maskz_loadu_ps(m, a2 + oa + p);
      const __m512 x3 = _mm512_maskz_loadu_ps(m, a3 + oa + p);
      const __m512 y0 = _mm512_maskz_loadu_ps(m, b0 + ob + p);
      const __m512 y1 = _mm512_maskz_loadu_ps(m, b1 + ob + p);
      const __m512 y2 = _mm512_maskz_loadu_ps(m, b2 + ob + p);
      const __m512 y3 = _mm512_maskz_loadu_ps(m, b3 + ob + p);
      c00 = _mm512_fmadd_ps(x0, y0, c00);
      c01 = _mm512_fmadd_ps(x0, y1, c01);
      c02 = _mm512_fmadd_ps(x0, y2, c02);
      c03 = _mm512_fmadd_ps(x0, y3, c03);
      c10 = _mm512_fmadd_ps(x1, y0, c10);
      c11 = _mm512_fmadd_ps(x1, y1, c11);
      c12 = _mm512_fmadd_ps(x1, y2, c12);
      c13 = _mm512_fmadd_ps(x1, y3, c13);
      c20 = _mm512_fmadd_ps(x2, y0, c20);
      c21 = _mm512_fmadd_ps(x2, y1, c21);
      c22 = _mm512_fmadd_ps(x2, y2, c22);
      c23 = _mm512_fmadd_ps(x2, y3, c23);
      c30 = _mm512_fmadd_ps(x3, y0, c30);
      c31 = _mm512_fmadd_ps(x3, y1, c31);
      c32 = _mm512_fmadd_ps(x3, y2, c32);
      c33 = _mm512_fmadd_ps(x3, y3, c33);
    }
  }
  const __m512 c[4][4] = {
      {c00, c01, c02, c03}, {c10, c11, c12, c13}, {c20, c21, c22, c23}, {c30, c31, c32, c33}};
  storeSums4x4(c, out);
}

__attribute__((target("avx512f"))) void addRowAvx512(int n, const float* src, float* dst) {
  for (int i = 0; i < n; i += 16) {
    const __mmask16 m =
        n - i >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1U << (n - i)) - 1);
    _mm512_mask_storeu_ps(
        dst + i, m,
        _mm512_add_ps(_mm512_maskz_loadu_ps(m, dst + i), _mm512_maskz_loadu_ps(m, src + i)));
  }
}

__attribute__((target("avx512f"))) void copyRowAvx512(int n, const float* src, float* dst) {
  int i = 0;
  for (; i + 16 <= n; i += 16) _mm512_storeu_ps(dst + i, _mm512_loadu_ps(src + i));
  if (i < n) {
    const __mmask16 m = static_cast<__mmask16>((1U << (n - i)) - 1);
    _mm512_mask_storeu_ps(dst + i, m, _mm512_maskz_loadu_ps(m, src + i));
  }
}

__attribute__((target("avx512f"))) void copyRowsAvx512(int rows, int n, const float* src,
                                                       std::size_t src_stride, float* dst,
                                                       std::size_t dst_stride) {
  const int whole = n & ~15;
  const __mmask16 tail = static_cast<__mmask16>((1U << (n - whole)) - 1);
  for (int r = 0; r < rows; ++r, src += src_stride, dst += dst_stride) {
    for (int i = 0; i < whole; i += 16) _mm512_storeu_ps(dst + i, _mm512_loadu_ps(src + i));
    if (tail != 0)
      _mm512_mask_storeu_ps(dst + whole, tail, _mm512_maskz_loadu_ps(tail, src + whole));
  }
}

// Strides 2 and 4 (every strided layer of both cards) with two-source permutes, 16 outputs of
// each phase per step, the tail of the row with masked loads and stores (the late layers' rows
// of 15 to 63 columns are mostly tail); other strides take the portable loop.
__attribute__((target("avx512f"))) __mmask16 firstLanes(int count) {
  return count >= 16 ? static_cast<__mmask16>(0xffff)
                     : static_cast<__mmask16>((1U << std::max(count, 0)) - 1);
}

// 8 x (16 + 16): tileAvx512 with each half of B a masked load from its own row (named
// accumulators, as in gatherTileAvx2).
#define LAS_GATHER_ROWS(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7)
__attribute__((target("avx512f"))) void gatherTileAvx512(int k, const float* a,
                                                         const float* const* rows,
                                                         const GatherRuns& runs, const float* bias,
                                                         int out_rows, float* out,
                                                         std::size_t ldo) {
  const __mmask16 m0 = firstLanes(runs.count[0]);
  const __mmask16 m1 = firstLanes(runs.count[1]);
  const std::ptrdiff_t o0 = runs.offset[0];
  const std::ptrdiff_t o1 = runs.offset[1];
#define LAS_ZERO(r) __m512 c##r##0 = _mm512_setzero_ps(), c##r##1 = _mm512_setzero_ps();
  LAS_GATHER_ROWS(LAS_ZERO)
#undef LAS_ZERO
  for (int p = 0; p < k; ++p) {
    const float* row = rows[p];
    const __m512 b0 = _mm512_maskz_loadu_ps(m0, row + o0);
    const __m512 b1 = _mm512_maskz_loadu_ps(m1, row + o1);
    const float* ap = a + p * kTileRowsAvx512;
#define LAS_FMA(r)                              \
  {                                             \
    const __m512 ar = _mm512_set1_ps(ap[r]);    \
    c##r##0 = _mm512_fmadd_ps(ar, b0, c##r##0); \
    c##r##1 = _mm512_fmadd_ps(ar, b1, c##r##1); \
  }
    LAS_GATHER_ROWS(LAS_FMA)
#undef LAS_FMA
  }
  float* out0 = out + runs.pixel[0];
  float* out1 = out + runs.pixel[1];
#define LAS_STORE(r)                                                        \
  if ((r) < out_rows) {                                                     \
    const __m512 add = _mm512_set1_ps(bias[r]);                             \
    _mm512_mask_storeu_ps(out0 + (r)*ldo, m0, _mm512_add_ps(c##r##0, add)); \
    _mm512_mask_storeu_ps(out1 + (r)*ldo, m1, _mm512_add_ps(c##r##1, add)); \
  }
  LAS_GATHER_ROWS(LAS_STORE)
#undef LAS_STORE
}

__attribute__((target("avx512f"))) void scatterAddTileAvx512(int k, const float* a,
                                                             const float* const* rows,
                                                             const GatherRuns& runs, int out_rows,
                                                             float* const* dst) {
  const __mmask16 m0 = firstLanes(runs.count[0]);
  const __mmask16 m1 = firstLanes(runs.count[1]);
  const std::ptrdiff_t o0 = runs.offset[0];
  const std::ptrdiff_t o1 = runs.offset[1];
#define LAS_ZERO(r) __m512 c##r##0 = _mm512_setzero_ps(), c##r##1 = _mm512_setzero_ps();
  LAS_GATHER_ROWS(LAS_ZERO)
#undef LAS_ZERO
  for (int p = 0; p < k; ++p) {
    const float* row = rows[p];
    const __m512 b0 = _mm512_maskz_loadu_ps(m0, row + o0);
    const __m512 b1 = _mm512_maskz_loadu_ps(m1, row + o1);
    const float* ap = a + p * kTileRowsAvx512;
#define LAS_FMA(r)                              \
  {                                             \
    const __m512 ar = _mm512_set1_ps(ap[r]);    \
    c##r##0 = _mm512_fmadd_ps(ar, b0, c##r##0); \
    c##r##1 = _mm512_fmadd_ps(ar, b1, c##r##1); \
  }
    LAS_GATHER_ROWS(LAS_FMA)
#undef LAS_FMA
  }
#define LAS_ADD(r)                                                                        \
  if ((r) < out_rows) {                                                                   \
    float* d0 = dst[r] + runs.pixel[0];                                                   \
    _mm512_mask_storeu_ps(d0, m0, _mm512_add_ps(_mm512_maskz_loadu_ps(m0, d0), c##r##0)); \
    float* d1 = dst[r] + runs.pixel[1];                                                   \
    _mm512_mask_storeu_ps(d1, m1, _mm512_add_ps(_mm512_maskz_loadu_ps(m1, d1), c##r##1)); \
  }
  LAS_GATHER_ROWS(LAS_ADD)
#undef LAS_ADD
}
#undef LAS_GATHER_ROWS

__attribute__((target("avx512f"))) void splitPhasesAvx512(int stride, int width, const float* src,
                                                          float* dst, int phase_len) {
  if (stride == 2) {
    const __m512i even =
        _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
    const __m512i odd =
        _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
    for (int done = 0; done < width; done += 32) {
      const int left = width - done;
      const __m512 v0 = _mm512_maskz_loadu_ps(firstLanes(left), src + done);
      const __m512 v1 = _mm512_maskz_loadu_ps(firstLanes(left - 16), src + done + 16);
      _mm512_mask_storeu_ps(dst + done / 2, firstLanes((left + 1) / 2),
                            _mm512_permutex2var_ps(v0, even, v1));
      _mm512_mask_storeu_ps(dst + phase_len + done / 2, firstLanes(left / 2),
                            _mm512_permutex2var_ps(v0, odd, v1));
    }
    return;
  }
  if (stride == 4) {
    for (int done = 0; done < width; done += 64) {
      const int left = width - done;
      const __m512 v0 = _mm512_maskz_loadu_ps(firstLanes(left), src + done);
      const __m512 v1 = _mm512_maskz_loadu_ps(firstLanes(left - 16), src + done + 16);
      const __m512 v2 = _mm512_maskz_loadu_ps(firstLanes(left - 32), src + done + 32);
      const __m512 v3 = _mm512_maskz_loadu_ps(firstLanes(left - 48), src + done + 48);
      for (int p = 0; p < 4; ++p) {
        // lanes 0-7: columns p, p + 4, ..., p + 28 of the pair (lanes 8-15 unused)
        const __m512i idx = _mm512_add_epi32(
            _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 0, 4, 8, 12, 16, 20, 24, 28),
            _mm512_set1_epi32(p));
        const __m512 lo = _mm512_permutex2var_ps(v0, idx, v1);
        const __m512 hi = _mm512_permutex2var_ps(v2, idx, v3);
        const int count = left > p ? (left - p + 3) / 4 : 0;  // columns of phase p left
        _mm512_mask_storeu_ps(dst + static_cast<std::size_t>(p) * phase_len + done / 4,
                              firstLanes(count), _mm512_shuffle_f32x4(lo, hi, 0x44));
      }
    }
    return;
  }
  splitPhasesGeneric(stride, width, src, dst, phase_len);
}

// Adam over 16 values per step, the same operations in the same order as the portable loop
// (only the multiply-adds may fuse), the tail masked.
__attribute__((target("avx512f"))) void adamStepAvx512(std::size_t n, const AdamConstants& k,
                                                       const float* grad, float* m, float* v,
                                                       float* w) {
  const __m512 scale = _mm512_set1_ps(k.scale);
  const __m512 b1 = _mm512_set1_ps(k.beta1);
  const __m512 b2 = _mm512_set1_ps(k.beta2);
  const __m512 one_b1 = _mm512_set1_ps(1.0F - k.beta1);
  const __m512 one_b2 = _mm512_set1_ps(1.0F - k.beta2);
  const __m512 lr = _mm512_set1_ps(k.learning_rate);
  const __m512 c1 = _mm512_set1_ps(k.correction1);
  const __m512 c2 = _mm512_set1_ps(k.correction2);
  const __m512 eps = _mm512_set1_ps(k.epsilon);
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 mask =
        n - i >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1U << (n - i)) - 1);
    const __m512 g = _mm512_mul_ps(_mm512_maskz_loadu_ps(mask, grad + i), scale);
    const __m512 mi = _mm512_add_ps(_mm512_mul_ps(b1, _mm512_maskz_loadu_ps(mask, m + i)),
                                    _mm512_mul_ps(one_b1, g));
    const __m512 vi = _mm512_add_ps(_mm512_mul_ps(b2, _mm512_maskz_loadu_ps(mask, v + i)),
                                    _mm512_mul_ps(_mm512_mul_ps(one_b2, g), g));
    const __m512 step = _mm512_div_ps(_mm512_mul_ps(lr, _mm512_mul_ps(mi, c1)),
                                      _mm512_add_ps(_mm512_sqrt_ps(_mm512_mul_ps(vi, c2)), eps));
    _mm512_mask_storeu_ps(m + i, mask, mi);
    _mm512_mask_storeu_ps(v + i, mask, vi);
    _mm512_mask_storeu_ps(w + i, mask, _mm512_sub_ps(_mm512_maskz_loadu_ps(mask, w + i), step));
  }
}

__attribute__((target("avx512f"))) double sumSquaresAvx512(std::size_t n, const float* x) {
  __m512d s0 = _mm512_setzero_pd();
  __m512d s1 = _mm512_setzero_pd();
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 mask =
        n - i >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1U << (n - i)) - 1);
    const __m512 v = _mm512_maskz_loadu_ps(mask, x + i);
    const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(v));
    const __m512d hi =
        _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1)));
    s0 = _mm512_fmadd_pd(lo, lo, s0);
    s1 = _mm512_fmadd_pd(hi, hi, s1);
  }
  return _mm512_reduce_add_pd(_mm512_add_pd(s0, s1));
}

__attribute__((target("avx512f"))) __mmask16 tailMask(std::size_t left) {
  return left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1U << left) - 1);
}

// max(0, x) returns its second operand when either is NaN, and -0 for -0: the bits of x < 0 ? 0 :
// x.
__attribute__((target("avx512f"))) void reluAvx512(std::size_t n, const float* in, float* out) {
  const __m512 zero = _mm512_setzero_ps();
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16)
    _mm512_storeu_ps(out + i, _mm512_max_ps(zero, _mm512_loadu_ps(in + i)));
  if (i < n) {
    const __mmask16 m = tailMask(n - i);
    _mm512_mask_storeu_ps(out + i, m, _mm512_max_ps(zero, _mm512_maskz_loadu_ps(m, in + i)));
  }
}

__attribute__((target("avx512f"))) void reluGradAvx512(std::size_t n, const float* y,
                                                       const float* dy, float* dx) {
  const __m512 zero = _mm512_setzero_ps();
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 m = tailMask(n - i);
    // ordered greater-than: NaN compares false, as in the portable loop
    const __mmask16 pass =
        _mm512_mask_cmp_ps_mask(m, _mm512_maskz_loadu_ps(m, y + i), zero, _CMP_GT_OQ);
    _mm512_mask_storeu_ps(dx + i, m, _mm512_maskz_loadu_ps(pass, dy + i));
  }
}

__attribute__((target("avx512f"))) void biasRowAvx512(int n, const float* src, float add,
                                                      float* dst, bool accumulate) {
  const __m512 a = _mm512_set1_ps(add);
  for (int j = 0; j < n; j += 16) {
    const __mmask16 m = tailMask(static_cast<std::size_t>(n - j));
    __m512 v = _mm512_add_ps(_mm512_maskz_loadu_ps(m, src + j), a);
    if (accumulate) v = _mm512_add_ps(_mm512_maskz_loadu_ps(m, dst + j), v);
    _mm512_mask_storeu_ps(dst + j, m, v);
  }
}

bool cpuHasAvx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
}

bool cpuHasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

const Kernels kAvx512{"avx512",
                      kTileRowsAvx512,
                      32,
                      tileAvx512,
                      tileAvx512Half,
                      dotAvx512,
                      dotInt8Avx512,
                      dotInt16Avx512,
                      4,
                      4,
                      ntTileAvx512,
                      addRowAvx512,
                      copyRowAvx512,
                      splitPhasesAvx512,
                      copyRowsAvx512,
                      adamStepAvx512,
                      sumSquaresAvx512,
                      reluAvx512,
                      reluGradAvx512,
                      biasRowAvx512,
                      gatherTileAvx512,
                      ntRunsTileAvx512,
                      scatterAddTileAvx512};
const Kernels kAvx2{"avx2",
                    kTileRows,
                    16,
                    tileAvx2,
                    tileAvx2Half,
                    dotAvx2,
                    dotInt8Avx2,
                    dotInt16Avx2,
                    4,
                    3,
                    ntTileAvx2,
                    addRowAvx2,
                    copyRowAvx2,
                    splitPhasesGeneric,
                    copyRowsGeneric,
                    adamStepGeneric,
                    sumSquaresGeneric,
                    reluGeneric,
                    reluGradGeneric,
                    biasRowGeneric,
                    gatherTileAvx2,
                    ntRunsTileAvx2,
                    scatterAddTileAvx2};

}  // namespace

const Kernels& genericKernels() {
  static const Kernels generic{"generic",
                               kTileRows,
                               16,
                               tileGeneric,
                               tileGenericHalf,
                               dotGeneric,
                               dotInt8Generic,
                               dotInt16Generic,
                               4,
                               4,
                               ntTileGeneric,
                               addRowGeneric,
                               copyRowGeneric,
                               splitPhasesGeneric,
                               copyRowsGeneric,
                               adamStepGeneric,
                               sumSquaresGeneric,
                               reluGeneric,
                               reluGradGeneric,
                               biasRowGeneric,
                               gatherTileGeneric,
                               ntRunsTileGeneric,
                               scatterAddTileGeneric};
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
