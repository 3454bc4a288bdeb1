#include <doctest/doctest.h>
#include <stdint.h>

#include "encoderless/core/ring_buffer.h"

using namespace encoderless;

TEST_CASE("ring buffer is FIFO and overwrites the oldest when full") {
  RingBuffer<int, 4> rb;
  CHECK(rb.empty());
  CHECK(RingBuffer<int, 4>::capacity() == 4);
  for (int i = 1; i <= 4; ++i) CHECK(rb.push(i));
  CHECK(rb.full());
  CHECK(rb.oldest() == 1);
  CHECK(rb.newest() == 4);
  CHECK_FALSE(rb.push(5));  // drops 1
  CHECK_FALSE(rb.push(6));  // drops 2
  CHECK(rb.size() == 4);
  const int expect[] = {3, 4, 5, 6};
  for (uint8_t i = 0; i < 4; ++i) CHECK(rb[i] == expect[i]);
  int v = 0;
  for (int e : expect) {
    CHECK(rb.pop(v));
    CHECK(v == e);
  }
  CHECK(rb.empty());
  CHECK_FALSE(rb.pop(v));
  CHECK(v == 6);  // untouched on failure
}

TEST_CASE("ring buffer keeps order through many wraps of its head") {
  RingBuffer<uint16_t, 5> rb;
  uint16_t next = 0, expectPop = 0;
  for (int round = 0; round < 300; ++round) {
    // push 3, pop 2: the buffer fills, then keeps the newest 5
    for (int k = 0; k < 3; ++k) rb.push(next++);
    if (rb.full() && next > 5) expectPop = uint16_t(next - 5);
    for (int k = 0; k < 2; ++k) {
      uint16_t v;
      REQUIRE(rb.pop(v));
      CHECK(v == expectPop);
      ++expectPop;
    }
    for (uint8_t i = 1; i < rb.size(); ++i) CHECK(rb[i] == uint16_t(rb[uint8_t(i - 1)] + 1));
    CHECK(rb.newest() == uint16_t(next - 1));
  }
}

TEST_CASE("ring buffer clear and element write access") {
  RingBuffer<float, 3> rb;
  rb.push(1.0f);
  rb.push(2.0f);
  rb[1] = 7.0f;
  CHECK(rb.newest() == 7.0f);
  rb.clear();
  CHECK(rb.size() == 0);
  rb.push(9.0f);
  CHECK(rb.oldest() == 9.0f);
  CHECK(rb.newest() == 9.0f);
}

TEST_CASE("capacity 255 works with uint8_t indices") {
  RingBuffer<uint8_t, 255> rb;
  for (int i = 0; i < 600; ++i) rb.push(uint8_t(i));
  CHECK(rb.size() == 255);
  CHECK(rb.oldest() == uint8_t(600 - 255));
  CHECK(rb.newest() == uint8_t(599));
  CHECK(rb[254] == uint8_t(599));
}
