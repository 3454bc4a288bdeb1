// A whole encoderless robot in one object: the MPU6050 gyro, the two servos behind their learned
// maps, the Sharp IR ranger and the motion planner, wired the way every sketch wires them. Plain
// C++ templated on the hardware seams (core/seams.h): arduino/arduino_robot.h binds it to Wire,
// Servo and analogRead; the tests and the simulator bind it to fakes and models. The parts stay
// public members, so a sketch can still talk to each of them directly.
#ifndef ENCODERLESS_ROBOT_H
#define ENCODERLESS_ROBOT_H

#include <stdint.h>

#include "calib/calibration_maps.h"
#include "calib/calibration_record.h"
#include "control/pid.h"
#include "core/status.h"
#include "core/timing.h"
#include "imu/mpu6050.h"
#include "motion/planner.h"
#include "motor/mixer.h"
#include "motor/servo_map.h"
#include "sense/sharp_ir.h"

namespace encoderless {

template <class Bus, class LeftServo, class RightServo, class Analog>
class Robot {
 public:
  typedef Mixer<LeftServo, RightServo> Motors;

  /// The parts use the seams given here; nothing is touched until begin().
  constexpr Robot(Bus& bus, LeftServo& left, RightServo& right, Analog& irInput, uint8_t imuAddress = 0x68)
      : imu(bus, imuAddress), motors(left, right), ir(irInput), motion(motors) {}

  /// Start the gyro (raw-gyro mode), the IR ranger and the planner. Returns the gyro's status
  /// (NoDevice, WrongDevice, a bus status...); the robot must not move unless it is Ok.
  Status begin(uint32_t nowUs) {
    motors.stop();
    const Status s = imu.begin(nowUs);
    ir.begin(nowUs);
    motion.begin(nowUs, imu.yawDeg());
    return s;
  }

  /// Use a calibration: servo maps, yaw PID gains, speed model, IR constants, gyro bias and scale.
  /// Returns InvalidArgument (and changes nothing) if the record is not plausible.
  Status apply(const CalibrationRecord& r) {
    if (!r.isPlausible()) return Status::InvalidArgument;
    motors.setMaps(servoMapFromCalibration(r.servo[kLeftMotor][kForward], r.servo[kLeftMotor][kBackward]),
                   servoMapFromCalibration(r.servo[kRightMotor][kForward], r.servo[kRightMotor][kBackward]));
    motion.setHeadingGains(PidGains{r.pidKp, r.pidKi, r.pidKd});
    loadSpeedModel(motion.speedModelToFill(), r);  // in place: no ~200 B copy on the stack
    ir.setModel(SharpIrModel(r.irKVoltCm, r.irCVolt));
    imu.setBiasDps(r.gyroBiasDps);
    imu.setScaleCorrection(r.gyroScale);
    return Status::Ok;
  }

  /// Call every loop: reads the gyro FIFO and the IR ranger, advances the planner. While nothing
  /// moves the gyro bias is refreshed (zero-velocity update). Returns the planner's status
  /// (Busy while moving, Ok when idle, Timeout/Stalled after a failed motion). Blocks on nothing.
  Status update(uint32_t nowUs) {
    const bool stepping = motion.stepDue(nowUs);
    imu.setStationary(motion.isDone());
    imu.update(nowUs, !stepping);  // the gyro's configuration check is not the control update's
    // In a busy loop (calls under kBusyLoopUs apart) the IR ranger is not looked at in a call where
    // the planner steps but in the next, so a reading is at most one call late: its ADC conversion
    // and median (~4,000 cycles on AVR) are not the control update's, and the step's call is the
    // longest. (A slower loop reads it in every call, as it comes.)
    const uint32_t sinceLastUs = elapsedUs(nowUs, lastCallUs_);
    lastCallUs_ = nowUs;
    // Likewise the planner's bookkeeping of its last step (the wheels' speed by the model, up to
    // ~1,800 cycles) is done in the call after the one that read the IR late, if no step is due:
    // otherwise the next step does it first.
    if (!stepping && !irWaited_) motion.settle();
    if (irWaited_ || !stepping || sinceLastUs >= kBusyLoopUs) {
      ir.update(nowUs);
      irWaited_ = false;
    } else {
      irWaited_ = true;
    }
    return motion.update(nowUs, imu.yawDeg());
  }

  /// update() calls closer together than this (µs) make a busy loop (see update()).
  static const uint32_t kBusyLoopUs = 1000;

  float yawDeg() const { return imu.yawDeg(); }
  LeftServo& leftServo() { return motors.leftServo(); }
  RightServo& rightServo() { return motors.rightServo(); }

  Mpu6050<Bus> imu;
  Motors motors;
  SharpIr<Analog> ir;
  MotionPlanner<Motors> motion;

 private:
  uint32_t lastCallUs_ = 0;
  bool irWaited_ = false;  // the last call skipped the IR (see update())
};

}  // namespace encoderless

#endif  // ENCODERLESS_ROBOT_H
