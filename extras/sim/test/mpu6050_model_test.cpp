// The MPU6050 register model against the datasheet/register-map behaviour it promises.
#include "doctest_el.h"

#include <cmath>
#include <vector>

#include "fakes/fake_i2c_bus.h"
#include "models/mpu6050_model.h"

using encoderless::Status;
using encoderless::fakes::FakeI2cBus;
using sim::Mpu6050Model;
using sim::Mpu6050Params;

namespace {

struct Chip {
  explicit Chip(const Mpu6050Params& p = Mpu6050Params()) : model(p) { bus.attach(p.address, &model); }
  uint8_t rd(uint8_t reg) {
    uint8_t v = 0;
    REQUIRE(bus.read(model.params().address, reg, &v, 1) == Status::Ok);
    return v;
  }
  void wr(uint8_t reg, uint8_t v) { REQUIRE(bus.write(model.params().address, reg, &v, 1) == Status::Ok); }
  uint16_t count() {
    uint8_t c[2] = {0, 0};
    REQUIRE(bus.read(model.params().address, 0x72, c, 2) == Status::Ok);
    return uint16_t(c[0] << 8 | c[1]);
  }
  std::vector<uint8_t> fifo(uint16_t n) {
    std::vector<uint8_t> v(n);
    for (uint16_t done = 0; done < n;) {
      const uint8_t k = uint8_t(std::min<int>(32, n - done));
      REQUIRE(bus.read(model.params().address, 0x74, v.data() + done, k) == Status::Ok);
      done = uint16_t(done + k);
    }
    return v;
  }
  // Awake on the PLL, 200 Hz, DLPF 2, +-250 deg/s, FIFO fed with gyro Z.
  void rawSetup(uint8_t fifoEn = 0x10, uint8_t fs = 0x00) {
    wr(0x6B, 0x03);
    wr(0x19, 4);
    wr(0x1A, 2);
    wr(0x1B, fs);
    wr(0x23, fifoEn);
    wr(0x6A, 0x44);
  }
  void run(double seconds) {
    for (long i = 0; i < long(seconds * 1000 + 0.5); ++i) model.advanceUs(1000);
  }
  FakeI2cBus bus;
  Mpu6050Model model;
};

int16_t be16(const uint8_t* p) { return int16_t(uint16_t(p[0] << 8 | p[1])); }
int32_t be32(const uint8_t* p) { return int32_t(uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]); }

void uploadFakeImage(Chip& c, uint16_t n) {
  c.wr(0x6D, 0);
  c.wr(0x6E, 0);
  for (uint16_t i = 0; i < n; ++i) c.wr(0x6F, uint8_t(i * 7 + 3));
}

}  // namespace

TEST_CASE("reset values: asleep, WHO_AM_I, no samples while asleep") {
  Chip c;
  CHECK(c.rd(0x6B) == 0x40);
  CHECK(c.rd(0x75) == 0x68);
  CHECK(c.rd(0x19) == 0);
  c.wr(0x23, 0x10);
  c.wr(0x6A, 0x40);
  c.run(0.1);
  CHECK(c.model.samples() == 0);
  CHECK(c.count() == 0);
}

TEST_CASE("clone identity is configurable") {
  Mpu6050Params p;
  p.whoAmI = 0x98;
  p.address = 0x69;
  Chip c(p);
  CHECK(c.rd(0x75) == 0x98);
  uint8_t v;
  CHECK(c.bus.read(0x68, 0x75, &v, 1) == Status::BusNack);
}

TEST_CASE("sample rate follows SMPLRT_DIV and the DLPF's gyro rate") {
  Chip c;
  c.rawSetup();
  c.run(1.0);
  CHECK(c.model.samples() >= 199);
  CHECK(c.model.samples() <= 201);
  CHECK(c.count() == 2 * c.model.samples());
  // DLPF 0: 8 kHz gyro rate, so the same divider gives 1600 Hz.
  c.wr(0x1A, 0);
  const uint32_t before = c.model.samples();
  c.run(0.1);
  CHECK(c.model.samples() - before >= 159);
  CHECK(c.model.samples() - before <= 161);
}

TEST_CASE("randomPhase: the sample period starts at a seed's own phase after a wake, then stays periodic") {
  // The chip's clock runs free of the host's: on the host's grid every seed samples in step with
  // everything else the simulator times (the servo frames, the control steps, the world step).
  double firstMin = 1e9, firstMax = -1e9;
  for (uint32_t seed = 1; seed <= 16; ++seed) {
    Mpu6050Params p;
    p.seed = seed;
    p.randomPhase = true;
    Chip c(p);
    c.rawSetup();
    double t = 0, first = -1, second = -1;
    while (second < 0 && t < 20000) {
      c.model.advanceUs(50);
      t += 50;
      if (first < 0 && c.model.samples() == 1) first = t;
      if (c.model.samples() == 2) second = t;
    }
    REQUIRE(first > 0);
    CHECK(first <= 5050);                         // within one period of the wake
    CHECK(second - first == doctest::Approx(5000).epsilon(0.02));  // then every 5 ms (200 Hz)
    firstMin = std::min(firstMin, first);
    firstMax = std::max(firstMax, first);
  }
  CHECK(firstMax - firstMin >= 2500);  // 16 seeds cover at least half the period
  // Off (the default): every seed's first sample at the same time.
  double offMin = 1e9, offMax = -1e9;
  for (uint32_t seed = 1; seed <= 16; ++seed) {
    Mpu6050Params p;
    p.seed = seed;
    Chip c(p);
    c.rawSetup();
    double t = 0;
    while (c.model.samples() == 0 && t < 20000) {
      c.model.advanceUs(50);
      t += 50;
    }
    offMin = std::min(offMin, t);
    offMax = std::max(offMax, t);
  }
  CHECK(offMax == offMin);
}

TEST_CASE("internal oscillator is off by internalOscError, PLL is exact") {
  Mpu6050Params p;
  p.internalOscError = 0.02;
  Chip c(p);
  c.rawSetup();
  c.wr(0x6B, 0x00);  // awake, internal oscillator
  c.run(10.0);
  CHECK(c.model.samples() >= 2035);
  CHECK(c.model.samples() <= 2045);
}

TEST_CASE("FIFO: 1024 bytes, overflow drops the oldest and sets INT_STATUS bit 4, cleared on read") {
  Chip c;
  c.rawSetup(0x78);  // X, Y, Z gyro + accel: 12 bytes per sample
  c.run(0.2);        // 40 samples = 480 bytes
  CHECK(c.count() == 480);
  CHECK((c.rd(0x3A) & 0x10) == 0);
  c.run(0.5);  // 140 samples = 1680 bytes > 1024
  CHECK(c.count() == 1024);
  CHECK(c.model.fifoOverflows() == 1680 - 1024);
  const uint8_t st = c.rd(0x3A);
  CHECK((st & 0x10) != 0);
  CHECK((st & 0x01) != 0);  // DATA_RDY too
  CHECK(c.rd(0x3A) == 0);   // cleared by the read
  // FIFO reset empties it; reading an empty FIFO repeats the last byte.
  c.wr(0x6A, 0x44);
  CHECK(c.count() == 0);
  c.run(0.005);
  std::vector<uint8_t> v = c.fifo(14);
  CHECK(v[12] == v[11]);
  CHECK(v[13] == v[11]);
}

TEST_CASE("gyro output: bias, sensitivity error, quantisation and noise density") {
  Mpu6050Params p;
  p.biasDps[2] = 3.0;
  p.sensitivityError = 0.02;
  p.biasDriftDpsPerSqrtS = 0;
  p.wakeOffsetDps = 0;
  Chip c(p);
  c.rawSetup(0x10, 0x08);  // +-500: 65.5 LSB per deg/s
  c.model.setTrueRatesDps(0, 0, 100.0);
  double sum = 0, sum2 = 0;
  int n = 0;
  c.run(0.05);
  c.wr(0x6A, 0x44);
  for (int k = 0; k < 20; ++k) {
    c.run(0.1);
    const uint16_t cnt = c.count();
    std::vector<uint8_t> v = c.fifo(cnt);
    for (uint16_t i = 0; i + 1 < cnt; i += 2) {
      const double r = be16(&v[i]) / 65.5;
      sum += r;
      sum2 += r * r;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(mean == doctest::Approx(100.0 * 1.02 + 3.0).epsilon(0.001));
  // White noise of 0.005 deg/s/sqrt(Hz) sampled at 1 kHz is 0.112 deg/s; the 98 Hz one-pole leaves
  // about 0.06, and 1/65.5 quantisation adds 0.004.
  CHECK(sd > 0.04);
  CHECK(sd < 0.09);
  // The output register holds the latest sample.
  uint8_t g[2] = {0, 0};
  REQUIRE(c.bus.read(0x68, 0x47, g, 2) == Status::Ok);
  CHECK(be16(g) / 65.5 == doctest::Approx(105.0).epsilon(0.01));
}

TEST_CASE("DLPF group delay: a rate ramp comes out late by the datasheet delay") {
  // For any filter with unit DC gain, the steady-state lag behind a ramp is its (DC) group delay.
  const double delayMs[] = {0.98, 1.9, 2.8, 4.8, 8.3, 13.4, 18.6};
  for (uint8_t cfg = 1; cfg <= 6; ++cfg) {
    Mpu6050Params p;
    p.noiseDensityDpsPerSqrtHz = 0;
    p.biasDriftDpsPerSqrtS = 0;
    p.wakeOffsetDps = 0;
    Chip c(p);
    c.rawSetup(0x10, 0x18);  // +-2000 deg/s: 16.4 LSB per deg/s
    c.wr(0x19, 0);           // 1 kHz samples
    c.wr(0x1A, cfg);
    const double slope = 1000.0;  // deg/s per s
    double t = 0;
    for (int i = 0; i < 200; ++i) {
      c.model.setTrueRatesDps(0, 0, slope * t);
      c.model.advanceUs(1000);
      t += 0.001;
    }
    uint8_t g[2] = {0, 0};
    REQUIRE(c.bus.read(0x68, 0x47, g, 2) == Status::Ok);
    // The last input was slope * (t - 1 ms), held over the last millisecond.
    const double lagMs = (slope * (t - 0.001) - be16(g) / 16.4) / slope * 1000.0;
    CAPTURE(int(cfg));
    CHECK(lagMs == doctest::Approx(delayMs[cfg]).epsilon(0.2));
  }
}

TEST_CASE("DEVICE_RESET and injected resets restore defaults and empty the FIFO") {
  Chip c;
  c.rawSetup();
  c.run(0.1);
  CHECK(c.count() > 0);
  c.wr(0x6B, 0x80);
  CHECK(c.rd(0x6B) == 0x40);
  CHECK(c.rd(0x19) == 0);
  CHECK(c.count() == 0);
  c.rawSetup();
  c.run(0.1);
  c.model.injectChipReset();
  CHECK(c.model.asleep());
  CHECK(c.rd(0x6A) == 0);
  c.rawSetup();
  c.model.injectSleep();
  const uint32_t s = c.model.samples();
  c.run(0.1);
  CHECK(c.model.samples() == s);
}

TEST_CASE("injected FIFO overflow and garbage") {
  Chip c;
  c.rawSetup();
  c.run(0.01);
  c.model.injectFifoOverflow();
  CHECK(c.count() == 1024);
  CHECK((c.rd(0x3A) & 0x10) != 0);
  c.wr(0x6A, 0x44);
  c.model.injectFifoGarbage(3);
  CHECK(c.count() == 3);
}

TEST_CASE("DMP memory: banks, auto-increment across a bank boundary, read back") {
  Chip c;
  c.wr(0x6D, 1);
  c.wr(0x6E, 0xFE);
  const uint8_t data[4] = {1, 2, 3, 4};
  REQUIRE(c.bus.write(0x68, 0x6F, data, 4) == Status::Ok);
  CHECK(c.model.dmpMemory()[0x1FE] == 1);
  CHECK(c.model.dmpMemory()[0x201] == 4);
  CHECK(c.rd(0x6D) == 2);
  CHECK(c.rd(0x6E) == 2);
  c.wr(0x6D, 1);
  c.wr(0x6E, 0xFE);
  uint8_t back[4] = {};
  REQUIRE(c.bus.read(0x68, 0x6F, back, 4) == Status::Ok);
  CHECK(back[0] == 1);
  CHECK(back[3] == 4);
  // Two-byte write to BANK_SEL/MEM_START_ADDR in one transfer (register auto-increment).
  const uint8_t sel[2] = {7, 0x10};
  REQUIRE(c.bus.write(0x68, 0x6D, sel, 2) == Status::Ok);
  CHECK(c.rd(0x6D) == 7);
  CHECK(c.rd(0x6E) == 0x10);
}

TEST_CASE("DMP runs only with an upload, a known start address and DMP_EN") {
  Chip c;
  c.wr(0x6B, 0x03);
  c.wr(0x19, 4);
  c.wr(0x1A, 3);
  c.wr(0x1B, 0x18);
  c.wr(0x6A, 0xC4);
  c.run(0.1);
  CHECK(!c.model.dmpRunning());
  uploadFakeImage(c, 300);
  c.run(0.1);
  CHECK(!c.model.dmpRunning());  // no start address yet
  c.wr(0x70, 0x03);
  c.wr(0x71, 0x00);
  CHECK(c.model.dmpRunning());
  c.wr(0x6A, 0x44);
  CHECK(!c.model.dmpRunning());
}

TEST_CASE("DMP packets: 2.0 layout and rate divider, 6.12 layout at 100 Hz, quaternion CCW") {
  for (int v612 = 0; v612 < 2; ++v612) {
    Mpu6050Params p;
    p.dmpTransient = false;
    p.dmpResidualDpm = 0;
    p.noiseDensityDpsPerSqrtHz = 0;
    p.biasDriftDpsPerSqrtS = 0;
    Chip c(p);
    c.wr(0x6B, 0x03);
    c.wr(0x19, 4);
    c.wr(0x1A, 3);
    c.wr(0x1B, 0x18);
    uploadFakeImage(c, 1929);
    const uint8_t rate[2] = {0, 3};  // 2.0: 200 / (1 + 3) = 50 Hz
    c.wr(0x6D, 2);
    c.wr(0x6E, 0x16);
    REQUIRE(c.bus.write(0x68, 0x6F, rate, 2) == Status::Ok);
    c.wr(0x70, v612 ? 0x04 : 0x03);
    c.wr(0x71, 0x00);
    c.wr(0x6A, 0xC4);
    c.run(0.05);
    c.wr(0x6A, 0xC4);  // FIFO reset
    c.model.setTrueRatesDps(0, 0, 90.0);
    c.run(0.3);
    const int size = v612 ? 28 : 42;
    const int hz = v612 ? 100 : 50;
    const uint16_t n = c.count();
    CAPTURE(v612);
    CHECK(n % size == 0);
    CHECK(std::abs(n / size - int(0.3 * hz)) <= 1);
    std::vector<uint8_t> v = c.fifo(n);
    const uint8_t* last = &v[n - size];
    const double w = be32(last) / 1073741824.0, z = be32(last + 12) / 1073741824.0;
    const double yaw = 2 * std::atan2(z, w) * 180 / M_PI;  // pure Z rotation
    // The last packet is up to one packet period old, and the 42 Hz DLPF lags 4.8 ms (less half a
    // 5 ms sample: each sample is integrated over the period that ends with it).
    CHECK(yaw <= 27.0);
    CHECK(yaw >= 27.0 - 90.0 * (0.0048 + 1.0 / hz) - 0.05);
    // Gravity on +Z in the accel words: 2.0 int32 (8192 << 16 per g) at 36, 6.12 int16 at 20.
    if (v612)
      CHECK(be16(last + 20) == doctest::Approx(16384).epsilon(0.02));
    else
      CHECK(be16(last + 36) == doctest::Approx(8192).epsilon(0.02));
  }
}

TEST_CASE("DMP start-up transient: the drift of the real robots, then settled") {
  Mpu6050Params p;  // defaults: transient on
  Chip c(p);
  c.wr(0x6B, 0x03);
  c.wr(0x19, 4);
  c.wr(0x1A, 3);
  c.wr(0x1B, 0x18);
  uploadFakeImage(c, 1929);
  c.wr(0x70, 0x03);
  c.wr(0x71, 0x00);
  c.wr(0x6A, 0x80);  // DMP on, FIFO off: only the internal state matters here
  auto yawAt = [&](double t) {
    c.run(t - c.model.nowUs() * 1e-6);
    return c.model.dmpYawErrorRateDps();
  };
  CHECK(yawAt(5.0) == doctest::Approx(p.dmpInitialErrorDps));
  CHECK(yawAt(13.0) == doctest::Approx(p.dmpInitialErrorDps));
  CHECK(std::fabs(yawAt(16.0)) < 0.03);
  CHECK(std::fabs(yawAt(40.0)) * 60 < 0.5);
}
