// Register-level model of an InvenSense MPU6050 on the simulated I2C bus: the registers the
// library touches, a 1024-byte FIFO fed at the sample rate, a gyro with bias, bias random walk,
// white noise, sensitivity error and quantisation, and a stand-in for the DMP that emits
// MotionApps 2.0 (42-byte) or 6.12 (28-byte) quaternion packets with the start-up bias transient
// seen on the real GNBot robots. No DMP firmware is modelled: any non-empty upload "runs".
// Host-only (C++17, standard library allowed).
#ifndef ENCODERLESS_SIM_MODELS_MPU6050_MODEL_H
#define ENCODERLESS_SIM_MODELS_MPU6050_MODEL_H

#include <stdint.h>

#include <deque>
#include <random>
#include <vector>

#include "fakes/fake_i2c_bus.h"

namespace sim {

struct Mpu6050Params {
  uint8_t address = 0x68;            // 7-bit bus address: 0x68 (AD0 low) or 0x69
  uint8_t whoAmI = 0x68;             // clones report other values (0x98, 0x70, 0x71, ...)
  double biasDps[3] = {0, 0, 0};     // initial zero-rate offset per axis, deg/s, up to +-20
  double biasDriftDpsPerSqrtS = 0.0005;  // bias random walk, deg/s per sqrt(s)
  double noiseDensityDpsPerSqrtHz = 0.005;  // gyro white noise (datasheet: 0.005 deg/s/sqrt(Hz))
  double sensitivityError = 0.0;     // fraction: 0.02 = reads 2 % high (all axes)
  double accelNoiseG = 0.002;        // accel white noise per sample, g (gravity on +Z at rest)
  bool dmpTransient = true;          // DMP start-up self-calibration transient (real robots)
  // DMP transient shape, fitted to extras/data/gnbot/gyro_static_drift_*.csv: the DMP starts with a
  // yaw-rate error of dmpInitialErrorDps that stays until dmpSettleStartS, then decays to
  // dmpResidualDpm (deg/min) by dmpSettleEndS.
  double dmpInitialErrorDps = 3.5;
  double dmpSettleStartS = 18.0;
  double dmpSettleEndS = 23.0;
  double dmpResidualDpm = 0.2;
  uint32_t seed = 1;
};

class Mpu6050Model : public encoderless::fakes::I2cDeviceModel {
 public:
  explicit Mpu6050Model(const Mpu6050Params& p = Mpu6050Params());

  /// True body rates, deg/s; z = yaw rate, CCW positive seen from above (Z up).
  void setTrueRatesDps(double x, double y, double z);
  /// Simulate dtUs of time: gyro samples at the internal rate, FIFO writes at the sample rate,
  /// DMP packets at the DMP output rate.
  void advanceUs(uint32_t dtUs);

  // --- fault injection (behind the driver's back) ---
  void injectChipReset();        // power-on reset: registers to defaults (asleep), FIFO and DMP lost
  void injectSleep();            // sets PWR_MGMT_1 SLEEP: no new samples
  void injectFifoOverflow();     // fills the FIFO to 1024 bytes and sets the overflow bit
  void injectFifoGarbage(uint8_t n);  // pushes n stray bytes (misalignment)

  // --- inspection for tests ---
  const Mpu6050Params& params() const { return p_; }
  double trueBiasDps(int axis) const { return bias_[axis]; }
  double trueYawDeg() const { return trueYawDeg_; }   // integrated true z rate
  uint16_t fifoCount() const { return uint16_t(fifo_.size()); }
  bool asleep() const { return (regs_[0x6B] & 0x40) != 0; }
  bool dmpRunning() const;
  uint32_t fifoOverflows() const { return overflows_; }
  uint64_t nowUs() const { return nowUs_; }
  uint8_t reg(uint8_t r) const { return regs_[r]; }
  const std::vector<uint8_t>& dmpMemory() const { return mem_; }

  // I2cDeviceModel
  void selectRegister(uint8_t reg) override;
  void writeByte(uint8_t value) override;
  uint8_t readByte() override;

 private:
  void powerOnReset();
  void writeRegister(uint8_t r, uint8_t v);
  void gyroSample(double dtS);
  void pushFifo(const uint8_t* b, size_t n);
  void emitFifoSample();
  void emitDmpPacket();
  double internalRateHz() const;
  double sampleRateHz() const;
  double lsbPerDps() const;

  Mpu6050Params p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> norm_{0.0, 1.0};
  uint8_t regs_[128] = {};
  uint8_t ptr_ = 0;
  std::deque<uint8_t> fifo_;
  std::vector<uint8_t> mem_;       // DMP memory, 8 banks x 256 bytes (MPU6050: 3 KB used)
  bool uploaded_ = false;
  double trueRate_[3] = {0, 0, 0};
  double bias_[3] = {0, 0, 0};
  double filtered_[3] = {0, 0, 0};  // DLPF state (first-order stand-in with the group delay)
  int16_t gyroRaw_[3] = {0, 0, 0};
  int16_t accelRaw_[3] = {0, 0, 0};
  uint64_t nowUs_ = 0;
  double sampleAccUs_ = 0, internalAccUs_ = 0, dmpAccUs_ = 0;
  double trueYawDeg_ = 0;
  // DMP state
  double dmpQuat_[4] = {1, 0, 0, 0};
  double dmpRunS_ = 0;
  uint32_t overflows_ = 0;
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_MODELS_MPU6050_MODEL_H
