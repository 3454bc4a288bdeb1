// The virtual robot's world: a differential-drive robot (two servo-driven wheels and a caster) on
// a ground surface among wall segments, stepped at a fixed rate (1 kHz by default). It owns the
// servo models, the Sharp IR model, the MPU6050 register model on a FakeI2cBus, and the exact
// ground-truth pose the evaluation measures against. Units: cm, s, rad (CCW positive, x forward
// at heading 0). Host-only (C++17).
#ifndef ENCODERLESS_SIM_WORLD_H
#define ENCODERLESS_SIM_WORLD_H

#include <stdint.h>

#include <memory>
#include <random>
#include <vector>

#include "fakes/fake_i2c_bus.h"
#include "geometry.h"
#include "models/mpu6050_model.h"
#include "models/servo_model.h"
#include "models/sharp_ir_model.h"
#include "robot_config.h"

namespace sim {

enum class Side { Left = 0, Right = 1 };

/// Ground-truth pose of the axle centre. headingRad is continuous (not wrapped), CCW positive.
struct Pose {
  double xCm = 0, yCm = 0, headingRad = 0;
};

/// One ground-truth sample (what the recorder writes).
struct TruthSample {
  double tS, xCm, yCm, headingRad, leftCmS, rightCmS;
};

class TruthRecorder;

class World {
 public:
  /// seed 0 = the robot file's seed. The robot starts at the file's start pose.
  explicit World(const RobotConfig& robot, uint32_t seed = 0);
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const RobotConfig& robot() const { return cfg_; }

  // --- scene ---
  void addWall(Vec2 a, Vec2 b);
  /// Four walls around the rectangle [xMin, xMax] x [yMin, yMax].
  void addArena(double xMinCm, double yMinCm, double xMaxCm, double yMaxCm);
  void clearWalls() {
    walls_.clear();
    clearanceCm_ = -1;
  }
  const std::vector<Segment>& walls() const { return walls_; }
  void setPose(const Pose& p) {
    pose_ = p;
    clearanceCm_ = -1;
  }
  const Pose& pose() const { return pose_; }

  // --- actuators ---
  /// Pulses of this width from the servo's next 20 ms frame on.
  void servoWrite(Side s, uint16_t pulseUs) { servo_[int(s)].command(pulseUs); }
  /// No more pulses from the next frame on (the servo stops; at once after servoPulse()).
  void servoStop(Side s) { servo_[int(s)].stop(); }
  /// A pulse of this width has just ended (now): the servo acts on it from now (ServoModel::pulse).
  void servoPulse(Side s, uint16_t pulseUs) { servo_[int(s)].pulse(pulseUs, nowUs_); }
  const ServoModel& servo(Side s) const { return servo_[int(s)]; }

  // --- time ---
  uint64_t nowUs() const { return nowUs_; }
  uint32_t stepUs() const { return stepUs_; }
  /// One physics step.
  void step();
  /// Run whole steps up to simUs; nowUs() becomes simUs (sensors keep the last step's state).
  void advanceTo(uint64_t simUs);
  void advanceBy(uint64_t dtUs) { advanceTo(nowUs_ + dtUs); }

  // --- sensors ---
  /// The IR ranger's held output, V.
  double irVolts() const { return ir_.outputVolts(); }
  /// One 10-bit conversion of the IR output (0..1023).
  uint16_t irAdc() { return ir_.adcRead(); }
  /// Where the IR beam meets a wall right now (noise-free).
  RayHit irBeam() const;
  /// The sensor's noise-free output right now, V (what a perfect sensor would read).
  double irIdealVolts() const;
  const SharpIrModel& ir() const { return ir_; }
  encoderless::fakes::FakeI2cBus& i2c() { return bus_; }
  /// The MPU6050 model (nullptr when the robot file turns the gyro off).
  Mpu6050Model* imu() { return imu_.get(); }
  void setImuEnabled(bool on) { imuOn_ = on && imu_; }

  // --- ground truth ---
  double yawRateRadS() const { return omega_; }        // CCW positive
  double linearSpeedCmS() const { return v_; }         // forward positive
  double wheelGroundSpeedCmS(Side s) const { return ground_[int(s)]; }
  double pathLengthCm() const { return path_; }
  /// Steps in which a wall blocked the body (the robot pushed against it).
  uint64_t blockedSteps() const { return blocked_; }
  bool touchingWall() const { return touching_; }

  /// Record a ground-truth sample now and every periodUs after (nullptr stops). The recorder must
  /// outlive the recording.
  void record(TruthRecorder* r, uint32_t periodUs = 10000);

 private:
  void stepPhysics(double dt);
  bool bodyHitsWall(double x, double y) const;

  RobotConfig cfg_;
  uint32_t stepUs_;
  uint64_t nowUs_ = 0, physUs_ = 0;
  ServoModel servo_[2];
  SharpIrModel ir_;
  encoderless::fakes::FakeI2cBus bus_;
  std::unique_ptr<Mpu6050Model> imu_;
  bool imuOn_ = false;
  std::vector<Segment> walls_;
  Pose pose_;
  double omega_ = 0, v_ = 0, ground_[2] = {0, 0}, path_ = 0;
  uint64_t blocked_ = 0;
  bool touching_ = false;
  // surface slip: one Ornstein-Uhlenbeck process per wheel, updated every kSlipSteps steps
  static const int kSlipSteps = 10;
  std::mt19937_64 rng_;
  std::normal_distribution<double> norm_{0.0, 1.0};
  double slip_[2] = {0, 0}, slipA_ = 0, slipB_ = 0;
  int slipCountdown_ = 0;
  // walls: distance the body may travel before the collision test has to look again
  double clearanceCm_ = -1;
  // caster swivel on direction reversal
  int lastDir_ = 0;
  double flipLeftRad_ = 0, flipRateRadS_ = 0;
  TruthRecorder* rec_ = nullptr;
  uint32_t recPeriodUs_ = 10000;
  uint64_t nextRecUs_ = 0;
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_WORLD_H
