// MPU6050 register-level model; see mpu6050_model.h for the behaviour it promises.
#include "models/mpu6050_model.h"

#include <algorithm>
#include <cmath>

namespace sim {

namespace {

constexpr uint8_t kSelfTestOffs = 0x13;  // XG_OFFS_USRH
constexpr uint8_t kSmplrtDiv = 0x19;
constexpr uint8_t kConfig = 0x1A;
constexpr uint8_t kGyroConfig = 0x1B;
constexpr uint8_t kAccelConfig = 0x1C;
constexpr uint8_t kFifoEn = 0x23;
constexpr uint8_t kIntStatus = 0x3A;
constexpr uint8_t kAccelOut = 0x3B;
constexpr uint8_t kUserCtrl = 0x6A;
constexpr uint8_t kPwrMgmt1 = 0x6B;
constexpr uint8_t kBankSel = 0x6D;
constexpr uint8_t kMemStartAddr = 0x6E;
constexpr uint8_t kMemRw = 0x6F;
constexpr uint8_t kFifoCountH = 0x72;
constexpr uint8_t kFifoCountL = 0x73;
constexpr uint8_t kFifoRw = 0x74;
constexpr uint8_t kWhoAmI = 0x75;

constexpr double kPi = 3.14159265358979323846;

// Datasheet DLPF table (gyro): bandwidth Hz, group delay ms, per DLPF_CFG.
constexpr double kDlpfBwHz[8] = {256, 188, 98, 42, 20, 10, 5, 256};
constexpr double kDlpfDelayMs[8] = {0.98, 1.9, 2.8, 4.8, 8.3, 13.4, 18.6, 0.98};

int16_t clampToInt16(double v) {
  const double r = std::round(v);
  if (r > 32767.0) return 32767;
  if (r < -32768.0) return -32768;
  return int16_t(r);
}

void put16(uint8_t* p, int16_t v) {
  p[0] = uint8_t(uint16_t(v) >> 8);
  p[1] = uint8_t(uint16_t(v));
}

void put32(uint8_t* p, int32_t v) {
  const uint32_t u = uint32_t(v);
  p[0] = uint8_t(u >> 24);
  p[1] = uint8_t(u >> 16);
  p[2] = uint8_t(u >> 8);
  p[3] = uint8_t(u);
}

// q <- q * exp(omega * dt / 2), omega in rad/s in the body frame.
void integrateQuat(double* q, const double* omegaRad, double dtS) {
  const double wx = omegaRad[0] * dtS, wy = omegaRad[1] * dtS, wz = omegaRad[2] * dtS;
  const double angle = std::sqrt(wx * wx + wy * wy + wz * wz);
  double dq[4];
  if (angle < 1e-12) {
    dq[0] = 1;
    dq[1] = wx / 2;
    dq[2] = wy / 2;
    dq[3] = wz / 2;
  } else {
    const double s = std::sin(angle / 2) / angle;
    dq[0] = std::cos(angle / 2);
    dq[1] = wx * s;
    dq[2] = wy * s;
    dq[3] = wz * s;
  }
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  q[0] = w * dq[0] - x * dq[1] - y * dq[2] - z * dq[3];
  q[1] = w * dq[1] + x * dq[0] + y * dq[3] - z * dq[2];
  q[2] = w * dq[2] - x * dq[3] + y * dq[0] + z * dq[1];
  q[3] = w * dq[3] + x * dq[2] - y * dq[1] + z * dq[0];
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) q[i] /= n;
}

}  // namespace

Mpu6050Model::Mpu6050Model(const Mpu6050Params& p) : p_(p), rng_(p.seed), mem_(kDmpMemorySize, 0) {
  for (int i = 0; i < 3; ++i) bias_[i] = p_.biasDps[i];
  powerOnReset();
  resets_ = 0;
}

void Mpu6050Model::setTrueRatesDps(double x, double y, double z) {
  trueRate_[0] = x;
  trueRate_[1] = y;
  trueRate_[2] = z;
}

double Mpu6050Model::gyroRateHz() const {
  const uint8_t dlpf = regs_[kConfig] & 0x07;
  return (dlpf == 0 || dlpf == 7) ? 8000.0 : 1000.0;
}

double Mpu6050Model::clockFactor() const {
  const uint8_t clksel = regs_[kPwrMgmt1] & 0x07;
  return 1.0 + p_.clockError + (clksel == 0 ? p_.internalOscError : 0.0);
}

double Mpu6050Model::sampleRateHz() const { return gyroRateHz() / (1.0 + regs_[kSmplrtDiv]); }

double Mpu6050Model::lsbPerDps() const {
  static const double kLsb[4] = {131.0, 65.5, 32.8, 16.4};
  return kLsb[(regs_[kGyroConfig] >> 3) & 0x03];
}

double Mpu6050Model::lsbPerG() const {
  static const double kLsb[4] = {16384.0, 8192.0, 4096.0, 2048.0};
  return kLsb[(regs_[kAccelConfig] >> 3) & 0x03];
}

void Mpu6050Model::advanceUs(uint32_t dtUs) {
  const double dtS = dtUs * 1e-6;
  // True attitude and yaw (the world's truth, independent of the chip's state).
  const double omega[3] = {trueRate_[0] * kPi / 180, trueRate_[1] * kPi / 180, trueRate_[2] * kPi / 180};
  integrateQuat(trueQ_, omega, dtS);
  trueYawDeg_ += trueRate_[2] * dtS;
  nowUs_ += dtUs;
  if (asleep()) {
    // The physical bias keeps wandering while no samples are taken.
    const double step = p_.biasDriftDpsPerSqrtS * std::sqrt(dtS);
    for (int i = 0; i < 3; ++i) bias_[i] += step * norm_(rng_);
    tickAccUs_ = 0;
    return;
  }
  const double tickUs = 1e6 / (gyroRateHz() * clockFactor());
  tickAccUs_ += dtUs;
  while (tickAccUs_ >= tickUs) {
    tickAccUs_ -= tickUs;
    internalTick(tickUs * 1e-6);
  }
}

// With Mpu6050Params::randomPhase: the chip's clock runs free of the host's, so where its sample
// period starts (after a wake or a new divider) is arbitrary, not on the simulator's grid. On the
// grid every run on every seed sees the same phase between the gyro's samples, the control steps
// and the servo frames.
void Mpu6050Model::randomSamplePhase() {
  if (!p_.randomPhase) return;
  const double u = std::uniform_real_distribution<double>(0.0, 1.0 + regs_[kSmplrtDiv])(rng_);
  tickCount_ = uint32_t(u);
  const double tickUs = 1e6 / (gyroRateHz() * clockFactor());
  tickAccUs_ = (u - double(tickCount_)) * tickUs;
}

void Mpu6050Model::dlpfChanged() {
  const uint8_t cfg = regs_[kConfig] & 0x07;
  const double rate = gyroRateHz();
  const double delayS = kDlpfDelayMs[cfg] * 1e-3;
  const double tau = std::min(1.0 / (2 * kPi * kDlpfBwHz[cfg]), delayS);
  dlpfAlpha_ = 1.0 - std::exp(-1.0 / (rate * tau));
  dlpfDelay_ = unsigned(std::lround((delayS - tau) * rate));
  if (dlpfDelay_ > 15) dlpfDelay_ = 15;
}

void Mpu6050Model::internalTick(double tickS) {
  const double rate = gyroRateHz();
  const double sigma = p_.noiseDensityDpsPerSqrtHz * std::sqrt(rate / 2.0);
  const double walk = p_.biasDriftDpsPerSqrtS * std::sqrt(tickS);
  const double sinceWakeS = double(nowUs_ - wakeUs_) * 1e-6;
  const double wake = p_.wakeOffsetDps * std::exp(-sinceWakeS / p_.wakeSettleTauS);
  for (int i = 0; i < 3; ++i) {
    bias_[i] += walk * norm_(rng_);
    const int16_t offs = int16_t(regs_[kSelfTestOffs + 2 * i] << 8 | regs_[kSelfTestOffs + 2 * i + 1]);
    const double x = trueRate_[i] * (1.0 + p_.sensitivityError) + bias_[i] + wake + offs / 32.8 +
                     sigma * norm_(rng_);
    // Pure delay, then the one-pole.
    double& slot = delayLine_[i][delayPos_];
    const double delayed = dlpfDelay_ == 0 ? x : delayLine_[i][(delayPos_ + 16 - dlpfDelay_) & 15];
    slot = x;
    if (!filterPrimed_) filtered_[i] = delayed;
    filtered_[i] += dlpfAlpha_ * (delayed - filtered_[i]);
  }
  filterPrimed_ = true;
  delayPos_ = (delayPos_ + 1) & 15;
  ++tickCount_;
  if (tickCount_ >= 1u + regs_[kSmplrtDiv]) {
    tickCount_ = 0;
    takeSample();
  }
}

void Mpu6050Model::takeSample() {
  ++samples_;
  const double lsb = lsbPerDps();
  for (int i = 0; i < 3; ++i) gyroRaw_[i] = clampToInt16(filtered_[i] * lsb);
  // Gravity in the body frame: R^T * (0, 0, 1).
  const double w = trueQ_[0], x = trueQ_[1], y = trueQ_[2], z = trueQ_[3];
  const double g[3] = {2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z};
  for (int i = 0; i < 3; ++i) accelRaw_[i] = clampToInt16((g[i] + p_.accelNoiseG * norm_(rng_)) * lsbPerG());
  const int16_t temp = int16_t((25.0 - 36.53) * 340.0);
  uint8_t out[14];
  for (int i = 0; i < 3; ++i) put16(out + 2 * i, accelRaw_[i]);
  put16(out + 6, temp);
  for (int i = 0; i < 3; ++i) put16(out + 8 + 2 * i, gyroRaw_[i]);
  for (int i = 0; i < 14; ++i) regs_[kAccelOut + i] = out[i];
  regs_[kIntStatus] |= 0x01;  // DATA_RDY

  if (regs_[kUserCtrl] & 0x40) {
    const uint8_t en = regs_[kFifoEn];
    if (en & 0x08)
      for (int i = 0; i < 6; ++i) pushFifo(out[i]);
    if (en & 0x80) {
      pushFifo(out[6]);
      pushFifo(out[7]);
    }
    for (int axis = 0; axis < 3; ++axis)
      if (en & (0x40 >> axis)) {
        pushFifo(out[8 + 2 * axis]);
        pushFifo(out[9 + 2 * axis]);
      }
  }
  if (dmpRunning()) dmpStep();
}

void Mpu6050Model::pushFifo(uint8_t b) {
  if (fifo_.size() >= kFifoSize) {
    fifo_.pop_front();
    ++overflows_;
    regs_[kIntStatus] |= 0x10;  // FIFO_OFLOW
  }
  fifo_.push_back(b);
}

bool Mpu6050Model::dmpRunning() const {
  const uint16_t start = dmpStart();
  return (regs_[kUserCtrl] & 0x80) && !asleep() && uploadedBytes_ >= kMinUploadBytes &&
         (start == 0x0300 || start == 0x0400);
}

double Mpu6050Model::dmpYawErrorRateDps() const {
  const double residual = p_.dmpResidualDpm / 60.0;
  if (!p_.dmpTransient) return residual;
  const double t = dmpRunS_;
  if (t < p_.dmpSettleStartS) return p_.dmpInitialErrorDps;
  const double step = std::max(p_.dmpSettleStepS, 1e-9);
  if (t < p_.dmpSettleStartS + step) {
    const double f = (t - p_.dmpSettleStartS) / step;
    return p_.dmpInitialErrorDps + f * (p_.dmpEarlyErrorDps - p_.dmpInitialErrorDps);
  }
  const double since = t - p_.dmpSettleStartS - step;
  return residual + (p_.dmpEarlyErrorDps - residual) * std::exp(-since / std::max(p_.dmpSettleTauS, 1e-9));
}

void Mpu6050Model::resetDmp() {
  dmpQ_[0] = 1;
  dmpQ_[1] = dmpQ_[2] = dmpQ_[3] = 0;
  dmpRunS_ = 0;
  dmpSampleCount_ = 0;
  dmpBiasZ_ = bias_[2] - dmpYawErrorRateDps();
}

void Mpu6050Model::dmpStep() {
  // The DMP believes the nominal sample period (it knows nothing of the clock error).
  const double dtS = 1.0 / sampleRateHz();
  const bool still = std::fabs(trueRate_[0]) < p_.dmpStillThresholdDps &&
                     std::fabs(trueRate_[1]) < p_.dmpStillThresholdDps &&
                     std::fabs(trueRate_[2]) < p_.dmpStillThresholdDps;
  if (still) dmpBiasZ_ = bias_[2] - dmpYawErrorRateDps();
  const double lsb = lsbPerDps();
  const double omega[3] = {(gyroRaw_[0] / lsb - bias_[0]) * kPi / 180, (gyroRaw_[1] / lsb - bias_[1]) * kPi / 180,
                           (gyroRaw_[2] / lsb - dmpBiasZ_) * kPi / 180};
  integrateQuat(dmpQ_, omega, dtS);
  dmpRunS_ += dtS;
  ++dmpSampleCount_;
  const bool v612 = dmpStart() == 0x0400;
  const uint32_t every = v612 ? 2u : 1u + (uint32_t(mem_[0x216]) << 8 | mem_[0x217]);
  if (dmpSampleCount_ % every == 0) emitDmpPacket();
}

void Mpu6050Model::emitDmpPacket() {
  ++dmpPackets_;
  regs_[kIntStatus] |= 0x02;  // DMP_INT
  if (!(regs_[kUserCtrl] & 0x40)) return;
  const bool v612 = dmpStart() == 0x0400;
  uint8_t pkt[42] = {};
  for (int i = 0; i < 4; ++i) {
    const double v = std::max(-1.0, std::min(1.0, dmpQ_[i]));
    put32(pkt + 4 * i, int32_t(std::llround(v * 1073741823.0)));
  }
  if (v612) {
    const double scale = 16384.0 / lsbPerG();
    for (int i = 0; i < 3; ++i) put16(pkt + 16 + 2 * i, clampToInt16(accelRaw_[i] * scale));
    for (int i = 0; i < 3; ++i) put16(pkt + 22 + 2 * i, gyroRaw_[i]);
    for (int i = 0; i < 28; ++i) pushFifo(pkt[i]);
  } else {
    const double scale = 8192.0 / lsbPerG();
    for (int i = 0; i < 3; ++i) put32(pkt + 16 + 4 * i, int32_t(uint32_t(uint16_t(gyroRaw_[i])) << 16));
    for (int i = 0; i < 3; ++i)
      put32(pkt + 28 + 4 * i, int32_t(uint32_t(uint16_t(clampToInt16(accelRaw_[i] * scale))) << 16));
    for (int i = 0; i < 42; ++i) pushFifo(pkt[i]);
  }
}

void Mpu6050Model::powerOnReset() {
  ++resets_;
  std::fill(std::begin(regs_), std::end(regs_), uint8_t(0));
  regs_[kPwrMgmt1] = 0x40;
  fifo_.clear();
  lastFifoByte_ = 0;
  std::fill(mem_.begin(), mem_.end(), uint8_t(0));
  uploadedBytes_ = 0;
  tickCount_ = 0;
  filterPrimed_ = false;
  dlpfChanged();
  resetDmp();
}

void Mpu6050Model::injectChipReset() { powerOnReset(); }
void Mpu6050Model::injectSleep() { regs_[kPwrMgmt1] |= 0x40; }

void Mpu6050Model::injectFifoOverflow() {
  while (fifo_.size() < kFifoSize) pushFifo(0);
  pushFifo(0);  // one more: the oldest byte goes and the overflow bit is set
}

void Mpu6050Model::injectFifoGarbage(uint16_t n) {
  for (uint16_t i = 0; i < n; ++i) pushFifo(0xA5);
}

uint8_t Mpu6050Model::memAccess(bool write, uint8_t v) {
  const uint8_t bank = regs_[kBankSel] & 0x1F;
  const uint8_t addr = regs_[kMemStartAddr];
  uint8_t out = 0;
  if (bank < kDmpMemorySize / 256) {
    uint8_t& cell = mem_[size_t(bank) * 256 + addr];
    if (write) {
      cell = v;
      ++uploadedBytes_;
    }
    out = cell;
  }
  regs_[kMemStartAddr] = uint8_t(addr + 1);
  if (addr == 0xFF) regs_[kBankSel] = uint8_t((regs_[kBankSel] & 0xE0) | ((bank + 1) & 0x1F));
  return out;
}

void Mpu6050Model::writeRegister(uint8_t r, uint8_t v) {
  switch (r) {
    case kPwrMgmt1: {
      if (v & 0x80) {
        powerOnReset();
        return;
      }
      const bool wasAsleep = asleep();
      regs_[r] = v;
      if (wasAsleep && !asleep()) {
        wakeUs_ = nowUs_;
        filterPrimed_ = false;
        randomSamplePhase();
      }
      return;
    }
    case kSmplrtDiv:
      regs_[r] = v;
      randomSamplePhase();
      return;
    case kUserCtrl: {
      if (v & 0x04) fifo_.clear();
      if (v & 0x08) resetDmp();
      if (v & 0x01)
        for (int i = 0; i < 14; ++i) regs_[kAccelOut + i] = 0;
      const bool dmpWasOn = regs_[r] & 0x80;
      regs_[r] = uint8_t(v & 0xF0);
      if (!dmpWasOn && (v & 0x80)) resetDmp();
      return;
    }
    case kConfig:
      regs_[r] = v;
      dlpfChanged();
      return;
    case kMemRw:
      memAccess(true, v);
      return;
    case kFifoRw:
      pushFifo(v);
      return;
    case kIntStatus:
    case kFifoCountH:
    case kFifoCountL:
    case kWhoAmI:
      return;  // read-only
    default:
      if (r >= kAccelOut && r <= 0x60) return;  // sensor and external-sensor outputs: read-only
      regs_[r] = v;
  }
}

void Mpu6050Model::selectRegister(uint8_t reg) {
  ptr_ = uint8_t(reg & 0x7F);
  countLatched_ = false;
}

void Mpu6050Model::writeByte(uint8_t value) {
  const uint8_t r = ptr_;
  writeRegister(r, value);
  if (r != kMemRw && r != kFifoRw) ptr_ = uint8_t((ptr_ + 1) & 0x7F);
}

uint8_t Mpu6050Model::readByte() {
  const uint8_t r = ptr_;
  uint8_t v;
  switch (r) {
    case kIntStatus:
      v = regs_[r];
      regs_[r] = 0;
      break;
    case kFifoCountH: {
      const uint16_t n = uint16_t(fifo_.size());
      latchedCountL_ = uint8_t(n);
      countLatched_ = true;
      v = uint8_t(n >> 8);
      break;
    }
    case kFifoCountL:
      // Right after a read of H (same burst) the low byte latched with it, else the current one.
      v = countLatched_ ? latchedCountL_ : uint8_t(fifo_.size());
      countLatched_ = false;
      break;
    case kFifoRw:
      if (!fifo_.empty()) {
        lastFifoByte_ = fifo_.front();
        fifo_.pop_front();
      }
      v = lastFifoByte_;
      break;
    case kMemRw:
      v = memAccess(false, 0);
      break;
    case kWhoAmI:
      v = p_.whoAmI;
      break;
    default:
      v = regs_[r];
  }
  if (r != kMemRw && r != kFifoRw) ptr_ = uint8_t((ptr_ + 1) & 0x7F);
  return v;
}

}  // namespace sim
