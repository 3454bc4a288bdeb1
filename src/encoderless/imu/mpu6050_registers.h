// MPU6050 register map: the addresses and bits the driver uses (InvenSense RM-MPU-6000A-00 rev 4.2;
// the DMP memory and program-start registers are not in the public map, their use is as the
// MotionApps loaders do it). Constants, not macros, so they are scoped and typed.
#ifndef ENCODERLESS_IMU_MPU6050_REGISTERS_H
#define ENCODERLESS_IMU_MPU6050_REGISTERS_H

#include <stdint.h>

#include "../core/numeric.h"

namespace encoderless {
namespace mpu6050 {

// --- bus addresses ---
constexpr uint8_t kAddressAd0Low = 0x68;   ///< AD0 pin low (default on most boards)
constexpr uint8_t kAddressAd0High = 0x69;  ///< AD0 pin high

// --- registers ---
constexpr uint8_t kXgOffsUsrH = 0x13;    ///< gyro offsets X/Y/Z H/L (0x13..0x18), 1 LSB = 1/32.8 deg/s
constexpr uint8_t kSmplrtDiv = 0x19;     ///< sample rate = gyro rate / (1 + value)
constexpr uint8_t kConfig = 0x1A;        ///< EXT_SYNC_SET [5:3], DLPF_CFG [2:0]
constexpr uint8_t kGyroConfig = 0x1B;    ///< FS_SEL [4:3]
constexpr uint8_t kAccelConfig = 0x1C;   ///< AFS_SEL [4:3]
constexpr uint8_t kMotThr = 0x1F;        ///< motion threshold (set by the MotionApps 2.0 init)
constexpr uint8_t kMotDur = 0x20;
constexpr uint8_t kZrmotThr = 0x21;      ///< zero-motion threshold
constexpr uint8_t kZrmotDur = 0x22;
constexpr uint8_t kFifoEn = 0x23;        ///< which sensor registers feed the FIFO
constexpr uint8_t kIntPinCfg = 0x37;
constexpr uint8_t kIntEnable = 0x38;
constexpr uint8_t kIntStatus = 0x3A;     ///< cleared when read
constexpr uint8_t kAccelXoutH = 0x3B;    ///< 14-byte block: accel XYZ, temperature, gyro XYZ
constexpr uint8_t kTempOutH = 0x41;
constexpr uint8_t kGyroXoutH = 0x43;
constexpr uint8_t kGyroZoutH = 0x47;
constexpr uint8_t kSignalPathReset = 0x68;
constexpr uint8_t kUserCtrl = 0x6A;
constexpr uint8_t kPwrMgmt1 = 0x6B;
constexpr uint8_t kPwrMgmt2 = 0x6C;
constexpr uint8_t kBankSel = 0x6D;       ///< DMP memory bank [4:0]
constexpr uint8_t kMemStartAddr = 0x6E;  ///< byte address in the bank; auto-increments on MEM_R_W
constexpr uint8_t kMemRw = 0x6F;         ///< DMP memory data port (streaming)
constexpr uint8_t kDmpCfg1 = 0x70;       ///< DMP program start address, high byte
constexpr uint8_t kDmpCfg2 = 0x71;       ///< DMP program start address, low byte
constexpr uint8_t kFifoCountH = 0x72;    ///< FIFO byte count, read H and L in one transfer
constexpr uint8_t kFifoRw = 0x74;        ///< FIFO data port (streaming)
constexpr uint8_t kWhoAmI = 0x75;

// --- bits and fields ---
// FIFO_EN
constexpr uint8_t kFifoEnTemp = 0x80;
constexpr uint8_t kFifoEnXg = 0x40;
constexpr uint8_t kFifoEnYg = 0x20;
constexpr uint8_t kFifoEnZg = 0x10;
constexpr uint8_t kFifoEnAccel = 0x08;
// INT_STATUS
constexpr uint8_t kIntFifoOverflow = 0x10;
constexpr uint8_t kIntDmp = 0x02;
constexpr uint8_t kIntDataReady = 0x01;
// USER_CTRL (the reset bits clear themselves)
constexpr uint8_t kUserDmpEn = 0x80;
constexpr uint8_t kUserFifoEn = 0x40;
constexpr uint8_t kUserDmpReset = 0x08;
constexpr uint8_t kUserFifoReset = 0x04;
constexpr uint8_t kUserSigCondReset = 0x01;
// PWR_MGMT_1
constexpr uint8_t kPwrDeviceReset = 0x80;
constexpr uint8_t kPwrSleep = 0x40;
constexpr uint8_t kPwrClockMask = 0x07;
constexpr uint8_t kClockInternal = 0x00;  ///< 8 MHz RC oscillator (less accurate)
constexpr uint8_t kClockPllXGyro = 0x01;
constexpr uint8_t kClockPllZGyro = 0x03;
constexpr uint8_t kPwrResetValue = 0x40;  ///< PWR_MGMT_1 after power-up or DEVICE_RESET: asleep
// BANK_SEL
constexpr uint8_t kBankPrefetch = 0x40;
constexpr uint8_t kBankUser = 0x20;

// --- FIFO and DMP memory ---
constexpr uint16_t kFifoSize = 1024;      ///< MPU6050 (MPU6500-class chips: 512, see isKnownWhoAmI)
constexpr uint16_t kFifoSizeSmall = 512;  ///< MPU6500-class chips
constexpr uint16_t kDmpBankSize = 256;
constexpr uint16_t kDmpMemorySize = 4096;  ///< 16 banks; the 6.12 image (3062 bytes) needs 12
constexpr uint8_t kDmpChunkSize = 16;     ///< largest upload chunk the MotionApps loaders use
constexpr uint16_t kDmpStartMotionApps20 = 0x0300;
constexpr uint16_t kDmpStartMotionApps612 = 0x0400;
constexpr uint16_t kDmpRateAddress20 = 0x0216;  ///< MotionApps 2.0 FIFO rate word (bank 2, 0x16)
constexpr uint8_t kDmpPacketSize20 = 42;
constexpr uint8_t kDmpPacketSize612 = 28;

// --- scales ---
/// Gyro rate of the DLPF setting, Hz: 8 kHz with DLPF_CFG 0 or 7, else 1 kHz.
constexpr uint16_t gyroRateHz(uint8_t dlpfCfg) { return (dlpfCfg == 0 || dlpfCfg == 7) ? 8000 : 1000; }
/// FS_SEL for a full scale of at least dps (250, 500, 1000 or 2000; larger asks get 2000).
ENCODERLESS_ALWAYS_INLINE constexpr uint8_t fsSelFor(uint16_t dps) { return dps <= 250 ? 0 : dps <= 500 ? 1 : dps <= 1000 ? 2 : 3; }
/// Gyro LSB per deg/s for FS_SEL 0..3 (131, 65.5, 32.8, 16.4).
constexpr float lsbPerDps(uint8_t fsSel) {
  return fsSel == 0 ? 131.0f : fsSel == 1 ? 65.5f : fsSel == 2 ? 32.8f : 16.4f;
}

// --- identity ---
constexpr uint8_t kWhoAmIMpu6050 = 0x68;  ///< genuine MPU6050 / MPU6000 (AD0 is not reflected)
/// WHO_AM_I values of chips sold as "MPU6050" that run the raw-gyro mode with this register map:
///   0x68 MPU6050/MPU6000; 0x98 a common clone (ElectronicCats/mpu6050 #21: 13 of 20 modules);
///   0x70 MPU6500, 0x71 MPU9250, 0x73 MPU9255 (MPU6500-class: FIFO 512 bytes, overflow is still
///   seen through INT_STATUS); 0x74 and 0x75 (bits 6:1 = 0x3A, accepted by ElectronicCats as clones).
/// DMP images are chip-specific: the MotionApps images are for the genuine 0x68 part.
ENCODERLESS_ALWAYS_INLINE constexpr bool isKnownWhoAmI(uint8_t v) {
  return v == 0x68 || v == 0x98 || v == 0x70 || v == 0x71 || v == 0x73 || v == 0x74 || v == 0x75;
}

}  // namespace mpu6050
}  // namespace encoderless

#endif  // ENCODERLESS_IMU_MPU6050_REGISTERS_H
