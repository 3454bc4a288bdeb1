// Register-level model of an InvenSense MPU6050 on the simulated I2C bus: the registers the
// library touches, a 1024-byte FIFO fed at the sample rate, a gyro with bias, bias random walk,
// white noise, sensitivity error, DLPF (bandwidth and group delay) and quantisation, an
// accelerometer that sees gravity, and a stand-in for the DMP that emits MotionApps 2.0 (42-byte)
// or 6.12 (28-byte) quaternion packets with the start-up bias transient seen on the real GNBot
// robots. No DMP firmware is modelled or needed: any non-empty upload "runs".
// Host-only (C++17, standard library allowed).
//
// Behaviour, register by register (addresses in mpu6050 register map order):
//   0x13-0x18 XG/YG/ZG_OFFS_USR  int16 offsets, 1 LSB = 1/32.8 deg/s, subtracted from the output
//   0x19 SMPLRT_DIV   sample rate = gyro rate / (1 + div); gyro rate 8 kHz for DLPF_CFG 0 or 7,
//                     else 1 kHz (scaled by the clock error; see Mpu6050Params)
//   0x1A CONFIG       DLPF_CFG [2:0]: one-pole low-pass + pure delay matching the datasheet's
//                     bandwidth and group delay (0: 256 Hz/0.98 ms ... 6: 5 Hz/18.6 ms; where the
//                     one-pole alone is slower than the delay, the delay wins and the bandwidth is lower)
//   0x1B GYRO_CONFIG  FS_SEL [4:3] -> 131 / 65.5 / 32.8 / 16.4 LSB per deg/s
//   0x1C ACCEL_CONFIG AFS_SEL [4:3] -> 16384 / 8192 / 4096 / 2048 LSB per g
//   0x23 FIFO_EN      TEMP 7, XG 6, YG 5, ZG 4, ACCEL 3 (written in register order per sample)
//   0x3A INT_STATUS   FIFO_OFLOW 4, DMP_INT 1, DATA_RDY 0; cleared when read
//   0x3B-0x48         accel, temperature (25 C), gyro outputs, big-endian, updated per sample
//   0x6A USER_CTRL    DMP_EN 7, FIFO_EN 6, DMP_RESET 3, FIFO_RESET 2, SIG_COND_RESET 0 (self-clearing)
//   0x6B PWR_MGMT_1   DEVICE_RESET 7 (all registers, FIFO and DMP memory lost; reads 0x40 after),
//                     SLEEP 6 (no samples), CLKSEL [2:0] (0 = internal oscillator, less accurate)
//   0x6D BANK_SEL, 0x6E MEM_START_ADDR, 0x6F MEM_R_W: 16 banks x 256 bytes of DMP memory; MEM_R_W
//                     reads and writes auto-increment the address, crossing into the next bank
//   0x70/0x71 DMP_CFG_1/2  program start address (0x0300 -> MotionApps 2.0, 0x0400 -> 6.12)
//   0x72/0x73 FIFO_COUNT   read H first (H latches L); 0x74 FIFO_R_W pops (empty: last byte again)
//   0x75 WHO_AM_I     Mpu6050Params::whoAmI
// Register pointer auto-increments after each byte except at MEM_R_W and FIFO_R_W (streaming).
//
// DMP stand-in: runs while DMP_EN is set, the chip is awake, at least kMinUploadBytes were written
// through MEM_R_W since the last reset and the start address is 0x0300 or 0x0400. It integrates the quantised gyro
// (at the nominal sample period, as the real DMP does) minus its own bias estimate; that estimate is
// the true bias minus a yaw-rate error that follows the transient measured on the GNBot robots
// (gyro_static_drift_{1,2,3}.csv). Pitch and roll carry no error (the real DMP fuses the accel).
// Packets: MotionApps 2.0 every (1 + div) samples, div = 16-bit big-endian word at bank 2 offset
// 0x16 (with SMPLRT_DIV = 4: 200 / (1 + div) Hz); 6.12 every 2 samples (100 Hz at 200 Hz sampling).
//   2.0  (42 bytes): quaternion w,x,y,z int32 Q30 at 0..15; gyro x,y,z int32 (raw << 16) at
//        16..27; accel x,y,z int32 (8192 LSB/g << 16) at 28..39; 40..41 zero.
//   6.12 (28 bytes): quaternion int32 Q30 at 0..15; accel int16 (16384 LSB/g) at 16..21; gyro
//        int16 raw at 22..27.
// The quaternion is the standard body-to-world rotation (a CCW turn by t about +Z is
// (cos t/2, 0, 0, sin t/2)); i2cdevlib's yaw formula reads that as -t.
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
  // Bias random walk, deg/s per sqrt(s). No datasheet figure: chosen so the bias wanders about
  // 0.0025 deg/s (0.15 deg/min) in 10 minutes, typical of consumer MEMS gyros at constant temperature.
  double biasDriftDpsPerSqrtS = 0.0001;
  double noiseDensityDpsPerSqrtHz = 0.005;  // gyro white noise (datasheet: 0.005 deg/s/sqrt(Hz))
  double sensitivityError = 0.0;     // fraction: 0.02 = reads 2 % high (all axes); datasheet +-3 %
  double accelNoiseG = 0.002;        // accel white noise per sample, g (gravity on +Z at rest)
  // Sample clock error (fraction; 0.001 = clock 0.1 % fast) with a PLL clock source, and the extra
  // error when CLKSEL = 0 selects the internal oscillator (assumption: a few percent, hence PLL).
  double clockError = 0.0;
  double internalOscError = 0.02;
  // Start the sample period at a random phase at each wake and divider write (the chip's clock is
  // free of the host's); off: on the simulator's time grid, the same phase on every seed.
  bool randomPhase = false;
  // Gyro start-up after wake from sleep: an extra offset that decays (datasheet: ZRO settles to
  // +-1 deg/s within 30 ms).
  double wakeOffsetDps = 3.0;
  double wakeSettleTauS = 0.010;

  bool dmpTransient = true;          // DMP start-up self-calibration transient (real robots)
  // DMP yaw-rate error (deg/s, CCW positive) after DMP_EN, fitted to gyro_static_drift_{1,2,3}.csv
  // (the logs start ~4.13 s after power-up, when the DMP was enabled): constant at
  // dmpInitialErrorDps (the robots showed -3.10, +3.65, +3.48) until dmpSettleStartS, a linear step
  // over dmpSettleStepS down to dmpEarlyErrorDps, then an exponential approach (time constant
  // dmpSettleTauS) to the settled error dmpResidualDpm (deg/min; the robots: +0.38, +0.29, +0.31).
  // With dmpTransient = false the DMP starts settled.
  double dmpInitialErrorDps = 3.4;
  double dmpSettleStartS = 13.8;
  double dmpSettleStepS = 0.6;
  double dmpEarlyErrorDps = 0.025;
  double dmpSettleTauS = 2.0;
  double dmpResidualDpm = 0.33;
  // The DMP only refreshes its bias while the body is still (|true rate| below this on all axes).
  double dmpStillThresholdDps = 0.5;
  uint32_t seed = 1;
};

class Mpu6050Model : public encoderless::fakes::I2cDeviceModel {
 public:
  static constexpr size_t kFifoSize = 1024;
  // 16 banks of 256 bytes: room for the 3062-byte 6.12 image (the 2.0 image uses 8 banks).
  static constexpr size_t kDmpMemorySize = 16 * 256;
  // The DMP stand-in runs only after at least this many bytes were written through MEM_R_W since
  // the last reset (a real image is 1929 or 3062 bytes; writing the rate word alone is no upload).
  static constexpr uint32_t kMinUploadBytes = 256;

  explicit Mpu6050Model(const Mpu6050Params& p = Mpu6050Params());

  /// True body rates, deg/s; z = yaw rate, CCW positive seen from above (Z up).
  void setTrueRatesDps(double x, double y, double z);
  /// Simulate dtUs of time: gyro samples at the internal rate, FIFO writes at the sample rate,
  /// DMP packets at the DMP output rate.
  void advanceUs(uint32_t dtUs);

  // --- fault injection (behind the driver's back) ---
  void injectChipReset();             // power-on reset: registers to defaults (asleep), FIFO and DMP lost
  void injectSleep();                 // sets PWR_MGMT_1 SLEEP: no new samples
  void injectFifoOverflow();          // fills the FIFO past 1024 bytes (oldest dropped), sets the overflow bit
  void injectFifoGarbage(uint16_t n);  // pushes n stray bytes (misalignment)

  // --- inspection for tests and the world ---
  const Mpu6050Params& params() const { return p_; }
  double trueBiasDps(int axis) const { return bias_[axis]; }
  double trueYawDeg() const { return trueYawDeg_; }  // integral of the true z rate since construction
  double dmpYawErrorRateDps() const;                 // current DMP yaw-rate error (transient), deg/s
  uint16_t fifoCount() const { return uint16_t(fifo_.size()); }
  bool asleep() const { return (regs_[0x6B] & 0x40) != 0; }
  bool dmpRunning() const;
  uint32_t fifoOverflows() const { return overflows_; }  // bytes dropped by overflow so far
  uint32_t samples() const { return samples_; }          // samples taken since construction
  uint32_t dmpPackets() const { return dmpPackets_; }
  uint32_t resets() const { return resets_; }            // device resets (commanded or injected)
  uint64_t nowUs() const { return nowUs_; }
  double sampleRateHz() const;                           // nominal (chip clock) sample rate
  uint8_t reg(uint8_t r) const { return regs_[r & 0x7F]; }
  const std::vector<uint8_t>& dmpMemory() const { return mem_; }

  // I2cDeviceModel
  void selectRegister(uint8_t reg) override;
  void writeByte(uint8_t value) override;
  uint8_t readByte() override;

 private:
  void powerOnReset();
  void writeRegister(uint8_t r, uint8_t v);
  void dlpfChanged();
  void randomSamplePhase();
  void internalTick(double tickS);
  void takeSample();
  void pushFifo(uint8_t b);
  void resetDmp();
  void dmpStep();
  void emitDmpPacket();
  uint8_t memAccess(bool write, uint8_t v);
  double gyroRateHz() const;   // nominal internal gyro rate, 1 or 8 kHz
  double clockFactor() const;  // real / nominal clock frequency
  double lsbPerDps() const;
  double lsbPerG() const;
  uint16_t dmpStart() const { return uint16_t(regs_[0x70] << 8 | regs_[0x71]); }

  Mpu6050Params p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> norm_{0.0, 1.0};
  uint8_t regs_[128] = {};
  uint8_t ptr_ = 0;
  std::deque<uint8_t> fifo_;
  uint8_t lastFifoByte_ = 0;
  uint8_t latchedCountL_ = 0;
  std::vector<uint8_t> mem_;
  uint32_t uploadedBytes_ = 0;  // written through MEM_R_W since the last reset
  bool countLatched_ = false;
  double trueRate_[3] = {0, 0, 0};
  double trueQ_[4] = {1, 0, 0, 0};  // true attitude, body to world
  double bias_[3] = {0, 0, 0};
  // DLPF: pure delay (ring of past inputs) then a one-pole low-pass.
  double dlpfAlpha_ = 1.0;
  unsigned dlpfDelay_ = 0;
  double delayLine_[3][16] = {};
  unsigned delayPos_ = 0;
  double filtered_[3] = {0, 0, 0};
  bool filterPrimed_ = false;
  int16_t gyroRaw_[3] = {0, 0, 0};
  int16_t accelRaw_[3] = {0, 0, 0};
  uint64_t nowUs_ = 0;
  uint64_t wakeUs_ = 0;
  double tickAccUs_ = 0;
  uint32_t tickCount_ = 0;
  double trueYawDeg_ = 0;
  // DMP state
  double dmpQ_[4] = {1, 0, 0, 0};
  double dmpRunS_ = 0;
  double dmpBiasZ_ = 0;
  uint32_t dmpSampleCount_ = 0;
  uint32_t overflows_ = 0, samples_ = 0, dmpPackets_ = 0, resets_ = 0;
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_MODELS_MPU6050_MODEL_H
