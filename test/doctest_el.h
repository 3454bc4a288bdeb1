// Include this instead of <doctest/doctest.h> in tests. Status has its own toString() (found by
// ADL, returning a C string), which clashes with doctest's unqualified toString(); this makes
// doctest use its own and prints a failed Status check by name ("bus timeout", not 11).
#ifndef ENCODERLESS_TEST_DOCTEST_EL_H
#define ENCODERLESS_TEST_DOCTEST_EL_H

#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>

#include "encoderless/core/status.h"

namespace doctest {
template <>
struct StringMaker<encoderless::Status> {
  static String convert(encoderless::Status s) { return encoderless::toString(s); }
};
}  // namespace doctest

#endif  // ENCODERLESS_TEST_DOCTEST_EL_H
