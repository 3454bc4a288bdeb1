// Polled MPU6050 driver: continuous yaw from the gyro without an interrupt pin and without ever
// waiting on the chip. Templated on the I2C bus seam (core/seams.h): `Mpu6050<WireBus> imu(bus);`.
//
// Raw-gyro mode (begin(); needs no firmware): the FIFO is fed with gyro samples at the configured
// rate (200 Hz); update() reads the complete samples the FIFO holds (at most
// maxFifoBytesPerUpdate bytes, in transfers of at most 32 bytes) and integrates yaw with the chip's
// own sample period, never with loop timing. Per sample there is only integer work (the Z counts
// are summed; the bias estimates sum counts and squares); the float work is once per read, and
// once per block of the bias estimates. Bias: calibrateAtRest() (non-blocking), then a
// zero-velocity update while the caller says the robot is stationary.
//
// DMP mode (beginDmp(); needs a MotionApps image the user supplies, PROGMEM on AVR): the image is
// uploaded one verified chunk (<= 16 bytes, never across a 256-byte bank) per update(), the program
// start and output rate are set, and the 42- or 28-byte packets give yaw, pitch and roll. Its code
// is reached only through a pointer that beginDmp() sets: a sketch calling begin() alone links none.
//
// Faults, and what the driver does (counted in counters()):
//   - FIFO overflow (count 1024, or the INT_STATUS bit once the count nears 512), a count that is
//     not a whole number of samples or packets (checked twice), or a packet whose quaternion is not
//     unit length -> FIFO reset, update() returns FifoOverflow. The lost time is estimated from host
//     time (nowUs): in raw mode it is integrated with the last measured rate (the rate of the last
//     read); in DMP mode the next packet's quaternion already holds the rotation, the host time only
//     picks the turn count.
//   - a failed transfer -> its status, then back-off (no bus access for 1, 2, 4 ... 128 ms);
//     after 3 failures in a row the chip is re-initialised once the bus answers again.
//   - no sample for noDataTimeoutMs (chip reset or asleep behind our back), or the rate, filter,
//     scale or power registers no longer as written (checked every configCheckMs) ->
//     re-initialisation, update() returns DeviceReset; the gap is filled as above.
//   - nothing at the address -> begin() returns NoDevice after one transfer.
// No call blocks on anything but a bounded number of bus transfers: update() makes at most 11
// (about 140 bytes with the default 128-byte FIFO budget: ~4 ms at 400 kHz, ~14 ms at 100 kHz;
// lower maxFifoBytesPerUpdate on a slow bus). Typical: 2 transfers, 10 bytes per 50 Hz loop.
// A busy loop looks at the FIFO count about once per sample, just after it comes (SampleClock
// learns when from the looks; calls before then touch no bus), so it too makes ~2 transfers per
// sample; a sample late for its time is looked for at every call until it comes.
#ifndef ENCODERLESS_IMU_MPU6050_H
#define ENCODERLESS_IMU_MPU6050_H

#include <stdint.h>
#include <string.h>

#include "../core/angle.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "dmp_image.h"
#include "dmp_packet.h"
#include "mpu6050_registers.h"
#include "rate_block.h"
#include "rest_calibration.h"
#include "sample_clock.h"
#include "yaw_integrator.h"
#include "zero_rate_update.h"

namespace encoderless {

enum class ImuMode : uint8_t { RawGyro = 0, Dmp = 1 };

/// Settings read by begin()/beginDmp(); change them through config() before calling those.
struct Mpu6050Config {
  uint16_t sampleRateHz = 200;          ///< raw mode; the chip gives gyroRate / (1 + div), div 0..255
  uint8_t dlpfCfg = 2;                  ///< raw mode DLPF_CFG 0..6 (2: 98 Hz, 2.8 ms delay; 0: 8 kHz gyro)
  uint16_t fullScaleDps = 500;          ///< raw mode: 250, 500, 1000 or 2000 deg/s
  bool fifoAllAxes = false;             ///< raw mode: FIFO holds X, Y, Z (6 B/sample) instead of Z (2 B)
  uint8_t maxFifoBytesPerUpdate = 128;  ///< FIFO bytes read per update() (at least one sample/packet)
  uint8_t dmpRateDivider = 1;           ///< MotionApps 2.0 output rate 200 / (1 + div) Hz (1: 100 Hz)
  uint16_t wakeSettleMs = 50;           ///< samples discarded after (re)configuration (gyro start-up)
  uint16_t noDataTimeoutMs = 50;        ///< no sample for this long (and >= 5 periods) = check the chip
  uint16_t configCheckMs = 1000;        ///< re-read the configuration this often while running (0: never)
  bool acceptUnknownIdentity = false;   ///< begin() accepts any WHO_AM_I value
};

/// Event counters since begin().
struct Mpu6050Counters {
  uint32_t samples = 0;      ///< gyro samples (raw mode) or DMP packets integrated
  uint32_t lostSamples = 0;  ///< samples estimated lost in gaps
  uint32_t lostMs = 0;       ///< host time covered by gap filling, ms
  uint16_t fifoResets = 0;   ///< FIFO resets after overflow or misalignment
  uint16_t busErrors = 0;    ///< failed transfers
  uint16_t reinits = 0;      ///< re-initialisations (chip reset, asleep, stalled, repeated bus failures)
};

namespace mpu6050 {
/// Deg/s per LSB for FS_SEL 0..3 (a table: no division at run time).
ENCODERLESS_ALWAYS_INLINE inline float dpsPerLsb(uint8_t fsSel) {
  return fsSel == 0 ? 1.0f / 131.0f : fsSel == 1 ? 1.0f / 65.5f : fsSel == 2 ? 1.0f / 32.8f : 1.0f / 16.4f;
}
/// DMP mode feeds the calibration and the zero-velocity update in milli-deg/s.
constexpr float kDmpDpsPerCount = 0.001f;
ENCODERLESS_ALWAYS_INLINE inline int16_t be16(const uint8_t* p) { return int16_t(uint16_t(p[0]) << 8 | p[1]); }
}  // namespace mpu6050

template <typename Bus>
class Mpu6050 {
 public:
  static const uint8_t kMaxTransferBytes = 32;
  static const uint8_t kFailuresBeforeReinit = 3;
  static const uint32_t kDeviceResetWaitUs = 100000;  // MotionApps loaders wait 30-100 ms
  static const uint16_t kLateUs = 100;  // a slow loop looks a call early rather than read this late

  /// address: 0x68 (AD0 low) or 0x69 (AD0 high). Touches nothing until begin().
  /// constexpr so that a global driver needs no start-up code (its state is a flash image).
  constexpr explicit Mpu6050(Bus& bus, uint8_t address = mpu6050::kAddressAd0Low) : bus_(bus), addr_(address) {}

  /// Settings used by the next begin()/beginDmp().
  Mpu6050Config& config() { return cfg_; }
  /// Settings used by the next calibrateAtRest().
  RestCalibrationConfig& calibrationConfig() { return cal_.config(); }

  /// Raw-gyro mode. Checks WHO_AM_I, wakes the chip on the Z-gyro PLL clock, sets sample rate, DLPF,
  /// full scale and the FIFO, and resets yaw and counters. Blocks on about 12 short transfers.
  /// Returns Ok (samples flow after wakeSettleMs), NoDevice, WrongDevice, BusTimeout, BusError,
  /// VerifyFailed (registers did not keep what was written) or InvalidArgument (dlpfCfg > 7).
  Status begin(uint32_t nowUs) {
    if (cfg_.dlpfCfg > 7) return Status::InvalidArgument;
    dmp_ = nullptr;
    Status s = startCommon(nowUs);
    if (s == Status::Ok) s = configureRaw();
    if (s != Status::Ok) state_ = State::Off;
    return s;
  }

  /// DMP mode with a user-supplied MotionApps image (PROGMEM on AVR; length 1..4096 bytes). Checks
  /// WHO_AM_I and resets the chip, then returns Busy: update() waits out the reset, uploads and
  /// verifies one chunk per call (a 1929-byte image takes 121 calls) and starts the DMP.
  /// Returns Busy, NoDevice, WrongDevice, a bus status or InvalidArgument. update() returns
  /// VerifyFailed if a chunk does not read back identically twice in a row.
  Status beginDmp(uint32_t nowUs, const uint8_t* image, uint16_t length, DmpFirmware firmware) {
    if (!image || length == 0 || length > mpu6050::kDmpMemorySize) return Status::InvalidArgument;
    image_ = image;
    imageLength_ = length;
    firmware_ = firmware;
    dmp_ = &dmpHook;  // the only reference to the DMP code: begin() alone does not link it
    Status s = startCommon(nowUs);
    if (s == Status::Ok) s = startDmpReset();
    if (s != Status::Ok) {
      state_ = State::Off;
      return s;
    }
    return Status::Busy;
  }

  /// Reads and integrates what the FIFO holds (raw samples or DMP packets); call every loop.
  /// Returns Ok (new data used), NoData (FIFO empty), Busy (starting: settling or uploading),
  /// FifoOverflow or DeviceReset (recovered this call, see the header comment), a bus status
  /// (the transfer failed or the driver is backing off), VerifyFailed, or NotStarted.
  /// spare = false: the caller has other work in this call (Robot: a control step), so the
  /// once-a-second configuration check waits for another.
  Status update(uint32_t nowUs, bool spare = true) {
    now_ = nowUs;
    spare_ = spare;
    const Status s = step();
    if (calPending_) {
      const Status c = cal_.poll(nowUs);  // Busy, Ok, Moved or Timeout (abortCalibration() ends it)
      if (c != Status::Busy) {
        calPending_ = false;
        // A calibration also times out while the chip is down (no samples reach it); its
        // part-filled block is then not the zero-rate update's.
        if (c == Status::Ok)
          applyCalibration();
        else
          block_.clear();
      }
    }
    return s;
  }

  /// True once samples (or packets) are being integrated.
  bool isReady() const { return state_ == State::Running; }
  ImuMode mode() const { return dmp_ ? ImuMode::Dmp : ImuMode::RawGyro; }

  /// Continuous yaw, degrees, CCW positive seen from above (three left turns read 1080).
  /// Out of line on AVR: sketches and the planner read it in many places, each a call, not a copy.
  ENCODERLESS_AVR_NOINLINE float yawDeg() const { return yaw_.yawDeg(); }
  /// Sets the current yaw (deg), e.g. 0 to take the present heading as the reference.
  void setYawDeg(float deg) { yaw_.setYawDeg(deg); }
  /// Yaw rate (bias and scale corrected), deg/s, mean over the samples of the last update() that
  /// had any (one division per call).
  float rateDps() const { return yaw_.rateDps(); }
  /// DMP mode: pitch and roll of the last packet, degrees (0.01 deg steps); 0 in raw mode.
  float pitchDeg() const { return dmp_ ? float(axisA_) * 0.01f : 0.0f; }
  float rollDeg() const { return dmp_ ? float(axisB_) * 0.01f : 0.0f; }
  /// Raw mode with fifoAllAxes: last X and Y rates (bias not removed), deg/s; 0 otherwise.
  float rateXDps() const { return dmp_ ? 0.0f : float(axisA_) * dpsPerCount_; }
  float rateYDps() const { return dmp_ ? 0.0f : float(axisB_) * dpsPerCount_; }
  /// Sensor time per sample (raw) or per DMP packet, s.
  float samplePeriodS() const { return periodS_; }

  /// Starts measuring the bias at rest (non-blocking; progress in update()). In DMP mode it waits
  /// for the DMP's start-up transient: the window is accepted only when its drift is within
  /// 0.5 deg/min (kRestSettledDps), timeout at least 60 s.
  void calibrateAtRest(uint32_t nowUs) {
    block_.clear();
    zupt_.resync();  // the block is the calibration's until it ends
    cal_.start(nowUs, periodS_);
    if (dmp_) dmp_(*this, 1, nullptr);  // DMP mode: a settled window only (requireSettled)
    calPending_ = true;
  }
  /// Busy while calibrating, then Ok, Moved (kept moving until the timeout), Timeout (no data or,
  /// in DMP mode, never settled) or Aborted; NotStarted before the first calibrateAtRest().
  Status calibrationStatus() const { return cal_.status(); }
  bool isCalibrating() const { return cal_.running(); }
  void abortCalibration() {
    cal_.abort();
    block_.clear();
    calPending_ = false;
  }
  /// Bias removed from the rate, deg/s (in DMP mode: the DMP's residual drift).
  float biasDps() const { return yaw_.biasDps(); }
  /// Sets the bias (deg/s), e.g. one stored from an earlier calibration.
  ENCODERLESS_AVR_NOINLINE void setBiasDps(float b) { yaw_.setBiasDps(b); }
  /// 1-sigma uncertainty of the last calibration as a drift, deg/min (0 unless the last
  /// calibrateAtRest() succeeded).
  float residualDriftDpm() const { return cal_.residualDriftDpm(); }

  /// The caller's word that the motors are stopped: while true and the rate is quiet, the bias
  /// follows the gyro slowly (zero-velocity update, settings kZupt*). Blocks on nothing.
  void setStationary(bool stationary) {
    // A new stop starts with an empty block: the settle block then lasts its full 0.5 s of coasting.
    if (stationary && !zupt_.stationary() && !cal_.running()) block_.clear();
    zupt_.setStationary(stationary);
  }
  bool stationary() const { return zupt_.stationary(); }
  /// Zero-velocity updates applied so far (blocks of quiet rate while stationary).
  uint32_t zeroRateUpdates() const { return zupt_.updates(); }

  /// Multiplies the corrected rate (a gyro scale calibrated later: 1/1.02 for one that reads 2 %
  /// high; negative if the chip is mounted upside down). Default 1.
  ENCODERLESS_AVR_NOINLINE void setScaleCorrection(float k) { yaw_.setScale(k); }
  float scaleCorrection() const { return yaw_.scale(); }

  /// Event counters since begin() (lostSamples is estimated from lostMs and the sample period).
  Mpu6050Counters counters() const {
    Mpu6050Counters c;
    c.samples = counts_.samples;
    c.lostMs = counts_.lostMs;
    c.lostSamples = counts_.lostMs * 8u / periodTicks_;  // 1 ms = 8 ticks of 125 us
    c.fifoResets = counts_.fifoResets;
    c.busErrors = counts_.busErrors;
    c.reinits = counts_.reinits;
    return c;
  }
  /// Last failure seen (bus status, FifoOverflow, DeviceReset...), Ok if none yet.
  Status lastError() const { return lastError_; }
  /// WHO_AM_I read by begin().
  uint8_t whoAmI() const { return whoAmI_; }
  uint8_t address() const { return addr_; }

 private:
  enum class State : uint8_t { Off, Settling, Running, DmpStart, DmpResetWait, DmpUpload, Failed };

  // The DMP code is reached only through this pointer, which beginDmp() sets: a sketch that never
  // calls beginDmp() does not instantiate (or pay flash for) the DMP loader and parser.
  // done != nullptr: read and use `take` packets; else take 0: one loading step, 1: a calibration
  // started.
  typedef Status (*DmpFn)(Mpu6050&, uint16_t take, uint16_t* done);
  static Status dmpHook(Mpu6050& m, uint16_t take, uint16_t* done) {
    if (done) return m.dmpRead(take, *done);
    if (take == 0) return m.dmpStep();
    m.cal_.requireSettled();
    return Status::Ok;
  }

  ENCODERLESS_ALWAYS_INLINE Status step() {  // update()'s
    if (state_ == State::Off) return Status::NotStarted;
    if (state_ == State::Failed) return Status::VerifyFailed;
    if (backoff_) {
      if (!due()) return lastError_;
      backoff_ = false;
    }
    if (needReinit_) return reinit();
    if (state_ == State::Settling) return settle();
    if (state_ == State::Running) return poll();
    return dmp_ ? dmp_(*this, 0, nullptr) : Status::NotStarted;
  }

  // One deadline serves the settle and reset waits, the next configuration check and the back-off.
  ENCODERLESS_AVR_NOINLINE void deadlineIn(uint32_t us) { nextUs_ = now_ + us; }
  ENCODERLESS_AVR_NOINLINE void checkConfigLater() { deadlineIn(uint32_t(cfg_.configCheckMs) * 1000u); }
  bool due() const { return reached(now_, nextUs_); }

  // --- bus access: every failure is counted and starts the back-off ---
  Status noteBus(Status s) {
    if (s == Status::Ok) {
      consecutiveFailures_ = 0;
      return s;
    }
    ++counts_.busErrors;
    lastError_ = s;
    if (consecutiveFailures_ < 255) ++consecutiveFailures_;
    const uint8_t shift = consecutiveFailures_ > 8 ? 7 : uint8_t(consecutiveFailures_ - 1);
    deadlineIn(uint32_t(1000) << shift);  // the state's own deadline is past or irrelevant
    backoff_ = true;
    if (consecutiveFailures_ >= kFailuresBeforeReinit && state_ != State::Off) needReinit_ = true;
    return s;
  }
  Status readRegs(uint8_t reg, uint8_t* buf, uint8_t len) { return noteBus(bus_.read(addr_, reg, buf, len)); }
  Status writeReg(uint8_t reg, uint8_t v) { return noteBus(bus_.write(addr_, reg, &v, 1)); }
  /// Writes n (register, value) pairs in order; stops at the first failure.
  Status writePairs(const uint8_t* pairs, uint8_t n) {
    for (uint8_t i = 0; i < n; ++i, pairs += 2) {
      const Status s = writeReg(pairs[0], pairs[1]);
      if (s != Status::Ok) return s;
    }
    return Status::Ok;
  }

  // --- start-up ---
  ENCODERLESS_ALWAYS_INLINE Status startCommon(uint32_t nowUs) {
    now_ = nowUs;
    state_ = State::Off;
    memset(&counts_, 0, sizeof(counts_));  // one call, not a store per field
    backoff_ = needReinit_ = fifoSuspect_ = havePrevYaw_ = false;
    fresh_ = true;
    consecutiveFailures_ = 0;
    yaw_.reset();
    axisA_ = axisB_ = 0;
    uint8_t id = 0;
    const Status s = bus_.read(addr_, mpu6050::kWhoAmI, &id, 1);
    if (s != Status::Ok) {
      ++counts_.busErrors;
      return lastError_ = s == Status::BusNack ? Status::NoDevice : s;
    }
    whoAmI_ = id;
    return lastError_ = cfg_.acceptUnknownIdentity || mpu6050::isKnownWhoAmI(id) ? Status::Ok : Status::WrongDevice;
  }

  ENCODERLESS_ALWAYS_INLINE uint8_t userCtrlRun() const { return uint8_t(mpu6050::kUserFifoEn | (dmp_ ? mpu6050::kUserDmpEn : 0)); }

  Status configureRaw() {
    const uint8_t dlpf = cfg_.dlpfCfg;
    const bool fast = dlpf == 0 || dlpf == 7;  // 8 kHz gyro rate without the DLPF, else 1 kHz
    const uint16_t want = cfg_.sampleRateHz == 0 ? 1 : cfg_.sampleRateHz;
    uint16_t div = uint16_t(((fast ? 8000u : 1000u) + want / 2u) / want);  // <= 40767: 16 bits do
    div = div == 0 ? 0 : div - 1;
    if (div > 255) div = 255;
    const uint8_t fsSel = mpu6050::fsSelFor(cfg_.fullScaleDps);
    setPeriod(uint16_t((1 + div) * (fast ? 1 : 8)));
    dpsPerCount_ = mpu6050::dpsPerLsb(fsSel);
    yaw_.setSampleUnit(dpsPerCount_ * periodS_, periodS_);
    itemSize_ = cfg_.fifoAllAxes ? 6 : 2;
    Status s = writeConfig(mpu6050::kClockPllZGyro, uint8_t(div), dlpf, fsSel,
                           cfg_.fifoAllAxes ? uint8_t(mpu6050::kFifoEnXg | mpu6050::kFifoEnYg | mpu6050::kFifoEnZg)
                                            : mpu6050::kFifoEnZg);
    if (s == Status::Ok) s = resetFifoCommand();
    bool intact = false;
    if (s == Status::Ok) s = configIntact(intact);
    if (s != Status::Ok) return s;
    if (!intact) return lastError_ = Status::VerifyFailed;
    state_ = State::Settling;
    deadlineIn(uint32_t(cfg_.wakeSettleMs) * 1000u);
    return Status::Ok;
  }

  /// Wakes the chip on clock `clock` with the DMP and FIFO off, then rate, filter, gyro scale,
  /// accelerometer +-2 g, no interrupts and the FIFO sources: 4 transfers (the registers are
  /// contiguous in two runs). Keeps what it wrote for configIntact().
  Status writeConfig(uint8_t clock, uint8_t div, uint8_t config, uint8_t fsSel, uint8_t fifoEn) {
    power_[1] = clock;
    rate_[0] = div;
    rate_[1] = config;
    rate_[2] = uint8_t(fsSel << 3);
    Status s = noteBus(bus_.write(addr_, mpu6050::kUserCtrl, power_, 3));  // USER_CTRL, PWR_MGMT_1, PWR_MGMT_2
    if (s == Status::Ok) s = noteBus(bus_.write(addr_, mpu6050::kSmplrtDiv, rate_, 4));  // ... ACCEL_CONFIG
    if (s == Status::Ok) s = writeReg(mpu6050::kIntEnable, 0);
    if (s == Status::Ok) s = writeReg(mpu6050::kFifoEn, fifoEn);
    return s;
  }

  /// Sample period in 125 us ticks (the 8 kHz gyro clock).
  ENCODERLESS_ALWAYS_INLINE void setPeriod(uint16_t ticks) {
    periodTicks_ = ticks;
    periodS_ = float(ticks) * 125e-6f;
    static_assert(kZuptBlockS == 0.5f, "4000 ticks of 125 us");
    halfSecond_ = uint16_t(4000u / ticks);  // zero-rate update block (kZuptBlockS)
    clock_.begin(periodUs());
  }
  ENCODERLESS_ALWAYS_INLINE uint32_t periodUs() const { return uint32_t(periodTicks_) * 125u; }

  /// Reads back power, rate, filter and scale registers and the FIFO/DMP enables (2 transfers).
  Status configIntact(bool& intact) {
    uint8_t p[2] = {0, 0}, c[3] = {0, 0, 0};
    Status s = readRegs(mpu6050::kUserCtrl, p, 2);
    if (s == Status::Ok) s = readRegs(mpu6050::kSmplrtDiv, c, 3);
    intact = (p[1] & (mpu6050::kPwrSleep | mpu6050::kPwrClockMask)) == power_[1] && c[0] == rate_[0] &&
             ((c[1] ^ rate_[1]) & 0x07) == 0 && (c[2] & 0x18) == rate_[2] &&
             (p[0] & (mpu6050::kUserFifoEn | mpu6050::kUserDmpEn)) == userCtrlRun();
    return s;
  }

  Status resetFifoCommand() { return writeReg(mpu6050::kUserCtrl, uint8_t(userCtrlRun() | mpu6050::kUserFifoReset)); }

  /// Reads (and so clears) INT_STATUS: FifoOverflow if its overflow bit was set, else Ok or a bus status.
  Status readIntStatus() {
    uint8_t st = 0;
    const Status s = readRegs(mpu6050::kIntStatus, &st, 1);
    return s == Status::Ok && (st & mpu6050::kIntFifoOverflow) ? Status::FifoOverflow : s;
  }

  ENCODERLESS_ALWAYS_INLINE Status settle() {
    if (!due()) return Status::Busy;
    Status s = readIntStatus();  // a stale overflow bit would fake one later
    if (s == Status::Ok || s == Status::FifoOverflow) s = resetFifoCommand();
    if (s != Status::Ok) return s;
    startRunning();
    return Status::NoData;
  }

  ENCODERLESS_ALWAYS_INLINE void startRunning() {
    if (fresh_) {
      lastSampleHostUs_ = now_;
      fresh_ = false;
    } else {
      fillGap(true);  // after a re-initialisation even the DMP lost its reference
    }
    state_ = State::Running;
    checkConfigLater();
    fifoEmptyNow();  // the FIFO was just reset
  }

  Status reinit() {
    needReinit_ = false;
    Status s;
    if (dmp_) {
      state_ = State::DmpStart;
      s = dmp_(*this, 0, nullptr);
    } else {
      s = configureRaw();
    }
    if (s != Status::Ok) {
      needReinit_ = true;
      if (!backoff_) {  // not a bus failure (e.g. registers did not stick): still do not hammer
        backoff_ = true;
        deadlineIn(10000u);
      }
      return s;
    }
    ++counts_.reinits;
    return lastError_ = Status::DeviceReset;
  }

  // --- DMP loading (reached only through dmp_) ---
  Status dmpStep() {
    if (state_ == State::DmpStart) return startDmpReset();
    if (state_ == State::DmpResetWait) return dmpAfterReset();
    return uploadChunk();
  }

  Status startDmpReset() {
    const Status s = writeReg(mpu6050::kPwrMgmt1, mpu6050::kPwrDeviceReset);
    if (s != Status::Ok) return s;
    state_ = State::DmpResetWait;
    deadlineIn(kDeviceResetWaitUs);
    signalResetDone_ = false;
    return Status::Ok;
  }

  Status dmpAfterReset() {
    if (!due()) return Status::Busy;
    const bool v20 = firmware_ == DmpFirmware::MotionApps20;
    if (!v20 && !signalResetDone_) {
      // 6.12 loaders reset the signal paths and wait again before configuring.
      const Status s = writeReg(mpu6050::kUserCtrl, 0x07);
      if (s != Status::Ok) return s;
      signalResetDone_ = true;
      deadlineIn(kDeviceResetWaitUs);
      return Status::Busy;
    }
    setPeriod(v20 ? uint16_t(40 * (1 + cfg_.dmpRateDivider)) : 80);
    dpsPerCount_ = mpu6050::kDmpDpsPerCount;
    itemSize_ = dmpPacketSize(firmware_);
    // 200 Hz sampling, which the DMP expects; 2.0: EXT_SYNC on TEMP_OUT_L, DLPF 42 Hz; 6.12: DLPF
    // 188 Hz; +-2000 deg/s; the DMP alone feeds the FIFO.
    const Status s = writeConfig(v20 ? mpu6050::kClockPllZGyro : mpu6050::kClockPllXGyro, 4, v20 ? 0x0B : 0x01, 3, 0);
    if (s != Status::Ok) return s;
    state_ = State::DmpUpload;
    uploadPos_ = 0;
    verifyRetry_ = false;
    return Status::Busy;
  }

  /// Writes n bytes at DMP memory address memAddr and reads them back. Sets ok = identical.
  Status writeMemory(uint16_t memAddr, const uint8_t* data, uint8_t n, bool& ok) {
    const uint8_t sel[2] = {uint8_t(memAddr >> 8), uint8_t(memAddr & 0xFF)};
    uint8_t back[mpu6050::kDmpChunkSize];
    Status s = noteBus(bus_.write(addr_, mpu6050::kBankSel, sel, 2));
    if (s == Status::Ok) s = noteBus(bus_.write(addr_, mpu6050::kMemRw, data, n));
    if (s == Status::Ok) s = noteBus(bus_.write(addr_, mpu6050::kBankSel, sel, 2));
    if (s == Status::Ok) s = readRegs(mpu6050::kMemRw, back, n);
    ok = s == Status::Ok && memcmp(back, data, n) == 0;
    return s;
  }

  Status verifyOutcome(bool ok) {
    if (ok) {
      verifyRetry_ = false;
      return Status::Ok;
    }
    if (!verifyRetry_) {
      verifyRetry_ = true;
      return Status::Busy;  // the same chunk again on the next call
    }
    state_ = State::Failed;
    return lastError_ = Status::VerifyFailed;
  }

  Status uploadChunk() {
    const uint8_t n = dmpChunkLength(uploadPos_, imageLength_);
    if (n == 0) return finishDmp();
    uint8_t chunk[mpu6050::kDmpChunkSize];
    for (uint8_t i = 0; i < n; ++i) chunk[i] = dmpImageByte(image_, uint16_t(uploadPos_ + i));
    bool ok = false;
    const Status s = writeMemory(uploadPos_, chunk, n, ok);
    if (s != Status::Ok) return s;
    const Status v = verifyOutcome(ok);
    if (v != Status::Ok) return v;
    uploadPos_ = uint16_t(uploadPos_ + n);
    return Status::Busy;
  }

  Status finishDmp() {
    const bool v20 = firmware_ == DmpFirmware::MotionApps20;
    Status s = Status::Ok;
    if (v20) {
      const uint8_t rate[2] = {0x00, cfg_.dmpRateDivider};
      bool ok = false;
      s = writeMemory(mpu6050::kDmpRateAddress20, rate, 2, ok);
      if (s != Status::Ok) return s;
      const Status v = verifyOutcome(ok);
      if (v != Status::Ok) return v;
      const uint8_t motion[4] = {2, 80, 156, 0};  // MOT_THR, MOT_DUR, ZRMOT_THR, ZRMOT_DUR as MotionApps 2.0
      s = noteBus(bus_.write(addr_, mpu6050::kMotThr, motion, 4));
    }
    const uint16_t start = dmpStartAddress(firmware_);
    const uint8_t startBytes[2] = {uint8_t(start >> 8), uint8_t(start & 0xFF)};
    if (s == Status::Ok) s = noteBus(bus_.write(addr_, mpu6050::kDmpCfg1, startBytes, 2));
    if (s == Status::Ok)
      s = writeReg(mpu6050::kUserCtrl,
                   uint8_t(mpu6050::kUserFifoEn | mpu6050::kUserDmpReset | mpu6050::kUserFifoReset));
    if (s == Status::Ok) s = resetFifoCommand();
    if (s != Status::Ok) return s;
    havePrevYaw_ = false;
    dmpGapUs_ = 0;
    startRunning();
    return Status::NoData;
  }

  // --- running ---
  ENCODERLESS_ALWAYS_INLINE uint32_t noDataUs() const {
    const uint32_t a = uint32_t(cfg_.noDataTimeoutMs) * 1000u, b = 5u * periodUs();
    return a > b ? a : b;
  }

  /// Accounts for the time since the last sample: integrated with the last rate (withRate), or,
  /// when the DMP kept running through it, left to the next packet's quaternion. Counted either way.
  ENCODERLESS_AVR_NOINLINE void fillGap(bool withRate) {
    const uint32_t gapUs = elapsedUs(now_, lastSampleHostUs_);
    lastSampleHostUs_ = now_;
    if (withRate)
      yaw_.fillGap(float(gapUs) * 1e-6f);
    else
      dmpGapUs_ += gapUs;
    counts_.lostMs += (gapUs + 500u) / 1000u;
  }

  Status resetFifo() {
    ++counts_.fifoResets;
    lastError_ = Status::FifoOverflow;
    const Status s = resetFifoCommand();
    fifoSuspect_ = s != Status::Ok;  // if so, try again next time
    if (fifoSuspect_) return s;
    fifoEmptyNow();
    fillGap(!havePrevYaw_);  // (never set in raw mode)
    return Status::FifoOverflow;
  }

  ENCODERLESS_AVR_NOINLINE void fifoEmptyNow() {
    clock_.emptyAt(now_, true);
    quietUntilUs_ = now_;
  }

  ENCODERLESS_ALWAYS_INLINE Status readCount(uint16_t& count) {
    uint8_t c[2] = {0, 0};
    const Status s = readRegs(mpu6050::kFifoCountH, c, 2);
    count = uint16_t(uint16_t(c[0]) << 8 | c[1]);
    return s;
  }

  ENCODERLESS_ALWAYS_INLINE Status poll() {  // step()'s
    // No sample can have arrived yet (clock_ knows when one comes): a busy loop does not pay a bus
    // transfer for nothing. The configuration check takes such a call, while the next sample is
    // at least a quarter period away and the caller has time to spare, so it never shares a call
    // with a data read or a control step.
    // A loop whose calls are far apart looks in the last call before that time, not in the first
    // after it, when waiting would make the read kLateUs later: the next call reads it if not.
    // (Gaps in 16 bits: one of 65.5 ms or more may read short, but such a loop finds the look's
    // time past at every call anyway.)
    const uint16_t gap = uint16_t(uint16_t(now_) - lastCallUs_);
    lastCallUs_ = uint16_t(now_);
    const uint16_t soon = gap < prevGapUs_ ? gap : prevGapUs_;  // one long call is not the loop's pace
    prevGapUs_ = gap;
    if (!reached(now_, quietUntilUs_) && (soon <= kLateUs || elapsedUs(quietUntilUs_, now_) > uint16_t(soon - kLateUs))) {
      if (spare_ && checkDue() && elapsedUs(quietUntilUs_, now_) >= (periodUs() >> 2)) {
        const Status s = checkConfig();
        if (s != Status::Ok) return s;
      }
      return Status::NoData;
    }
    if (fifoSuspect_) return resetFifo();
    Status s;
    // A loop slower than the samples never has such a call: it checks before reading once the
    // check is the no-data limit overdue.
    if (checkDue() && reached(now_, nextUs_ + noDataUs())) {
      s = checkConfig();
      if (s != Status::Ok) return s;
    }
    uint16_t count = 0;
    s = readCount(count);
    if (s != Status::Ok) return s;
    if (count == 0) {
      clock_.emptyAt(now_, false);  // then look every call until the sample comes
      quietUntilUs_ = now_;
      return elapsedUs(now_, lastSampleHostUs_) > noDataUs() ? reinit() : Status::NoData;
    }
    s = checkFifo(count);
    if (s != Status::Ok) return s;
    const uint16_t available = items(count);
    uint16_t take = items(cfg_.maxFifoBytesPerUpdate);
    if (take == 0) take = 1;
    if (take > available) take = available;
    uint16_t done = 0;
    s = dmp_ ? dmp_(*this, take, &done) : readRaw(take, done);
    if (done > 0) {
      const uint16_t left = uint16_t(available - done);
      lastSampleHostUs_ = now_ - uint32_t(left) * periodUs();
      quietUntilUs_ = clock_.read(now_, done, left == 0 && s == Status::Ok);
    }
    if (s == Status::FifoOverflow) return resetFifo();  // a DMP packet that cannot be one: misaligned
    if (s != Status::Ok) return s;
    return done > 0 ? Status::Ok : Status::NoData;
  }

  // Items (samples or packets) in n bytes, and whether n is a whole number of them: raw Z-only
  // samples, the usual case, are 2 bytes, a shift and a bit test where a division is a library call.
  ENCODERLESS_ALWAYS_INLINE uint16_t items(uint16_t n) const { return itemSize_ == 2 ? uint16_t(n >> 1) : uint16_t(n / itemSize_); }
  ENCODERLESS_ALWAYS_INLINE bool wholeItems(uint16_t n) const { return itemSize_ == 2 ? (n & 1u) == 0 : n % itemSize_ == 0; }

  ENCODERLESS_ALWAYS_INLINE bool checkDue() const { return cfg_.configCheckMs != 0 && due(); }

  // Ok while the chip keeps the configuration written; else the bus's status or reinit()'s.
  ENCODERLESS_AVR_NOINLINE Status checkConfig() {
    checkConfigLater();
    bool intact = true;
    const Status s = configIntact(intact);
    if (s != Status::Ok) return s;
    return intact ? Status::Ok : reinit();
  }

  /// A full FIFO, the INT_STATUS overflow bit, or a count that is not a whole number of items
  /// (looked at twice: the chip may have been writing one) -> FIFO reset. Ok if the FIFO can be read.
  /// On overflow the chip drops the oldest bytes and stays full, so only a count near the smallest
  /// FIFO of the family (512 bytes, MPU6500 class) can hide one: INT_STATUS is read only then, which
  /// saves a transfer on every ordinary read.
  ENCODERLESS_ALWAYS_INLINE Status checkFifo(uint16_t& count) {
    bool bad = false;
    Status s;
    if (count >= mpu6050::kFifoSizeSmall - 16) {
      s = readIntStatus();  // also clears the bit of an overflow that the count shows
      if (s != Status::Ok && s != Status::FifoOverflow) return s;
      bad = s == Status::FifoOverflow || count >= mpu6050::kFifoSize;
    }
    if (!bad && !wholeItems(count)) {
      s = readCount(count);
      if (s != Status::Ok) return s;
      bad = !wholeItems(count) || count >= mpu6050::kFifoSize;
    }
    return bad ? resetFifo() : Status::Ok;
  }

  /// Reads `take` raw samples in transfers of whole samples and integrates their sum at once.
  ENCODERLESS_ALWAYS_INLINE Status readRaw(uint16_t take, uint16_t& done) {
    const uint8_t size = itemSize_, chunk = size == 6 ? 30 : 32;
    uint16_t bytes = uint16_t(take * size);
    uint8_t buf[kMaxTransferBytes];
    int32_t sum = 0;
    Status s = Status::Ok;
    while (bytes > 0) {
      const uint8_t n = bytes > chunk ? chunk : uint8_t(bytes);
      s = readRegs(mpu6050::kFifoRw, buf, n);
      if (s != Status::Ok) {
        // A NACK moves no byte and leaves the FIFO aligned; a timeout may have moved some.
        if (s != Status::BusNack) fifoSuspect_ = true;
        break;
      }
      for (uint8_t i = 0; i < n; i = uint8_t(i + size)) {
        sum += rawSample(buf + i);
        ++done;
      }
      bytes = uint16_t(bytes - n);
    }
    if (done > 0) {
      // (One sample is the usual read in a fast loop.)
      if (done == 1) yaw_.addSample(sum);
      else yaw_.addDelta(float(sum) * dpsPerCount_ * periodS_, float(done) * periodS_);
      counts_.samples += done;
    }
    return s;
  }

  /// DMP mode: reads `take` packets (they straddle transfers) and uses each. FifoOverflow if one is
  /// not a valid packet.
  Status dmpRead(uint16_t take, uint16_t& done) {
    const uint8_t size = itemSize_;
    uint16_t bytes = uint16_t(take * size);
    uint8_t buf[kMaxTransferBytes], item[mpu6050::kDmpPacketSize20];
    uint8_t pos = 0;
    while (bytes > 0) {
      const uint8_t n = bytes > kMaxTransferBytes ? kMaxTransferBytes : uint8_t(bytes);
      const Status s = readRegs(mpu6050::kFifoRw, buf, n);
      if (s != Status::Ok) {
        // A NACK before any byte of a packet moved leaves the FIFO aligned; anything else may not.
        if (pos != 0 || s != Status::BusNack) fifoSuspect_ = true;
        return s;
      }
      for (uint8_t i = 0; i < n; ++i) {
        item[pos++] = buf[i];
        if (pos < size) continue;
        pos = 0;
        if (dmpPacket(item) != Status::Ok) return Status::FifoOverflow;
        ++done;
      }
      bytes = uint16_t(bytes - n);
    }
    return Status::Ok;
  }

  /// One raw FIFO sample (Z, or X Y Z): its Z counts; feeds the calibration or the zero-rate update.
  ENCODERLESS_ALWAYS_INLINE int16_t rawSample(const uint8_t* p) {
    if (itemSize_ == 6) {
      axisA_ = mpu6050::be16(p);
      axisB_ = mpu6050::be16(p + 2);
      p += 4;
    }
    const int16_t z = mpu6050::be16(p);
    restSample(z);
    return z;
  }

  /// One rate sample in counts for whichever bias estimate runs (at most one does): summed in the
  /// block, whose statistics go to the calibration (a segment) or the zero-rate update when full.
  ENCODERLESS_ALWAYS_INLINE void restSample(int16_t counts) {
    const bool cal = cal_.running();
    if (!cal && !zupt_.stationary()) return;
    block_.add(counts);
    if (block_.n < (cal ? cal_.segmentSamples() : halfSecond_)) return;
    float mean, var;
    block_.stats(dpsPerCount_, mean, var);
    block_.clear();
    if (cal) {
      cal_.addSegment(mean, var);
    } else {
      float b = yaw_.biasDps();
      if (zupt_.addBlock(mean, var, b)) yaw_.setBiasDps(b);
    }
  }

  /// One DMP packet; FifoOverflow if it cannot be a valid packet (misaligned).
  Status dmpPacket(const uint8_t* p) {
    Quaternion q;
    if (!parseDmpQuaternion(p, q)) return Status::FifoOverflow;
    const float yaw = quaternionYawDeg(q);
    axisA_ = int16_t(quaternionPitchDeg(q) * 100.0f);
    axisB_ = int16_t(quaternionRollDeg(q) * 100.0f);
    if (!havePrevYaw_) {  // first packet after the DMP (re)started: only a reference
      havePrevYaw_ = true;
      prevYawDeg_ = yaw;
      return Status::Ok;
    }
    float delta = wrapDeg180(yaw - prevYawDeg_);
    prevYawDeg_ = yaw;
    ++counts_.samples;
    if (dmpGapUs_ > 0) {
      // Packets were lost: the rotation since the last one may exceed half a turn; the last rate
      // over the lost time picks the turn count.
      const float dt = float(dmpGapUs_) * 1e-6f + periodS_;
      const float predicted = yaw_.rateDps() * dt;
      delta = predicted + wrapDeg180(delta - predicted);
      dmpGapUs_ = 0;
      yaw_.addDelta(delta, dt);
      return Status::Ok;
    }
    float c = delta / (periodS_ * mpu6050::kDmpDpsPerCount);
    if (c > 32767.0f) c = 32767.0f;
    if (c < -32767.0f) c = -32767.0f;
    restSample(int16_t(c));
    cal_.checkSettled();
    yaw_.addDelta(delta, periodS_);
    return Status::Ok;
  }

  ENCODERLESS_ALWAYS_INLINE void applyCalibration() {
    // The accepted window was integrated with the old bias while the robot was still: take that
    // error back out of the yaw.
    const float bias = cal_.biasDps();
    yaw_.adjust(-(bias - yaw_.biasDps()) * float(cal_.windowSamples()) * periodS_ * yaw_.scale());
    yaw_.setBiasDps(bias);
  }

  // Order matters on the AVR: members within 64 bytes of the start are one instruction away
  // (ldd/std), the rest need pointer arithmetic at every use. The per-update ones come first.
  Bus& bus_;
  uint8_t addr_;
  State state_ = State::Off;
  Status lastError_ = Status::Ok;
  uint8_t itemSize_ = 2;
  uint8_t consecutiveFailures_ = 0;
  bool backoff_ = false, needReinit_ = false, fifoSuspect_ = false, fresh_ = true;
  bool havePrevYaw_ = false, signalResetDone_ = false, verifyRetry_ = false, calPending_ = false, spare_ = true;
  uint32_t now_ = 0;
  uint32_t nextUs_ = 0;  // deadline of the state: settle or reset wait, next config check, or back-off end
  uint32_t lastSampleHostUs_ = 0;
  uint32_t quietUntilUs_ = 0;  // no look at the FIFO before this (poll() skips the bus)
  uint16_t lastCallUs_ = 0;    // the previous poll's time (low 16 bits)
  uint16_t prevGapUs_ = 0;     // the gap before it (us)
  SampleClock clock_;  // when the next sample comes
  float dpsPerCount_ = 1.0f / 65.5f;
  float periodS_ = 0.005f;
  uint16_t periodTicks_ = 40;
  uint16_t halfSecond_ = 100;  // samples per kZuptBlockS
  YawIntegrator yaw_;
  RateBlock block_;  // shared by the calibration and the zero-velocity update (never both at once)
  ZeroRateUpdate zupt_;
  Mpu6050Config cfg_;
  RestCalibration cal_;
  struct Counts {  // Mpu6050Counters without what counters() derives
    uint32_t samples, lostMs;
    uint16_t fifoResets, busErrors, reinits;
  } counts_ = {0, 0, 0, 0, 0};
  uint8_t power_[3] = {0, 0, 0};    // USER_CTRL 0, PWR_MGMT_1 clock, PWR_MGMT_2 0 as written
  uint8_t rate_[4] = {0, 0, 0, 0};  // SMPLRT_DIV, CONFIG, GYRO_CONFIG, ACCEL_CONFIG 0 as written
  uint8_t whoAmI_ = 0;
  int16_t axisA_ = 0, axisB_ = 0;  // raw mode: X and Y counts; DMP mode: pitch and roll, 0.01 deg
  DmpFn dmp_ = nullptr;
  // DMP mode only
  const uint8_t* image_ = nullptr;
  uint16_t imageLength_ = 0;
  uint16_t uploadPos_ = 0;
  DmpFirmware firmware_ = DmpFirmware::MotionApps20;
  float prevYawDeg_ = 0.0f;
  uint32_t dmpGapUs_ = 0;  // host time of lost packets not yet in the yaw
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_MPU6050_H
