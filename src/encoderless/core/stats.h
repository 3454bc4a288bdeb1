// Running mean/variance (Welford, numerically stable in float) and median of a small array.
#ifndef ENCODERLESS_CORE_STATS_H
#define ENCODERLESS_CORE_STATS_H

#include <math.h>
#include <stdint.h>

namespace encoderless {

class RunningStats {
 public:
  void reset() {
    n_ = 0;
    mean_ = 0.0f;
    m2_ = 0.0f;
  }
  void add(float x) {
    ++n_;
    const float d = x - mean_;
    mean_ += d / float(n_);
    m2_ += d * (x - mean_);
  }
  uint32_t count() const { return n_; }
  float mean() const { return mean_; }
  /// Sample variance (n - 1 in the denominator); 0 with fewer than two samples.
  float variance() const { return n_ > 1 ? m2_ / float(n_ - 1) : 0.0f; }
  /// Square root of variance(), same unit as the samples.
  float stddev() const { return sqrtf(variance()); }

 private:
  uint32_t n_ = 0;
  float mean_ = 0.0f;
  float m2_ = 0.0f;
};

/// Median of v[0..n-1]. Sorts v in place (insertion sort: n is small). For even n, the mean of
/// the two middle values (rounded toward the lower one for integers). T(0) when n == 0.
template <typename T>
inline T medianInPlace(T* v, uint8_t n) {
  if (n == 0) return T(0);
  for (uint8_t i = 1; i < n; ++i) {
    T x = v[i];
    uint8_t j = i;
    while (j > 0 && x < v[j - 1]) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = x;
  }
  if (n & 1u) return v[n / 2];
  // lo + (hi - lo) / 2: no overflow for uint16_t ADC counts on AVR, where the sum would wrap.
  const T lo = v[n / 2 - 1], hi = v[n / 2];
  return T(lo + (hi - lo) / 2);
}

/// Median of a copy of v[0..n-1], n <= N (larger n is cut to N); v is untouched.
template <uint8_t N, typename T>
inline T medianOf(const T* v, uint8_t n) {
  T tmp[N];
  if (n > N) n = N;
  for (uint8_t i = 0; i < n; ++i) tmp[i] = v[i];
  return medianInPlace(tmp, n);
}

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_STATS_H
