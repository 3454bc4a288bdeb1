// The imu building blocks on their own: yaw integration, integer rate sums, rest calibration, zero-velocity update,
// DMP chunking, quaternion parsing and the register-map helpers.
#include "doctest_el.h"

#include <math.h>
#include <cmath>
#include <stdint.h>

#include "encoderless/imu/dmp_image.h"
#include "encoderless/imu/dmp_packet.h"
#include "encoderless/imu/mpu6050_registers.h"
#include "encoderless/imu/rate_block.h"
#include "encoderless/imu/rest_calibration.h"
#include "encoderless/imu/yaw_integrator.h"
#include "encoderless/imu/zero_rate_update.h"

using namespace encoderless;

namespace {
// Deterministic pseudo-noise in [-1, 1).
struct Lcg {
  uint32_t s = 12345;
  float next() {
    s = s * 1664525u + 1013904223u;
    return float(s >> 8) / 8388608.0f - 1.0f;
  }
};
}  // namespace

TEST_CASE("YawIntegrator: bias, scale, rate of the last increment, gap fill") {
  YawIntegrator y;
  y.setBiasDps(2.0f);
  for (int i = 0; i < 200; ++i) y.addRate(12.0f, 0.005f);  // 1 s at 12 deg/s measured
  CHECK(y.yawDeg() == doctest::Approx(10.0f).epsilon(1e-4));
  CHECK(y.rateDps() == doctest::Approx(10.0f).epsilon(1e-4));
  y.addDelta(0.12f, 0.01f);  // one batch of two samples: the rate is its mean
  CHECK(y.rateDps() == doctest::Approx(10.0f).epsilon(1e-4));
  CHECK(y.yawDeg() == doctest::Approx(10.1f).epsilon(1e-4));
  y.fillGap(0.5f);
  CHECK(y.yawDeg() == doctest::Approx(15.1f).epsilon(1e-4));
  y.setScale(0.5f);
  y.addRate(2.0f, 1.0f);  // no motion after the bias
  CHECK(y.rateDps() == doctest::Approx(0.0f));
  y.addRate(22.0f, 1.0f);
  CHECK(y.yawDeg() == doctest::Approx(25.1f).epsilon(1e-4));
  CHECK(y.rateDps() == doctest::Approx(10.0f).epsilon(1e-4));
  y.setYawDeg(-3.0f);
  CHECK(y.yawDeg() == doctest::Approx(-3.0f));
  CHECK(y.biasDps() == 2.0f);
  y.reset(7.0f);
  CHECK(y.yawDeg() == doctest::Approx(7.0f));
  CHECK(y.rateDps() == 0.0f);
  y.addRate(12.0f, 1.0f);
  y.reset();
  CHECK(y.yawDeg() == 0.0f);
  CHECK(y.rateDps() == 0.0f);
  CHECK(y.biasDps() == 2.0f);  // bias and scale survive a reset
  CHECK(y.scale() == 0.5f);
}

TEST_CASE("YawIntegrator: addSample is addDelta of counts times the unit, bias and scale folded in") {
  // The folded constants must follow every change of the bias, the scale and the unit.
  YawIntegrator a, b;
  const float dpc = 1.0f / 65.5f, p = 0.005f;
  a.setSampleUnit(dpc * p, p);
  const float biases[] = {0.0f, 0.37f, -1.25f}, scales[] = {1.0f, 1.0f / 1.02f, -0.985f};
  for (int k = 0; k < 3; ++k) {
    a.setBiasDps(biases[k]);
    b.setBiasDps(biases[k]);
    a.setScale(scales[k]);
    b.setScale(scales[k]);
    for (int i = 0; i < 400; ++i) {
      const int32_t counts = int32_t((i * 7919) % 6001) - 3000;  // +-45 deg/s
      a.addSample(counts);
      b.addDelta(float(counts) * dpc * p, p);
      REQUIRE(a.rateDps() == doctest::Approx(b.rateDps()).epsilon(1e-5).scale(1.0));
    }
    CHECK(a.yawDeg() == doctest::Approx(b.yawDeg()).epsilon(1e-5));
  }
  a.setSampleUnit(2.0f * dpc * p, 2.0f * p);  // a new unit (another rate or full scale)
  b.reset(a.yawDeg());
  a.addSample(1000);
  b.addDelta(1000.0f * 2.0f * dpc * p, 2.0f * p);
  CHECK(a.yawDeg() == doctest::Approx(b.yawDeg()).epsilon(1e-6));
  CHECK(a.rateDps() == doctest::Approx(b.rateDps()).epsilon(1e-6));
}

TEST_CASE("YawIntegrator: tiny increments are not lost after many turns") {
  YawIntegrator y;
  y.reset(36000.0f);  // 100 turns: a float's step there is 0.004 deg
  for (long i = 0; i < 200000; ++i) y.addDelta(1e-5f, 0.005f);  // 2 deg in steps of 1e-5
  CHECK(y.yawDeg() - 36000.0f == doctest::Approx(2.0f).epsilon(0.01));
  YawIntegrator n;
  n.reset(-36000.0f);
  for (long i = 0; i < 200000; ++i) n.addDelta(-1e-5f, 0.005f);
  CHECK(n.yawDeg() + 36000.0f == doctest::Approx(-2.0f).epsilon(0.01));
}

namespace {
// Rates as the driver gives them to the bias estimates in DMP mode: milli-deg/s counts.
const float kK = 0.001f;
int16_t mdps(float rateDps) { return int16_t(lroundf(rateDps * 1000.0f)); }

// Sums samples in blocks of `len` as the driver does and hands each full one to `use`.
template <typename Use>
void sample(RateBlock& b, float rateDps, uint16_t len, Use use) {
  b.add(mdps(rateDps));
  if (b.n < len) return;
  float m = 0, v = 0;
  b.stats(kK, m, v);
  b.clear();
  use(m, v);
}
}  // namespace

TEST_CASE("RateBlock: mean and variance from integer sums, saturating squares") {
  RateBlock b;
  const int16_t xs[] = {2000, 2002, 2004, 2006};  // the first sample is the reference
  for (int16_t x : xs) b.add(x);
  CHECK(b.ref == 2000);
  float m = 0, v = 0;
  b.stats(0.5f, m, v);
  CHECK(m == doctest::Approx(1001.5f));  // mean 2003 counts of 0.5 deg/s
  CHECK(v == doctest::Approx(1.25f));    // population variance 5 counts^2
  b.clear();
  CHECK(b.n == 0);
  b.add(-32768);
  for (int i = 0; i < 3; ++i) b.add(32767);
  CHECK(b.sumSq == 0xFFFFFFFFu);  // saturated, not wrapped: reads as a huge spread
}

TEST_CASE("RestCalibration: mean of a still window; restart on a bump; Moved; Timeout; settled") {
  RestCalibration c;
  RateBlock b;
  CHECK(c.status() == Status::NotStarted);
  c.config().windowS = 4.0f;
  Lcg n;
  auto feed = [&](float r) { sample(b, r, c.segmentSamples(), [&](float m, float v) { c.addSegment(m, v); }); };
  SUBCASE("still") {
    c.start(0, 0.005f);
    CHECK(c.segmentSamples() == 100);
    uint32_t t = 0;
    for (int i = 0; i < 800; ++i) {
      feed(3.0f + 0.1f * n.next());
      t += 5000;
      c.poll(t);
    }
    CHECK(c.status() == Status::Ok);
    CHECK(c.biasDps() == doctest::Approx(3.0f).epsilon(0.002));
    CHECK(c.residualDriftDpm() > 0.0f);
    CHECK(c.residualDriftDpm() < 0.3f);
    CHECK(c.restarts() == 0);
    CHECK(float(c.windowSamples()) * 0.005f == doctest::Approx(4.0f).epsilon(0.01));
  }
  SUBCASE("bump then still") {
    c.start(0, 0.005f);
    for (int i = 0; i < 300; ++i) feed(3.0f + 0.1f * n.next());
    for (int i = 0; i < 20; ++i) feed(30.0f);  // 0.1 s knock
    for (int i = 0; i < 1000 && c.running(); ++i) feed(3.0f + 0.1f * n.next());
    CHECK(c.poll(10000000) == Status::Ok);
    CHECK(c.restarts() >= 1);  // two if the knock straddles a segment boundary
    CHECK(c.restarts() <= 2);
    CHECK(c.biasDps() == doctest::Approx(3.0f).epsilon(0.002));
  }
  SUBCASE("a slow push is seen in the spread of the segment means") {
    c.start(0, 0.005f);
    for (int i = 0; i < 400; ++i) feed(3.0f + 0.05f * n.next());
    for (int i = 0; i < 400 && c.running(); ++i) feed(3.3f + 0.05f * n.next());
    CHECK(c.restarts() >= 1);
    CHECK(c.running());
  }
  SUBCASE("an implausible offset is motion") {
    c.start(0, 0.005f);
    for (int i = 0; i < 800; ++i) feed(28.0f + 0.05f * n.next());
    CHECK(c.restarts() == 8);
    CHECK(c.running());
  }
  SUBCASE("never still: Moved at the timeout") {
    c.config().timeoutS = 10.0f;
    c.start(0, 0.005f);
    uint32_t t = 0;
    for (int i = 0; i < 2400; ++i) {
      feed(3.0f + 5.0f * sinf(float(i) * 0.01f));
      t += 5000;
      c.poll(t);
    }
    CHECK(c.status() == Status::Moved);
  }
  SUBCASE("no samples: Timeout") {
    c.start(1000, 0.005f);
    CHECK(c.poll(5000000) == Status::Busy);
    CHECK(c.poll(1000 + 30000000) == Status::Timeout);
  }
  SUBCASE("settled criterion (DMP mode): a drifting window is not accepted") {
    c.config().timeoutS = 20.0f;
    c.start(0, 0.005f, true);
    auto feedSettled = [&](float r) {  // as the DMP path of the driver does
      feed(r);
      c.checkSettled();
    };
    for (int i = 0; i < 2000; ++i) feedSettled(0.02f + 0.01f * n.next());  // 1.2 deg/min
    CHECK(c.running());
    CHECK(c.restarts() >= 2);
    for (int i = 0; i < 2000 && c.running(); ++i) feedSettled(0.003f + 0.01f * n.next());
    CHECK(c.status() == Status::Ok);
    CHECK(fabsf(c.biasDps() - 0.003f) < 0.002f);
    CHECK(c.residualDriftDpm() > 0.0f);
  }
  SUBCASE("settled (DMP mode) waits at least 60 s; without it (raw mode) a drifting window is accepted") {
    c.config().timeoutS = 20.0f;
    c.start(1000, 0.005f, true);
    CHECK(c.poll(1000 + 59000000) == Status::Busy);
    CHECK(c.poll(1000 + 60000000) == Status::Timeout);
    c.start(0, 0.005f);
    for (int i = 0; i < 800; ++i) feed(0.02f + 0.01f * n.next());
    c.checkSettled();  // no effect: settled was not asked for
    CHECK(c.status() == Status::Ok);
    CHECK(c.restarts() == 0);
  }
  SUBCASE("abort") {
    c.start(0, 0.005f);
    c.abort();
    CHECK(c.status() == Status::Aborted);
    CHECK(c.residualDriftDpm() == 0.0f);
  }
}

TEST_CASE("ZeroRateUpdate: only while stationary, after settling, on quiet blocks") {
  ZeroRateUpdate z;
  RateBlock b;
  float bias = 1.0f;
  Lcg n;
  // As the driver: samples are summed only while stationary; blocks of 0.5 s at 200 Hz.
  auto feed = [&](float r) {
    if (z.stationary()) sample(b, r, 100, [&](float m, float v) { z.addBlock(m, v, bias); });
  };
  for (int i = 0; i < 1000; ++i) feed(1.2f);  // not stationary
  CHECK(bias == 1.0f);
  z.setStationary(true);
  for (int i = 0; i < 199; ++i) feed(1.2f + 0.05f * n.next());  // the settle block, then most of one
  CHECK(bias == 1.0f);
  for (int i = 0; i < 200 * 60; ++i) feed(1.2f + 0.05f * n.next());  // 60 s
  CHECK(bias == doctest::Approx(1.2f).epsilon(0.01));  // 3 time constants of 20 s
  CHECK(z.updates() > 100);
  // Turning: not quiet. (The block in progress when it starts may still pass with a few turning
  // samples in it: at most a 0.025 share of its mean offset.)
  const float before = bias;
  for (int i = 0; i < 2000; ++i) feed(5.0f);
  CHECK(std::fabs(bias - before) < 0.005f);
  CHECK(z.rejected() >= 19);
  const float turned = bias;
  const uint32_t rejected = z.rejected();
  for (int i = 0; i < 2000; ++i) feed(before + (i % 2 ? 1.0f : -1.0f));  // vibrating: mean quiet, spread not
  CHECK(std::fabs(bias - turned) < 0.005f);
  CHECK(z.rejected() >= rejected + 19);
  const uint32_t used = z.updates();
  z.setStationary(false);
  z.setStationary(true);  // a new stop: the first block is the settle time again
  for (int i = 0; i < 100; ++i) feed(before);
  CHECK(z.updates() == used);
  for (int i = 0; i < 100; ++i) feed(before);
  CHECK(z.updates() == used + 1);
}

TEST_CASE("dmpChunkLength: at most 16 bytes, never across a 256-byte bank, covers the image") {
  const uint16_t lengths[] = {1, 15, 16, 17, 250, 256, 257, 1929, 3062};
  for (uint16_t len : lengths) {
    uint16_t pos = 0;
    int chunks = 0;
    while (uint8_t n = dmpChunkLength(pos, len)) {
      CHECK(n <= 16);
      CHECK((pos & 0xFF) + n <= 256);
      pos = uint16_t(pos + n);
      ++chunks;
    }
    CHECK(pos == len);
    CHECK(chunks == (len + 15) / 16);  // 256 is a multiple of 16: no extra splits
  }
  static_assert(dmpChunkLength(250, 300) == 6, "stops at the bank boundary");
  static_assert(dmpChunkLength(300, 300) == 0, "nothing past the end");
  static_assert(dmpStartAddress(DmpFirmware::MotionApps20) == 0x0300, "2.0 start");
  static_assert(dmpStartAddress(DmpFirmware::MotionApps612) == 0x0400, "6.12 start");
  static_assert(dmpPacketSize(DmpFirmware::MotionApps20) == 42, "2.0 packet");
  static_assert(dmpPacketSize(DmpFirmware::MotionApps612) == 28, "6.12 packet");
}

namespace {
void putQ30(uint8_t* p, float v) {
  const int32_t q = int32_t(lroundf(v * 1073741824.0f * 0.999999f));
  p[0] = uint8_t(uint32_t(q) >> 24);
  p[1] = uint8_t(uint32_t(q) >> 16);
  p[2] = uint8_t(uint32_t(q) >> 8);
  p[3] = uint8_t(uint32_t(q));
}
}  // namespace

TEST_CASE("DMP quaternion: CCW yaw positive, pitch and roll, garbage rejected") {
  uint8_t pkt[42] = {};
  const float t = 30.0f * kRadPerDeg;
  putQ30(pkt, cosf(t / 2));
  putQ30(pkt + 12, sinf(t / 2));  // rotation of +30 deg about +Z
  Quaternion q;
  REQUIRE(parseDmpQuaternion(pkt, q));
  CHECK(quaternionYawDeg(q) == doctest::Approx(30.0f).epsilon(1e-4));
  CHECK(fabsf(quaternionPitchDeg(q)) < 1e-3f);
  CHECK(fabsf(quaternionRollDeg(q)) < 1e-3f);
  uint8_t r[28] = {};
  putQ30(r, cosf(0.1f));
  putQ30(r + 4, sinf(0.1f));  // 0.2 rad about X
  REQUIRE(parseDmpQuaternion(r, q));
  CHECK(quaternionRollDeg(q) == doctest::Approx(0.2f * kDegPerRad).epsilon(1e-4));
  uint8_t p[28] = {};
  putQ30(p, cosf(-0.15f));
  putQ30(p + 8, sinf(-0.15f));  // -0.3 rad about Y
  REQUIRE(parseDmpQuaternion(p, q));
  CHECK(quaternionPitchDeg(q) == doctest::Approx(-0.3f * kDegPerRad).epsilon(1e-4));
  uint8_t bad[28];
  for (int i = 0; i < 28; ++i) bad[i] = uint8_t(0xA5 + i * 13);
  CHECK(!parseDmpQuaternion(bad, q));
  uint8_t zero[28] = {};
  CHECK(!parseDmpQuaternion(zero, q));
}

TEST_CASE("register helpers") {
  static_assert(mpu6050::gyroRateHz(0) == 8000 && mpu6050::gyroRateHz(7) == 8000, "8 kHz without DLPF");
  static_assert(mpu6050::gyroRateHz(2) == 1000, "1 kHz with DLPF");
  static_assert(mpu6050::fsSelFor(250) == 0 && mpu6050::fsSelFor(500) == 1, "FS_SEL");
  static_assert(mpu6050::fsSelFor(1000) == 2 && mpu6050::fsSelFor(2000) == 3 && mpu6050::fsSelFor(4000) == 3, "FS_SEL");
  CHECK(mpu6050::lsbPerDps(0) == doctest::Approx(131.0f));
  CHECK(mpu6050::lsbPerDps(3) == doctest::Approx(16.4f));
  CHECK(mpu6050::isKnownWhoAmI(0x68));
  CHECK(mpu6050::isKnownWhoAmI(0x98));
  CHECK(mpu6050::isKnownWhoAmI(0x70));
  CHECK(!mpu6050::isKnownWhoAmI(0x00));
  CHECK(!mpu6050::isKnownWhoAmI(0xFF));
}
