#include "lidar_active_slam/policy/observation_stack.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lidar_active_slam::policy {

namespace {

/// A normalised map value at least this high is an occupied cell ("any_occupied" pooling).
constexpr float kOccupiedLevel = 0.75F;

/// How a value is normalised: x / divide_by clamped to [clamp_min, clamp_max] in double, then to
/// float; NaN and inf -> non_finite. A power-of-two divisor is a multiplication by its exact
/// inverse (the same real quotient, so the same result); with divide_by 1 and float bounds the
/// double arithmetic gives exactly the float one (the result is x or a bound), so it runs in float.
struct Normaliser {
  enum class Kind { kFloat, kMultiply, kDivide };
  Kind kind = Kind::kDivide;
  double scale = 1.0;  // the inverse (kMultiply) or the divisor (kDivide)
  double lo = 0.0;
  double hi = 1.0;
  float non_finite = 0.0F;

  explicit Normaliser(const nn::InputNormalisation& n)
      : scale(n.divide_by),
        lo(n.clamp_min),
        hi(n.clamp_max),
        non_finite(static_cast<float>(n.non_finite)) {
    int exponent = 0;
    const bool float_bounds = static_cast<double>(static_cast<float>(lo)) == lo &&
                              static_cast<double>(static_cast<float>(hi)) == hi;
    if (n.divide_by == 1.0 && float_bounds) {
      kind = Kind::kFloat;
    } else if (std::fabs(std::frexp(n.divide_by, &exponent)) == 0.5) {
      kind = Kind::kMultiply;
      scale = 1.0 / n.divide_by;
    }
  }

  float operator()(float x) const {
    if (!std::isfinite(x)) return non_finite;
    const double scaled =
        kind == Kind::kDivide ? static_cast<double>(x) / scale : static_cast<double>(x) * scale;
    return static_cast<float>(std::clamp(scaled, lo, hi));
  }
};

#if defined(__SSE2__)
/// Four values at once, the scalar Normaliser's operations lane by lane (SSE2 is x86-64's
/// baseline). max(lo, v) and min(hi, v) return v on ties, as std::clamp does (-0 stays -0).
class Normaliser4 {
 public:
  explicit Normaliser4(const Normaliser& n)
      : kind_(n.kind),
        scale_(_mm_set1_pd(n.scale)),
        lo_(_mm_set1_pd(n.lo)),
        hi_(_mm_set1_pd(n.hi)),
        lo_f_(_mm_set1_ps(static_cast<float>(n.lo))),
        hi_f_(_mm_set1_ps(static_cast<float>(n.hi))),
        non_finite_(_mm_set1_ps(n.non_finite)) {}

  __m128 operator()(__m128 x) const {
    // |x| < inf is false for NaN and +-inf.
    const __m128 finite = _mm_cmplt_ps(_mm_and_ps(x, abs_mask_), infinity_);
    __m128 value;
    if (kind_ == Normaliser::Kind::kFloat) {
      value = _mm_min_ps(hi_f_, _mm_max_ps(lo_f_, x));
    } else {
      value = _mm_movelh_ps(_mm_cvtpd_ps(clamp(scaled(_mm_cvtps_pd(x)))),
                            _mm_cvtpd_ps(clamp(scaled(_mm_cvtps_pd(_mm_movehl_ps(x, x))))));
    }
    return _mm_or_ps(_mm_and_ps(finite, value), _mm_andnot_ps(finite, non_finite_));
  }

 private:
  __m128d scaled(__m128d x) const {
    return kind_ == Normaliser::Kind::kDivide ? _mm_div_pd(x, scale_) : _mm_mul_pd(x, scale_);
  }
  __m128d clamp(__m128d x) const { return _mm_min_pd(hi_, _mm_max_pd(lo_, x)); }

  Normaliser::Kind kind_;
  __m128d scale_, lo_, hi_;
  __m128 lo_f_, hi_f_, non_finite_;
  __m128 abs_mask_ = _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF));
  __m128 infinity_ = _mm_set1_ps(std::numeric_limits<float>::infinity());
};
#endif

/// Adds one input row to the running block sums and maxima of an output row: every block's sum
/// runs over its rows, and within a row over its columns, as in the plain per-block loop
/// (pushReference in the test), the same additions in the same order, with the blocks of a row
/// side by side. With SSE2 four blocks at once for factors 1, 2 and 4 (the 4 x 4 blocks of a row
/// transposed so that lane b holds block b's j-th value).
void poolRow(const Normaliser& normalise, const float* in, int factor, int blocks, float* sums,
             float* tops) {
  int c = 0;
#if defined(__SSE2__)
  const Normaliser4 normalise4(normalise);
  // tops = max(value, tops): tops unless value > tops, as std::max(tops, value).
  if (factor == 4) {
    for (; c + 4 <= blocks; c += 4) {
      const float* v = in + static_cast<std::ptrdiff_t>(c) * 4;
      __m128 t0 = normalise4(_mm_loadu_ps(v));
      __m128 t1 = normalise4(_mm_loadu_ps(v + 4));
      __m128 t2 = normalise4(_mm_loadu_ps(v + 8));
      __m128 t3 = normalise4(_mm_loadu_ps(v + 12));
      _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
      __m128 sum = _mm_loadu_ps(sums + c);
      __m128 top = _mm_loadu_ps(tops + c);
      sum = _mm_add_ps(sum, t0);
      top = _mm_max_ps(t0, top);
      sum = _mm_add_ps(sum, t1);
      top = _mm_max_ps(t1, top);
      sum = _mm_add_ps(sum, t2);
      top = _mm_max_ps(t2, top);
      sum = _mm_add_ps(sum, t3);
      top = _mm_max_ps(t3, top);
      _mm_storeu_ps(sums + c, sum);
      _mm_storeu_ps(tops + c, top);
    }
  } else if (factor == 2) {
    for (; c + 4 <= blocks; c += 4) {
      const float* v = in + static_cast<std::ptrdiff_t>(c) * 2;
      const __m128 a = normalise4(_mm_loadu_ps(v));
      const __m128 b = normalise4(_mm_loadu_ps(v + 4));
      const __m128 first = _mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0));
      const __m128 second = _mm_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1));
      const __m128 sum = _mm_add_ps(_mm_add_ps(_mm_loadu_ps(sums + c), first), second);
      const __m128 top = _mm_max_ps(second, _mm_max_ps(first, _mm_loadu_ps(tops + c)));
      _mm_storeu_ps(sums + c, sum);
      _mm_storeu_ps(tops + c, top);
    }
  } else if (factor == 1) {
    for (; c + 4 <= blocks; c += 4) {
      const __m128 value = normalise4(_mm_loadu_ps(in + c));
      _mm_storeu_ps(sums + c, _mm_add_ps(_mm_loadu_ps(sums + c), value));
      _mm_storeu_ps(tops + c, _mm_max_ps(value, _mm_loadu_ps(tops + c)));
    }
  }
#endif
  for (; c < blocks; ++c) {
    float sum = sums[c];
    float top = tops[c];
    const float* v = in + static_cast<std::ptrdiff_t>(c) * factor;
    for (int j = 0; j < factor; ++j) {
      const float value = normalise(v[j]);
      sum += value;
      top = std::max(top, value);
    }
    sums[c] = sum;
    tops[c] = top;
  }
}

/// The output row: a block's mean, or with any_occupied its maximum where that is occupied.
void finishRow(const float* sums, const float* tops, int blocks, float inv_area, bool any_occupied,
               float* out) {
  int c = 0;
#if defined(__SSE2__)
  const __m128 inv = _mm_set1_ps(inv_area);
  const __m128 level = _mm_set1_ps(kOccupiedLevel);
  for (; c + 4 <= blocks; c += 4) {
    const __m128 mean = _mm_mul_ps(_mm_loadu_ps(sums + c), inv);
    if (any_occupied) {
      const __m128 top = _mm_loadu_ps(tops + c);
      const __m128 occupied = _mm_cmpge_ps(top, level);
      _mm_storeu_ps(out + c, _mm_or_ps(_mm_and_ps(occupied, top), _mm_andnot_ps(occupied, mean)));
    } else {
      _mm_storeu_ps(out + c, mean);
    }
  }
#endif
  for (; c < blocks; ++c) {
    out[c] = any_occupied && tops[c] >= kOccupiedLevel ? tops[c] : sums[c] * inv_area;
  }
}

}  // namespace

FrameStack::FrameStack(const nn::InputSpec& spec, std::string name)
    : spec_(spec),
      name_(std::move(name)),
      slots_(static_cast<std::size_t>(std::max(spec.channels, 1))) {}

void FrameStack::push(const Frame& frame) {
  const int h = spec_.height;
  const int w = spec_.width;
  // The size string is built only on the error paths: a good frame allocates nothing.
  const auto size = [&frame] {
    return std::to_string(frame.height) + " x " + std::to_string(frame.width);
  };
  if (frame.height <= 0 || frame.width <= 0 ||
      frame.values.size() != static_cast<std::size_t>(frame.height) * frame.width) {
    throw std::invalid_argument(name_ + " of " + size() + " holds " +
                                std::to_string(frame.values.size()) + " values");
  }
  if (frame.height % h != 0 || frame.width % w != 0 || frame.height / h != frame.width / w) {
    throw std::invalid_argument(name_ + " is " + size() + " but the model card wants " +
                                std::to_string(h) + " x " + std::to_string(w) +
                                " (or a whole multiple of it)");
  }
  const int factor = frame.height / h;
  const int channels = static_cast<int>(slots_.size());
  const int slot = count_ == 0 ? 0 : (newest_ + 1) % channels;
  std::vector<float>& out = slots_[static_cast<std::size_t>(slot)];
  out.resize(static_cast<std::size_t>(h) * w);
  sums_.resize(static_cast<std::size_t>(w));
  tops_.resize(static_cast<std::size_t>(w));
  const float inv_area = 1.0F / static_cast<float>(factor * factor);
  const bool any_occupied = spec_.pooling == "any_occupied";
  const Normaliser normalise(spec_.normalisation);
  for (int r = 0; r < h; ++r) {
    std::fill(sums_.begin(), sums_.end(), 0.0F);
    std::fill(tops_.begin(), tops_.end(), -std::numeric_limits<float>::infinity());
    for (int i = 0; i < factor; ++i) {
      poolRow(normalise,
              frame.values.data() + static_cast<std::size_t>(r * factor + i) * frame.width, factor,
              w, sums_.data(), tops_.data());
    }
    finishRow(sums_.data(), tops_.data(), w, inv_area, any_occupied,
              out.data() + static_cast<std::size_t>(r) * w);
  }
  newest_ = slot;
  count_ = std::min(count_ + 1, channels);
}

const nn::Tensor& FrameStack::tensor() {
  if (count_ == 0) throw std::logic_error(name_ + " stack is empty");
  const std::vector<int>& shape = tensor_.shape();
  if (shape.size() != 3 || shape[0] != spec_.channels || shape[1] != spec_.height ||
      shape[2] != spec_.width) {
    tensor_.reshape({spec_.channels, spec_.height, spec_.width});  // once: a shape allocates
  }
  const std::size_t plane = static_cast<std::size_t>(spec_.height) * spec_.width;
  const int channels = static_cast<int>(slots_.size());
  for (int c = 0; c < spec_.channels; ++c) {
    // Channel c holds the c-th newest frame; the oldest one fills in until the stack is full.
    const int age = std::min(c, count_ - 1);
    const std::vector<float>& frame =
        slots_[static_cast<std::size_t>((newest_ - age + channels) % channels)];
    std::memcpy(tensor_.data() + c * plane, frame.data(), plane * sizeof(float));
  }
  return tensor_;
}

}  // namespace lidar_active_slam::policy
