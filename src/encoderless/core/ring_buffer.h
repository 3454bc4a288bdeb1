// Fixed-capacity FIFO; pushing into a full buffer drops the oldest element.
#ifndef ENCODERLESS_CORE_RING_BUFFER_H
#define ENCODERLESS_CORE_RING_BUFFER_H

#include <stdint.h>

namespace encoderless {

template <typename T, uint8_t N>
class RingBuffer {
  static_assert(N > 0, "RingBuffer needs a capacity");

 public:
  static constexpr uint8_t capacity() { return N; }
  uint8_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == N; }
  void clear() {
    head_ = 0;
    count_ = 0;
  }

  /// Append; when full the oldest element is overwritten. Returns false if one was dropped.
  bool push(const T& v) {
    data_[slot(count_)] = v;
    if (count_ < N) {
      ++count_;
      return true;
    }
    head_ = slot(1);
    return false;
  }

  /// Remove the oldest element into out; false when empty.
  bool pop(T& out) {
    if (count_ == 0) return false;
    out = data_[head_];
    head_ = slot(1);
    --count_;
    return true;
  }

  /// i = 0 is the oldest element; i must be < size().
  const T& operator[](uint8_t i) const { return data_[slot(i)]; }
  T& operator[](uint8_t i) { return data_[slot(i)]; }
  const T& oldest() const { return (*this)[0]; }
  const T& newest() const { return (*this)[uint8_t(count_ - 1)]; }

 private:
  // (head_ + i) % N without a division call on AVR (a % N is one unless N is a power of two):
  // one subtraction for i <= N, more only for a caller's out-of-range index (e.g. newest() of an
  // empty buffer), which then still lands inside the array, as % did.
  __attribute__((always_inline)) uint8_t slot(uint8_t i) const {
    uint16_t j = uint16_t(head_ + i);
    if ((N & (N - 1)) == 0) return uint8_t(j & (N - 1));
    while (j >= N) j = uint16_t(j - N);
    return uint8_t(j);
  }

  T data_[N] = {};
  uint8_t head_ = 0;
  uint8_t count_ = 0;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_RING_BUFFER_H
