#include <doctest/doctest.h>
#include <string.h>

#include <set>
#include <string>

#include "encoderless/core/status.h"

using encoderless::Status;

TEST_CASE("every status has its own readable name") {
  const Status all[] = {Status::Ok, Status::Busy, Status::Timeout, Status::BusTimeout, Status::NoWall,
                        Status::Corrupt};
  for (Status a : all) {
    CHECK(strlen(encoderless::toString(a)) > 1);
    for (Status b : all)
      if (a != b) CHECK(strcmp(encoderless::toString(a), encoderless::toString(b)) != 0);
  }
  CHECK(strcmp(encoderless::toString(Status::BusTimeout), "bus timeout") == 0);
}

TEST_CASE("all 256 codes: the named ones are unique, the others read 'unknown'") {
  std::set<std::string> names;
  int named = 0;
  for (int v = 0; v < 256; ++v) {
    const std::string n = encoderless::toString(static_cast<Status>(v));
    CHECK(!n.empty());
    if (n == "unknown") continue;
    ++named;
    CHECK_MESSAGE(names.insert(n).second, "duplicate name '" << n << "' for code " << v);
  }
  CHECK(named >= 31);  // the codes present when this test was written; new ones are appended
}

TEST_CASE("stored codes keep their numbers") {
  CHECK(static_cast<int>(Status::Ok) == 0);
  CHECK(static_cast<int>(Status::Busy) == 1);
  CHECK(static_cast<int>(Status::BusNack) == 10);
  CHECK(static_cast<int>(Status::BusTimeout) == 11);
  CHECK(static_cast<int>(Status::NoWall) == 31);
  CHECK(static_cast<int>(Status::Empty) == 40);
  CHECK(static_cast<int>(Status::WriteFailed) == 43);
  CHECK(encoderless::isOk(Status::Ok));
  CHECK_FALSE(encoderless::isOk(Status::Busy));
}
