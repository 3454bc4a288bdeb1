#include <doctest/doctest.h>
#include <string.h>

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
