// Temporary stub so the interface links; the register model follows.
#include "models/mpu6050_model.h"

namespace sim {

Mpu6050Model::Mpu6050Model(const Mpu6050Params& p) : p_(p), rng_(p.seed) { powerOnReset(); }
void Mpu6050Model::setTrueRatesDps(double x, double y, double z) {
  trueRate_[0] = x;
  trueRate_[1] = y;
  trueRate_[2] = z;
}
void Mpu6050Model::advanceUs(uint32_t dtUs) { nowUs_ += dtUs; }
void Mpu6050Model::injectChipReset() { powerOnReset(); }
void Mpu6050Model::injectSleep() { regs_[0x6B] |= 0x40; }
void Mpu6050Model::injectFifoOverflow() {}
void Mpu6050Model::injectFifoGarbage(uint8_t) {}
bool Mpu6050Model::dmpRunning() const { return false; }
void Mpu6050Model::selectRegister(uint8_t reg) { ptr_ = reg & 0x7F; }
void Mpu6050Model::writeByte(uint8_t value) { regs_[ptr_] = value; }
uint8_t Mpu6050Model::readByte() { return regs_[ptr_]; }
void Mpu6050Model::powerOnReset() {
  for (auto& r : regs_) r = 0;
  regs_[0x6B] = 0x40;
  regs_[0x75] = p_.whoAmI;
}

}  // namespace sim
