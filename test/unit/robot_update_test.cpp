// Robot::update's order of work on fakes: in a busy loop the IR ranger's reading never shares a
// call with a control step (it comes one call later); a slow loop reads it as it comes; the gyro's
// once-a-second configuration check never shares a call with a control step.
#include "doctest_el.h"

#include "encoderless/robot.h"
#include "fakes/fake_analog.h"
#include "fakes/fake_clock.h"
#include "fakes/fake_i2c_bus.h"
#include "fakes/fake_mpu6050.h"
#include "fakes/fake_servo.h"

using namespace encoderless;
using encoderless::fakes::FakeAnalog;
using encoderless::fakes::FakeClock;
using encoderless::fakes::FakeI2cBus;
using encoderless::fakes::FakeMpu;
using encoderless::fakes::FakeServo;

namespace {
struct Bench {
  FakeClock clock;
  FakeI2cBus bus;  // no gyro on it: the IMU stays off, the IR and the planner run
  FakeServo left{clock}, right{clock};
  FakeAnalog adc;
  Robot<FakeI2cBus, FakeServo, FakeServo, FakeAnalog> robot{bus, left, right, adc};
  uint32_t now = 1000;
  // Calls update() every loopUs for seconds; counts the IR readings, and those in calls where
  // the planner stepped.
  void run(uint32_t loopUs, double seconds, long& readings, long& inSteps, long& calls) {
    for (uint32_t t = 0; t < uint32_t(seconds * 1e6); t += loopUs) {
      now += loopUs;
      const bool step = robot.motion.stepDue(now);
      const auto before = adc.reads();
      robot.update(now);
      const long n = long(adc.reads() - before);
      readings += n;
      if (step) inSteps += n;
      ++calls;
    }
  }
};
}  // namespace

TEST_CASE("a busy loop takes the IR reading in the call after a control step's, never in it") {
  Bench b;
  b.robot.begin(b.now);
  REQUIRE(b.robot.motion.square(20.0f) == Status::Ok);  // steps that drive (and at rest: steps too)
  long readings = 0, inSteps = 0, calls = 0;
  b.run(37, 2.0, readings, inSteps, calls);
  CHECK(inSteps == 0);
  // one reading per 10 ms sample period (its warm-up first), none lost to the waits
  CHECK(readings >= 194);
  CHECK(readings <= 201);
}

TEST_CASE("a slow loop reads the IR in every call it is due, steps or not") {
  Bench b;
  b.robot.begin(b.now);
  REQUIRE(b.robot.motion.square(20.0f) == Status::Ok);
  long readings = 0, inSteps = 0, calls = 0;
  b.run(10000, 2.0, readings, inSteps, calls);  // every call a control step
  CHECK(readings >= 194);
  CHECK(inSteps == readings);
}

TEST_CASE("the gyro's configuration check takes a call without a control step") {
  // Counts reads of SMPLRT_DIV: only the configuration check (and begin()) reads it.
  struct CountingMpu : FakeMpu {
    long rateReads = 0;
    uint8_t readByte() override {
      if (ptr == 0x19) ++rateReads;
      return FakeMpu::readByte();
    }
  };
  Bench b;
  CountingMpu mpu;
  b.bus.attach(0x68, &mpu);
  REQUIRE(b.robot.begin(b.now) == Status::Ok);
  REQUIRE(b.robot.motion.square(20.0f) == Status::Ok);
  // Calls every 500 us (every 20th a control step), a sample every 5 ms. The check comes due a
  // second after the last, so once in a step's call it would come due in one every time.
  long checks = 0, inSteps = 0;
  for (uint32_t k = 0; k < 20000; ++k) {
    b.now += 500;
    if (k % 10 == 3) mpu.pushSample(0);
    const bool step = b.robot.motion.stepDue(b.now);
    const long before = mpu.rateReads;
    b.robot.update(b.now);
    if (mpu.rateReads != before) {
      ++checks;
      if (step) ++inSteps;
    }
  }
  CHECK(b.robot.imu.isReady());
  CHECK(checks >= 9);  // once a second for 10 s
  CHECK(inSteps == 0);
}
