// Mpu6050 driver, DMP mode, against the register-level model. The image is synthetic (random
// bytes): the InvenSense firmware is proprietary and is not in the project; the model's DMP
// stand-in runs on any upload. Covers the chunked, verified upload, both packet layouts, the rate
// divider, yaw/pitch/roll, the start-up transient with calibrateAtRest(), and FIFO faults.
#include "doctest_el.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "imu_rig.h"

using encoderless::DmpFirmware;
using encoderless::Status;
using encoderless::fakes::FakeI2cBus;
using sim::Mpu6050Params;

namespace {

std::vector<uint8_t> syntheticImage(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = uint8_t(rng());
  return v;
}

// Forwards to a FakeI2cBus; records the DMP memory writes and can corrupt MEM_R_W reads.
struct RecordingBus {
  explicit RecordingBus(FakeI2cBus& b) : bus(b) {}
  Status read(uint8_t a, uint8_t reg, uint8_t* buf, uint8_t len) {
    const Status s = bus.read(a, reg, buf, len);
    if (s == Status::Ok && reg == 0x6F && corruptReads > 0) {
      --corruptReads;
      buf[0] ^= 0x01;
    }
    return s;
  }
  Status write(uint8_t a, uint8_t reg, const uint8_t* buf, uint8_t len) {
    if (reg == 0x6D && len >= 2) memAddr = uint16_t(buf[0] << 8 | buf[1]);
    if (reg == 0x6F) {
      maxChunk = std::max<int>(maxChunk, len);
      if ((memAddr & 0xFF) + len > 256) ++bankCrossings;
      ++chunks;
    }
    return bus.write(a, reg, buf, len);
  }
  FakeI2cBus& bus;
  uint16_t memAddr = 0;
  int maxChunk = 0, bankCrossings = 0, chunks = 0, corruptReads = 0;
};

// The shared rig seen through RecordingBus, a 100 Hz loop, a chip without the DMP's start-up
// transient unless a test asks for it.
sim::Mpu6050Params quietParams() {
  Mpu6050Params p;
  p.dmpTransient = false;
  p.dmpResidualDpm = 0.0;
  return p;
}
struct Rig : imu_rig::ImuRig<RecordingBus> {
  explicit Rig(const Mpu6050Params& p = quietParams()) : ImuRig(p, 500000u, 10000u) {}
  // Loads the image and runs until the DMP delivers; returns the seconds it took.
  double load(const std::vector<uint8_t>& image, DmpFirmware fw) {
    REQUIRE(imu.beginDmp(now, image.data(), uint16_t(image.size()), fw) == Status::Busy);
    const uint32_t start = now;
    for (int i = 0; i < 1000 && !imu.isReady() && last != Status::VerifyFailed; ++i) rest(0.01);
    return (now - start) * 1e-6;
  }
};

}  // namespace

TEST_CASE("beginDmp: arguments checked") {
  Rig r;
  const uint8_t b[1] = {0};
  CHECK(r.imu.beginDmp(r.now, nullptr, 10, DmpFirmware::MotionApps20) == Status::InvalidArgument);
  CHECK(r.imu.beginDmp(r.now, b, 0, DmpFirmware::MotionApps20) == Status::InvalidArgument);
  CHECK(r.imu.beginDmp(r.now, b, 5000, DmpFirmware::MotionApps20) == Status::InvalidArgument);
}

TEST_CASE("MotionApps 2.0 upload: 16-byte chunks within banks, verified, start 0x0300, rate set") {
  Rig r;
  const std::vector<uint8_t> image = syntheticImage(1929, 1);
  const double loadS = r.load(image, DmpFirmware::MotionApps20);
  REQUIRE(r.imu.isReady());
  MESSAGE("1929-byte image loaded in " << loadS << " s of 10 ms loop calls (incl. the 100 ms reset wait)");
  CHECK(r.bus.maxChunk <= 16);
  CHECK(r.bus.bankCrossings == 0);
  CHECK(r.bus.chunks == 121 + 1);  // ceil(1929 / 16) (no bank boundary splits a chunk) + the rate word
  CHECK(r.maxTransfersPerUpdate <= 8);
  const std::vector<uint8_t>& mem = r.chip.dmpMemory();
  for (size_t i = 0; i < image.size(); ++i)
    if (!(i == 0x216 || i == 0x217)) REQUIRE(mem[i] == image[i]);
  CHECK(mem[0x216] == 0);
  CHECK(mem[0x217] == 1);  // default divider 1: 100 Hz
  CHECK(r.chip.reg(0x70) == 0x03);
  CHECK(r.chip.reg(0x71) == 0x00);
  CHECK(r.chip.dmpRunning());
  CHECK(r.imu.mode() == encoderless::ImuMode::Dmp);
  const uint32_t s0 = r.imu.counters().samples;
  r.rest(2.0);
  CHECK(std::abs(int(r.imu.counters().samples - s0) - 200) <= 2);
}

TEST_CASE("MotionApps 2.0: yaw follows turns (CCW positive, continuous), roll follows X rotation") {
  Rig r;
  r.load(syntheticImage(1929, 2), DmpFirmware::MotionApps20);
  REQUIRE(r.imu.isReady());
  r.rest(0.2);
  r.mark();
  r.run(12.0, 90.0);  // three turns
  r.rest(0.5);
  CHECK(r.imu.yawDeg() - r.y0 == doctest::Approx(1080.0).epsilon(0.005));
  CHECK(std::fabs(r.yawError()) < 1.0);
  r.mark();
  r.run(4.0, -45.0);
  r.rest(0.5);
  CHECK(std::fabs(r.yawError()) < 0.5);
  r.run(2.0, 0.0, 10.0);  // 20 deg about X
  r.rest(0.3);
  CHECK(r.imu.rollDeg() == doctest::Approx(20.0).epsilon(0.05));
  CHECK(std::fabs(r.imu.pitchDeg()) < 1.0);
}

TEST_CASE("MotionApps 6.12: 28-byte packets at 100 Hz, start 0x0400") {
  Rig r;
  r.load(syntheticImage(3062, 3), DmpFirmware::MotionApps612);
  REQUIRE(r.imu.isReady());
  CHECK(r.chip.reg(0x70) == 0x04);
  CHECK(r.imu.samplePeriodS() == doctest::Approx(0.01));
  r.rest(0.2);
  r.mark();
  const uint32_t s0 = r.imu.counters().samples;
  r.run(8.0, 45.0);
  r.rest(0.5);
  CHECK(std::abs(int(r.imu.counters().samples - s0) - 850) <= 3);
  CHECK(std::fabs(r.yawError()) < 0.5);
  CHECK(r.imu.counters().fifoResets == 0);
}

TEST_CASE("MotionApps 2.0 rate divider 3 gives the thesis's 50 Hz") {
  Rig r;
  r.imu.config().dmpRateDivider = 3;
  r.load(syntheticImage(1929, 4), DmpFirmware::MotionApps20);
  REQUIRE(r.imu.isReady());
  CHECK(r.imu.samplePeriodS() == doctest::Approx(0.02));
  const uint32_t s0 = r.imu.counters().samples;
  r.rest(4.0);
  CHECK(std::abs(int(r.imu.counters().samples - s0) - 200) <= 2);
}

TEST_CASE("verify: a chunk that reads back wrong is retried once, then VerifyFailed") {
  {
    Rig r;
    r.bus.corruptReads = 1;  // one glitch
    r.load(syntheticImage(600, 5), DmpFirmware::MotionApps20);
    CHECK(r.imu.isReady());
  }
  {
    Rig r;
    r.bus.corruptReads = 1000;  // the memory does not hold what is written
    r.load(syntheticImage(600, 6), DmpFirmware::MotionApps20);
    CHECK(!r.imu.isReady());
    CHECK(r.imu.update(r.now) == Status::VerifyFailed);
    CHECK(r.imu.lastError() == Status::VerifyFailed);
    CHECK(!r.chip.dmpRunning());
  }
}

TEST_CASE("DMP start-up transient: calibrateAtRest waits for it, then drift is below 0.5 deg/min") {
  Mpu6050Params p;  // the transient of the real robots
  p.seed = 11;
  Rig r(p);
  r.load(syntheticImage(1929, 7), DmpFirmware::MotionApps20);
  REQUIRE(r.imu.isReady());
  const uint32_t dmpStart = r.now;
  r.mark();
  r.rest(10.0);
  const double transientDps = (r.imu.yawDeg() - r.y0) / 10.0;
  CHECK(transientDps == doctest::Approx(p.dmpInitialErrorDps).epsilon(0.05));
  r.imu.calibrateAtRest(r.now);
  for (int i = 0; i < 700 && r.imu.isCalibrating(); ++i) r.rest(0.1);
  REQUIRE(r.imu.calibrationStatus() == Status::Ok);
  const double doneS = (r.now - dmpStart) * 1e-6;
  MESSAGE("DMP mode: calibrateAtRest accepted a window " << doneS << " s after the DMP started; residual bias "
                                                         << r.imu.biasDps() * 60 << " deg/min");
  CHECK(doneS > p.dmpSettleStartS);
  CHECK(doneS < 45.0);
  r.imu.setStationary(true);
  r.mark();
  r.rest(300.0);
  const double driftDpm = (r.imu.yawDeg() - r.y0) / 5.0;
  MESSAGE("DMP mode: drift over 5 min after calibrateAtRest: " << driftDpm << " deg/min");
  CHECK(std::fabs(driftDpm) < 0.5);
}

TEST_CASE("DMP FIFO overflow while turning: the quaternion carries the rotation across the gap") {
  Rig r;
  r.load(syntheticImage(1929, 8), DmpFirmware::MotionApps20);
  REQUIRE(r.imu.isReady());
  r.run(1.0, 90.0);
  r.mark();
  r.updating = false;  // 1.5 s unread: 150 packets of 42 bytes >> 1024
  r.run(1.5, 90.0);
  r.updating = true;
  r.run(1.0, 90.0);
  CHECK(r.overflowReturns == 1);
  CHECK(r.imu.counters().fifoResets == 1);
  CHECK(r.imu.counters().lostSamples >= 120);
  CHECK(std::fabs(r.yawError()) < 1.0);  // 225 deg turned, 135 of them unseen
}

TEST_CASE("DMP misaligned FIFO (stray bytes) is reset, not parsed") {
  Rig r;
  r.load(syntheticImage(1929, 9), DmpFirmware::MotionApps20);
  REQUIRE(r.imu.isReady());
  r.run(1.0, 30.0);
  r.mark();
  r.chip.injectFifoGarbage(5);
  r.run(1.0, 30.0);
  CHECK(r.imu.counters().fifoResets == 1);
  CHECK(std::fabs(r.yawError()) < 0.5);
}

TEST_CASE("DMP mode: a chip reset behind our back reloads the image and keeps yaw continuous") {
  Rig r;
  const std::vector<uint8_t> image = syntheticImage(1929, 10);
  r.load(image, DmpFirmware::MotionApps20);
  REQUIRE(r.imu.isReady());
  r.run(1.0, 10.0);
  r.mark();
  r.chip.injectChipReset();
  r.run(3.0, 10.0);  // detection, 100 ms reset wait, 122 chunk calls at 10 ms
  CHECK(r.imu.counters().reinits == 1);
  CHECK(r.imu.isReady());
  CHECK(r.chip.dmpRunning());
  r.run(1.0, 10.0);
  CHECK(std::fabs(r.yawError()) < 0.5);
}
