// Self-calibration in front of a wall with only the gyro and the IR ranger, as one non-blocking
// state machine (the thesis's steps A-E):
//   A  gyro bias at rest;
//   B  dead zone of each motor and direction (the robot pivots on the stopped wheel, the gyro
//      sees the rotation the driven wheel causes);
//   C  top of the linear region of each motor and direction -> the servo maps;
//   D  yaw PID auto-tune (relay by default, the thesis's Kp/1.5 search as an option);
//   (beyond the thesis) the gyro's scale factor: one turn of 360 deg past the wall, which the IR
//      ranger sees twice; the angle between the two sightings of the wall's normal is 360 deg;
//   E  linear speed at two speeds, forward and backward, from the slope of the IR distance while
//      driving at the wall and away from it with the heading held -> the speed model.
// The robot turns back to face the wall between steps. Every step is bounded in time; a failure
// names its reason and leaves the caller's stored calibration untouched (nothing is saved here).
// Each step can also run the thesis's way (SelfCalibrationConfig::thesis()), so both can be
// compared on the same robot.
//
// ENCODERLESS_WITH_THESIS_MODE (0 or 1) says whether the thesis-faithful paths are compiled in.
// Default: 1 on the host (tests, simulator), 0 on AVR, where they cost ~4 KB of flash an Uno does
// not have; a sketch that wants them on a board defines it as 1 before including Encoderless.h.
// Without them, a configuration asking for one fails at begin() with InvalidArgument.
#ifndef ENCODERLESS_CALIB_SELF_CALIBRATION_H
#define ENCODERLESS_CALIB_SELF_CALIBRATION_H

#ifndef ENCODERLESS_WITH_THESIS_MODE
#if defined(__AVR__)
#define ENCODERLESS_WITH_THESIS_MODE 0
#else
#define ENCODERLESS_WITH_THESIS_MODE 1
#endif
#endif

#include <math.h>
#include <stdint.h>

#include "../control/pid.h"
#include "../control/relay_autotuner.h"
#include "../control/tuning_rules.h"
#if ENCODERLESS_WITH_THESIS_MODE
#include "../control/ultimate_gain_search.h"
#endif
#include "../core/angle.h"
#include "../core/line_fit.h"
#include "../core/numeric.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "../motor/mixer.h"
#include "../motor/servo_map.h"
#include "../sense/approach_speed.h"
#include "../sense/sharp_ir_model.h"
#include "calibration_maps.h"
#include "calibration_record.h"

namespace encoderless {

/// Where the procedure is. Values are stable (printed in reports).
enum class CalibStep : uint8_t {
  Idle = 0,
  WallCheck,    ///< a wall must be seen within 10-80 cm before anything moves
  Gyro,         ///< A
  DeadZone,     ///< B
  TopSpeed,     ///< C
  Tune,         ///< D
  LinearSpeed,  ///< E
  FaceWall,     ///< turning back to the starting heading between steps
  Done,
  Failed,
  GyroScale     ///< one slow turn past the wall and back to it: the gyro's scale factor
};

inline FlashStr toString(CalibStep s) {
  switch (s) {
    case CalibStep::Idle: return ENCODERLESS_FSTR("idle");
    case CalibStep::WallCheck: return ENCODERLESS_FSTR("wall check");
    case CalibStep::Gyro: return ENCODERLESS_FSTR("A gyro at rest");
    case CalibStep::DeadZone: return ENCODERLESS_FSTR("B dead zones");
    case CalibStep::TopSpeed: return ENCODERLESS_FSTR("C top speeds");
    case CalibStep::Tune: return ENCODERLESS_FSTR("D yaw PID tuning");
    case CalibStep::LinearSpeed: return ENCODERLESS_FSTR("E linear speed");
    case CalibStep::FaceWall: return ENCODERLESS_FSTR("facing the wall");
    case CalibStep::Done: return ENCODERLESS_FSTR("done");
    case CalibStep::Failed: return ENCODERLESS_FSTR("failed");
    case CalibStep::GyroScale: return ENCODERLESS_FSTR("gyro scale at the wall");
  }
  return ENCODERLESS_FSTR("?");
}

struct SelfCalibrationConfig {
  // Which steps run the thesis's way (false: the improved default).
  bool thesisGyro = false;    ///< A: also wait until the drift EMA is <= 0.5 deg/min (DMP settle)
  bool thesisMotors = false;  ///< B/C: 1 us steps every 50 ms to 0.15 rad/s; tops at 1300/1650 us
  bool thesisTune = false;    ///< D: Kp /= 1.5 search, Tyreus-Luyben
  bool thesisSpeed = false;   ///< E: four runs at a third of the top speed timing 30 -> 10 cm

  /// Every step the thesis's way (needs ENCODERLESS_WITH_THESIS_MODE).
  static SelfCalibrationConfig thesis() {
    SelfCalibrationConfig c;
    c.thesisGyro = c.thesisMotors = c.thesisTune = c.thesisSpeed = true;
    return c;
  }

  // wall check
  float wallMinCm = 10.0f, wallMaxCm = 60.0f;  // past ~60 cm a wall and no wall read alike
  float wallTimeoutS = 1.5f;
  // A
  float gyroWindowS = 2.5f;      ///< averaging window at rest, s
  float gyroTimeoutS = 30.0f;
  float thesisSettleDegPerMin = 0.5f;
  float thesisSettleTimeoutS = 60.0f;
  // B/C, default: a staircase out of the dead band, least squares over the linear part
  uint16_t startPulseUs = 1490;   ///< a pulse inside the dead band of a typical servo, us
  uint8_t stepUs = 10;            ///< pulse step, us
  uint16_t stepMs = 60;           ///< each step is held this long ...
  uint16_t measureMs = 30;        ///< ... and the rate is the mean over its last measureMs
  float motionRadS = 0.06f;       ///< |rate| above this = the wheel moves (dead-zone edge)
  float topRadS = 1.1f;           ///< stop the staircase once |rate| reaches this (top of the map)
  uint16_t maxSweepUs = 400;      ///< give up (NoMotion) this far from startPulseUs
  uint16_t spinDownMs = 300;      ///< both wheels stopped this long between sides
  // B/C, thesis
  uint16_t thesisStartPulseUs = 1472;
  uint16_t thesisStepMs = 50;
  float thesisMotionRadS = 0.15f;
  uint16_t thesisTopLowUs = 1300, thesisTopHighUs = 1650;
  // D
  TuningRule rule = TuningRule::TyreusLuybenPid;
  float relayFraction = 0.5f;     ///< relay amplitude as a fraction of the max yaw rate
  float relayHysteresisDeg = 0.5f;
  // facing the wall
  float faceToleranceDeg = 1.0f;
  float faceTimeoutS = 6.0f;
  // gyro scale (default mode only; the thesis did not calibrate it)
  bool gyroScale = true;
  float scaleTurnDps = 100.0f;    ///< rate of the measuring turn, deg/s
  float scaleMarginDeg = 60.0f;   ///< the turn starts this far before the wall's normal
  float scaleBandCm = 4.0f;       ///< the wall is "seen" closer than the facing distance + this
  // E, default
  /// Per-wheel commands measured, rad/s, ascending (clamped to the motors' limit), each once
  /// toward the wall and once away: the speed model interpolates between them.
  float speedsRadS[3] = {0.35f, 0.65f, 1.0f};
  uint8_t speedCount = 3;         ///< 2..3
  float nearCm = 16.0f, farCm = 35.0f;  ///< the stretch the IR regression uses
  float runTimeoutS = 20.0f;
  // E, thesis
  uint8_t thesisRuns = 4;
};

/// Runs the calibration on a Robot (robot.h): its imu, motors, ir, and the two servos directly.
/// Usage: begin(now, record) then update(now) every loop until isDone(); the record is filled as
/// the steps succeed. While it runs nothing else may drive the motors.
template <class RobotT>
class SelfCalibration {
 public:
  /// The procedure runs (and drives) at most this often; update() may be called faster.
  static const uint32_t kControlPeriodUs = 5000;

  explicit SelfCalibration(RobotT& robot, const SelfCalibrationConfig& cfg = SelfCalibrationConfig())
      : robot_(robot), cfg_(cfg), fit_() {}

  SelfCalibrationConfig& config() { return cfg_; }

  /// Start. `out` is filled as the steps run (start from a copy of what is stored, or defaults();
  /// the IR constants in it are kept: the IR fit needs a user, see examples/IrSensorFit).
  void begin(uint32_t nowUs, CalibrationRecord& out) {
    rec_ = &out;
    startUs_ = nowUs;
    tickUs_ = nowUs - kControlPeriodUs;
    now_ = nowUs;
    irPending_ = false;
    status_ = Status::Busy;
    failMotor_ = 0xFF;
    failPulseUs_ = 0;
    rec_->stepsDone = 0;
    robot_.imu.setScaleCorrection(rec_->gyroScale);  // the scale step measures relative to it
    robot_.ir.setModel(SharpIrModel(rec_->irKVoltCm, rec_->irCVolt));  // this sensor's fit, if stored
    robot_.motors.stop();
    robot_.imu.setStationary(false);
    enter(CalibStep::WallCheck, nowUs);
    if (!kThesisCompiled && (cfg_.thesisGyro || cfg_.thesisMotors || cfg_.thesisTune || cfg_.thesisSpeed))
      fail(Status::InvalidArgument);  // a thesis path was asked for and is not compiled in
  }

  /// Advance; call every loop. Also updates the robot's imu and ir. Returns Busy, then Ok or the
  /// failure (NoWall, Moved, NoMotion, NoOscillation, Timeout, a sensor/bus status...).
  Status update(uint32_t nowUs) {
    if (status_ != Status::Busy) return status_;
    robot_.imu.update(nowUs);
    if (robot_.ir.update(nowUs)) {
      irPending_ = true;
      // The wall sightings are timed at the reading itself, not at the next control step.
      if (step_ == CalibStep::GyroScale && phase_ == 1) scaleSighting();
    }
    // Control at the gyro's own pace: a sketch loop far faster than the gyro would make the PID's
    // derivative see a staircase of spikes.
    if (elapsedUs(nowUs, tickUs_) < kControlPeriodUs) return status_;
    tickUs_ = nowUs;
    now_ = nowUs;
    irFresh_ = irPending_;
    irPending_ = false;
    switch (step_) {
      case CalibStep::WallCheck: wallCheck(); break;
      case CalibStep::Gyro: gyro(); break;
      case CalibStep::DeadZone:
      case CalibStep::TopSpeed: motors(); break;
      case CalibStep::Tune: tune(); break;
      case CalibStep::LinearSpeed: speed(); break;
      case CalibStep::GyroScale: scale(); break;
      case CalibStep::FaceWall: face(); break;
      default: break;
    }
    return status_;
  }

  /// Stop now (motors stopped, status Aborted).
  void abort() {
    if (status_ == Status::Busy) fail(Status::Aborted);
  }

  bool isDone() const { return status_ != Status::Busy; }
  Status status() const { return status_; }
  CalibStep step() const { return step_; }
  /// The step that failed (Failed state), else the current one.
  CalibStep failedStep() const { return failedStep_; }
  /// Progress of the current step, 0..1.
  float fraction() const { return clamp(fraction_, 0.0f, 1.0f); }
  /// Seconds since begin().
  float elapsedSeconds(uint32_t nowUs) const { return elapsedS(nowUs, startUs_); }
  /// For NoMotion: the motor (kLeftMotor/kRightMotor) and the last pulse tried (us).
  uint8_t failedMotor() const { return failMotor_; }
  uint16_t failedPulseUs() const { return failPulseUs_; }
  /// The heading (deg) the robot faced the wall with, after step A.
  float wallHeadingDeg() const { return wallHeading_; }
  /// Gyro-scale step: wall sightings found (2 = measured) and the gyro angle between them (deg).
  uint8_t scaleSightings() const { return pass_; }
  float scaleMeasuredDeg() const {
    return pass_ == kScaleSightings ? (mid_[kScaleSightings - 1] - mid_[0]) / float(kScaleSightings - 1) : NAN;
  }
  /// Ku/Tu of step D (status Ok when it succeeded).
  const TuningResult& tuning() const { return tuning_; }

  /// One readable line for the failure, e.g. "left motor did not move up to 1700 us".
  template <class Out>
  void printFailure(Out& out) const {
    switch (status_) {
      case Status::NoWall:
        out.print(ENCODERLESS_FSTR("no wall within "));
        out.print(cfg_.wallMinCm, 0);
        out.print(ENCODERLESS_FSTR("-"));
        out.print(cfg_.wallMaxCm, 0);
        out.print(ENCODERLESS_FSTR(" cm"));
        break;
      case Status::Moved: out.print(ENCODERLESS_FSTR("robot moved during gyro calibration")); break;
      case Status::NoMotion:
        out.print(failMotor_ == kLeftMotor ? ENCODERLESS_FSTR("left") : ENCODERLESS_FSTR("right"));
        out.print(ENCODERLESS_FSTR(" motor did not move up to "));
        out.print(failPulseUs_);
        out.print(ENCODERLESS_FSTR(" us"));
        break;
      case Status::NoOscillation: out.print(ENCODERLESS_FSTR("no sustained oscillation at any gain")); break;
      case Status::InvalidArgument:
        if (failedStep_ == CalibStep::Done && rec_ && rec_->problem()) {
          out.print(ENCODERLESS_FSTR("implausible result: "));
          out.print(rec_->problem());
          break;
        }
        if (!kThesisCompiled && (cfg_.thesisGyro || cfg_.thesisMotors || cfg_.thesisTune || cfg_.thesisSpeed)) {
          out.print(ENCODERLESS_FSTR("thesis mode not compiled in (ENCODERLESS_WITH_THESIS_MODE)"));
          break;
        }
        out.print(toString(failedStep_));
        out.print(ENCODERLESS_FSTR(": "));
        out.print(toString(status_));
        break;
      default:
        out.print(toString(failedStep_));
        out.print(ENCODERLESS_FSTR(": "));
        out.print(toString(status_));
        if (speedFail_ != Status::Ok) {
          out.print(ENCODERLESS_FSTR(" (speed run: "));
          out.print(toString(speedFail_));
          out.print(ENCODERLESS_FSTR(")"));
        }
        break;
    }
  }

 private:
  // ---------------------------------------------------------------- plumbing
  static constexpr bool kThesisCompiled = ENCODERLESS_WITH_THESIS_MODE != 0;
  // The thesis switches as the steps see them: constant false without the thesis mode, so the
  // compiler leaves those paths out.
  bool useThesisGyro() const { return kThesisCompiled && cfg_.thesisGyro; }
  bool useThesisMotors() const { return kThesisCompiled && cfg_.thesisMotors; }
  bool useThesisTune() const { return kThesisCompiled && cfg_.thesisTune; }
  bool useThesisSpeed() const { return kThesisCompiled && cfg_.thesisSpeed; }

  void enter(CalibStep s, uint32_t nowUs) {
    step_ = s;
    failedStep_ = s;
    stepStartUs_ = nowUs;
    phase_ = 0;
    fraction_ = 0.0f;
  }

  Status fail(Status why) {
    robot_.motors.stop();
    failedStep_ = step_;
    step_ = CalibStep::Failed;
    status_ = why;
    return why;
  }

  void finishAll() {
    robot_.motors.stop();
    rec_->calibrationDurationS = elapsedS(now_, startUs_);
    rec_->libraryVersion = kCalibrationLibraryVersion;
    if (useThesisGyro() && useThesisMotors() && useThesisTune() && useThesisSpeed()) rec_->stepsDone |= kStepThesisMode;
    step_ = CalibStep::Done;
    status_ = rec_->isPlausible() ? Status::Ok : Status::InvalidArgument;
    if (status_ != Status::Ok) failedStep_ = CalibStep::Done;
  }

  float stepS() const { return elapsedS(now_, stepStartUs_); }
  float phaseS() const { return elapsedS(now_, phaseUs_); }
  void startPhase(uint8_t p) {
    phase_ = p;
    phaseUs_ = now_;
  }
  float yaw() const { return robot_.imu.yawDeg(); }

  template <class S>
  static void pulse(S& servo, uint16_t us) {
    servo.writeMicroseconds(us);
  }
  void driveOne(uint8_t motor, uint16_t us) {
    if (motor == kLeftMotor) {
      robot_.rightServo().stop();
      pulse(robot_.leftServo(), us);
    } else {
      robot_.leftServo().stop();
      pulse(robot_.rightServo(), us);
    }
  }
  void stopMotors() {
    robot_.leftServo().stop();
    robot_.rightServo().stop();
  }

  // ---------------------------------------------------------------- wall check
  void wallCheck() {
    const float d = robot_.ir.distanceCm();
    const bool ok = robot_.ir.status() == Status::Ok && d >= cfg_.wallMinCm && d <= cfg_.wallMaxCm;
    fraction_ = stepS() / cfg_.wallTimeoutS;
    if (ok && irFresh_) {
      if (++wallSeen_ >= 5) {  // five fresh readings in a row: a wall, not a glint
        wallSeen_ = 0;
        startGyro();
      }
      return;
    }
    if (!ok) wallSeen_ = 0;
    if (stepS() > cfg_.wallTimeoutS) fail(Status::NoWall);
  }

  // ---------------------------------------------------------------- A: gyro
  void startGyro() {
    enter(CalibStep::Gyro, now_);
    stopMotors();
    robot_.imu.calibrationConfig().windowS = cfg_.gyroWindowS;
    robot_.imu.calibrationConfig().timeoutS = cfg_.gyroTimeoutS;
    robot_.imu.calibrateAtRest(now_);
  }

  void gyro() {
    if (phase_ == 0) {
      fraction_ = stepS() / cfg_.gyroWindowS;
      const Status s = robot_.imu.calibrationStatus();
      if (s == Status::Busy) return;
      if (s != Status::Ok) {
        fail(s);
        return;
      }
      rec_->gyroBiasDps = robot_.imu.biasDps();
      if (!useThesisGyro()) {
        gyroDone();
        return;
      }
      // The thesis: every ~200 ms, drift rate in deg/min into an EMA (0.6 old, 0.4 new) starting
      // at 10; settled at <= 0.5 deg/min.
      startPhase(1);
      ema_ = 10.0f;
      mark_ = yaw();
      return;
    }
    if (stepS() > cfg_.gyroTimeoutS + cfg_.thesisSettleTimeoutS) {
      fail(Status::Timeout);
      return;
    }
    if (elapsedUs(now_, phaseUs_) < 200000u) return;
    const float rate = absOf(yaw() - mark_) / phaseS() * 60.0f;
    ema_ = 0.6f * ema_ + 0.4f * rate;
    mark_ = yaw();
    phaseUs_ = now_;
    fraction_ = cfg_.thesisSettleDegPerMin / maxOf(ema_, cfg_.thesisSettleDegPerMin);
    if (ema_ <= cfg_.thesisSettleDegPerMin) gyroDone();
  }

  void gyroDone() {
    rec_->stepsDone |= kStepGyro;
    wallHeading_ = yaw();
    side_ = 0;
    enter(CalibStep::DeadZone, now_);
    startSide();
  }

  // ---------------------------------------------------------------- B + C: motors
  // Sides in order: left forward, left backward, right forward, right backward. Which pulse side is
  // "forward" is not known yet: side 0/2 sweep down from the start pulse, 1/3 up; the learned yaw
  // sign says afterwards which one rolled the wheel forward (left forward turns the robot CW).
  uint8_t sideMotor() const { return side_ < 2 ? kLeftMotor : kRightMotor; }
  int8_t sideDir() const { return (side_ & 1) ? 1 : -1; }

  void startSide() {
    stopMotors();
    startPhase(0);  // spin down
    if (!useThesisMotors()) fit_ = LineFit();  // the thesis keeps its edges in the same place
    edgeFound_ = false;
    moving_ = 0;
    if (useThesisMotors()) {
      pulseUs_ = cfg_.thesisStartPulseUs;
    } else {
      // The first side of a motor first makes sure its start pulse stands still (a servo whose
      // dead band is narrow or off-centre may turn there); the second side reuses that pulse.
      if ((side_ & 1) == 0) {
        motorStartUs_ = cfg_.startPulseUs;
        probe_ = 1;
      }
      pulseUs_ = motorStartUs_;
    }
    if (step_ != CalibStep::TopSpeed) step_ = CalibStep::DeadZone;
  }

  void motors() {
    if (useThesisMotors()) {
      thesisMotors();
      return;
    }
    const uint32_t stepUs = uint32_t(cfg_.stepMs) * 1000u;
    fraction_ = (float(side_) + (edgeFound_ ? 0.5f : 0.0f)) / 4.0f;
    if (phase_ == 0) {  // wheels spinning down after the previous side
      if (elapsedUs(now_, phaseUs_) < uint32_t(cfg_.spinDownMs) * 1000u) return;
      startPhase(1);
      driveOne(sideMotor(), pulseUs_);
      return;
    }
    const uint32_t inStep = elapsedUs(now_, phaseUs_);
    if (phase_ == 1 && inStep >= stepUs - uint32_t(cfg_.measureMs) * 1000u) {
      phase_ = 2;  // start of the measuring window
      mark_ = yaw();
      markUs_ = now_;
      return;
    }
    if (phase_ != 2 || inStep < stepUs) return;
    const float dt = elapsedS(now_, markUs_);
    const float rateRadS = dt > 0.0f ? degToRad(yaw() - mark_) / dt : 0.0f;
    if (probe_ > 0) {
      if (absOf(rateRadS) <= cfg_.motionRadS) {  // still: sweep from here
        probe_ = 0;
        motorStartUs_ = pulseUs_;
      } else if (probe_ > 8) {  // turns at every pulse within +-80 us: no dead band to start from
        failMotor_ = sideMotor();
        failPulseUs_ = pulseUs_;
        fail(Status::NoMotion);
        return;
      } else {  // try -20, +20, -40, +40 ... us around the configured start
        const int16_t off = int16_t(20 * ((probe_ + 1) / 2)) * ((probe_ & 1) ? -1 : 1);
        ++probe_;
        pulseUs_ = uint16_t(int16_t(cfg_.startPulseUs) + off);
        stopMotors();
        startPhase(0);
        return;
      }
    }
    if (absOf(rateRadS) > cfg_.motionRadS) {
      if (++moving_ >= 2 && !edgeFound_) {
        // Two moving steps in a row: the first was the edge.
        edgeFound_ = true;
        edgePulseUs_ = uint16_t(int16_t(pulseUs_) - sideDir() * int16_t(cfg_.stepUs));
        step_ = CalibStep::TopSpeed;
      }
      fit_.add(float(pulseUs_), rateRadS);
      if (absOf(rateRadS) >= cfg_.topRadS && edgeFound_ && fit_.count() >= 4) {
        sideFitted(uint16_t(pulseUs_));
        return;
      }
    } else {
      moving_ = 0;
      if (!edgeFound_) fit_.reset();
    }
    const int16_t next = int16_t(pulseUs_) + sideDir() * int16_t(cfg_.stepUs);
    if (absOf(int16_t(next - int16_t(motorStartUs_))) > int16_t(cfg_.maxSweepUs)) {
      if (edgeFound_ && fit_.count() >= 4) {  // a weak servo: its top is where the sweep ends
        sideFitted(pulseUs_);
        return;
      }
      failMotor_ = sideMotor();
      failPulseUs_ = pulseUs_;
      fail(Status::NoMotion);
      return;
    }
    pulseUs_ = uint16_t(next);
    startPhase(1);
    driveOne(sideMotor(), pulseUs_);
  }

  // The thesis: 1 us steps every 50 ms until |rate| >= 0.15 rad/s (dead-zone edge); later the
  // top pulse is held 0.5 s and its rate measured over the next 0.5 s.
  void thesisMotors() {
    fraction_ = float(side_) / 8.0f + (step_ == CalibStep::TopSpeed ? 0.5f : 0.0f);
    if (step_ == CalibStep::DeadZone) {
      if (phase_ == 0) {
        if (elapsedUs(now_, phaseUs_) < uint32_t(cfg_.spinDownMs) * 1000u) return;
        startPhase(1);
        mark_ = yaw();
        markUs_ = now_;
        driveOne(sideMotor(), pulseUs_);
        return;
      }
      if (elapsedUs(now_, markUs_) < uint32_t(cfg_.thesisStepMs) * 1000u) return;
      const float rateRadS = degToRad(yaw() - mark_) / elapsedS(now_, markUs_);
      mark_ = yaw();
      markUs_ = now_;
      if (absOf(rateRadS) >= cfg_.thesisMotionRadS) {
        edges_.pulseUs[side_] = pulseUs_;
        edges_.rateRadS[side_] = rateRadS;
        if (++side_ < 4) {
          startSide();
          return;
        }
        side_ = 0;
        step_ = CalibStep::TopSpeed;
        failedStep_ = CalibStep::TopSpeed;
        startPhase(0);
        stopMotors();
        return;
      }
      const int16_t next = int16_t(pulseUs_) + sideDir();
      if (absOf(int16_t(next - int16_t(cfg_.thesisStartPulseUs))) > int16_t(cfg_.maxSweepUs)) {
        failMotor_ = sideMotor();
        failPulseUs_ = pulseUs_;
        fail(Status::NoMotion);
        return;
      }
      pulseUs_ = uint16_t(next);
      driveOne(sideMotor(), pulseUs_);
      return;
    }
    // C: tops
    const uint16_t top = sideDir() > 0 ? cfg_.thesisTopHighUs : cfg_.thesisTopLowUs;
    if (phase_ == 0) {
      if (elapsedUs(now_, phaseUs_) < uint32_t(cfg_.spinDownMs) * 1000u) return;
      startPhase(1);
      driveOne(sideMotor(), top);
      return;
    }
    if (phase_ == 1 && phaseS() >= 0.5f) {
      phase_ = 2;
      mark_ = yaw();
      markUs_ = now_;
      return;
    }
    if (phase_ != 2 || elapsedS(now_, markUs_) < 0.5f) return;
    const float topRate = degToRad(yaw() - mark_) / elapsedS(now_, markUs_);
    const ServoDirection d = ServoMap::lineThrough(edges_.pulseUs[side_], edges_.rateRadS[side_], top, topRate);
    if (!d.valid()) {
      failMotor_ = sideMotor();
      failPulseUs_ = top;
      fail(Status::NoMotion);
      return;
    }
    storeSide(edges_.pulseUs[side_], edges_.rateRadS[side_], top, topRate, d.zeroPulseUs);
    stopMotors();
    startPhase(0);
    if (++side_ >= 4) motorsDone();
  }

  void sideFitted(uint16_t topPulseUs) {
    if (!fit_.valid() || fit_.slope() == 0.0f) {
      failMotor_ = sideMotor();
      failPulseUs_ = topPulseUs;
      fail(Status::NoMotion);
      return;
    }
    // The least-squares line over the moving steps: where it meets zero is the dead-zone edge of
    // the map; stored as two points on the line so the record rebuilds exactly this line.
    float zero = -fit_.intercept() / fit_.slope();
    float edgeRate = fit_.predict(float(edgePulseUs_));
    const float topRate = fit_.predict(float(topPulseUs));
    if (edgeRate * topRate < 0.0f) {  // the line meets zero outside the band: start it at the edge
      edgeRate = 0.0f;
      zero = float(edgePulseUs_);
    }
    storeSide(edgePulseUs_, edgeRate, topPulseUs, topRate, zero);
    side_++;
    if (side_ >= 4) {
      motorsDone();
      return;
    }
    step_ = CalibStep::DeadZone;
    startSide();
  }

  void storeSide(uint16_t edgeUs, float edgeRate, uint16_t topUs, float topRate, float zeroUs) {
    // Left wheel forward turns the robot clockwise (negative yaw), right wheel forward CCW.
    const uint8_t m = sideMotor();
    const bool forward = (m == kLeftMotor) ? topRate < 0.0f : topRate > 0.0f;
    ServoSideCalib& s = rec_->servo[m][forward ? kForward : kBackward];
    s.deadZoneRateRadS = edgeRate;
    s.topRateRadS = topRate;
    s.deadZonePulseUs = edgeUs;
    s.topPulseUs = topUs;
    s.stopPulseUs = uint16_t(lroundf(zeroUs));
    s.yawSign = int8_t(signOf(topRate));
    s.reserved = 0;
  }

  void motorsDone() {
    stopMotors();
    // The stop pulse of each motor: halfway between its two zero crossings.
    for (uint8_t m = 0; m < 2; ++m) {
      ServoSideCalib& f = rec_->servo[m][kForward];
      ServoSideCalib& b = rec_->servo[m][kBackward];
      if (f.yawSign == 0 || b.yawSign == 0 || f.yawSign == b.yawSign) {
        failMotor_ = m;
        failPulseUs_ = f.topPulseUs;
        fail(Status::NoMotion);  // both sweeps turned the robot the same way
        return;
      }
      const uint16_t stop = uint16_t((uint32_t(f.stopPulseUs) + b.stopPulseUs) / 2u);
      f.stopPulseUs = b.stopPulseUs = stop;
      // A rounded foot can put a fitted line's zero past the other side's (a dead band narrower
      // than the knee): then let each line start at its own dead-zone edge, which always leaves
      // the band between them.
      if (!servoMapFromCalibration(f, b).valid()) {
        f.deadZoneRateRadS = b.deadZoneRateRadS = 0.0f;
        if (!servoMapFromCalibration(f, b).valid()) {
          failMotor_ = m;
          failPulseUs_ = f.topPulseUs;
          fail(Status::NoMotion);
          return;
        }
      }
    }
    rec_->stepsDone |= kStepDeadZone | kStepTop;
    applyMaps();
    // Turn back to the wall with a plain P controller (the PID is not tuned yet).
    faceThen(CalibStep::Tune, PidGains{3.0f, 0.0f, 0.0f});
  }

  void applyMaps() {
    ServoMap l, r;
    l = servoMapFromCalibration(rec_->servo[kLeftMotor][kForward], rec_->servo[kLeftMotor][kBackward]);
    r = servoMapFromCalibration(rec_->servo[kRightMotor][kForward], rec_->servo[kRightMotor][kBackward]);
    robot_.motors.setMaps(l, r);
  }

  // ---------------------------------------------------------------- facing the wall
  void faceThen(CalibStep next, const PidGains& g) {
    afterFace_ = next;
    pid_.setGains(g);
    pid_.reset();
    pid_.setOutputLimit(0.6f * robot_.motors.maxYawRateDps());
    enter(CalibStep::FaceWall, now_);
    settleUs_ = 0;
    lastUs_ = now_;
  }

  void face() {
    const float dtS = elapsedS(now_, lastUs_);
    lastUs_ = now_;
    const float err = angleDiffDeg(wallHeading_, yaw());
    const float rate = robot_.imu.rateDps();
    fraction_ = stepS() / cfg_.faceTimeoutS;
    settleUs_ = (absOf(err) < cfg_.faceToleranceDeg && absOf(rate) < 5.0f) ? settleUs_ + secondsToUs(dtS) : 0;
    // Settled; or, at the time limit, close enough that what follows does not suffer from it.
    if (settleUs_ >= 150000u || (stepS() > cfg_.faceTimeoutS && absOf(err) < 4.0f)) {
      robot_.motors.stop();
      CalibStep next = afterFace_;
      enter(next, now_);
      if (next == CalibStep::Tune) startTune();
      else if (next == CalibStep::GyroScale) startScale();
      else if (next == CalibStep::LinearSpeed) startSpeed();
      else finishAll();
      return;
    }
    if (stepS() > cfg_.faceTimeoutS) {
      fail(Status::Timeout);
      return;
    }
    const float cmd = pid_.updateHeading(wallHeading_, yaw(), dtS, robot_.motors.last().yawSaturated);
    robot_.motors.drive(0.0f, cmd);
  }

  // ---------------------------------------------------------------- D: tuning
  void startTune() {
    retuned_ = false;
    const float maxRate = robot_.motors.maxYawRateDps();
    if (useThesisTune()) {
#if ENCODERLESS_WITH_THESIS_MODE
      UltimateGainSearchConfig c;
      c.maxRateDps = maxRate;
      c.refineSteps = 0;  // the thesis stops at the first gain that does not oscillate
      search_ = UltimateGainSearch(c);
      search_.begin(now_, yaw());
#endif
    } else {
      RelayAutotunerConfig c;
      c.relayRateDps = cfg_.relayFraction * maxRate;
      c.hysteresisDeg = cfg_.relayHysteresisDeg;
      relay_ = RelayAutotuner(c);
      relay_.begin(now_, wallHeading_);
    }
  }

  void tune() {
    float cmd;
    bool done;
    if (useThesisTune()) {
#if ENCODERLESS_WITH_THESIS_MODE
      cmd = search_.update(now_, yaw());
      done = search_.isDone();
      fraction_ = stepS() / 20.0f;
#else
      cmd = 0.0f;
      done = true;
#endif
    } else {
      cmd = relay_.update(now_, yaw());
      done = relay_.isDone();
      fraction_ = float(relay_.cycles()) / 5.0f;
    }
    if (!done) {
      robot_.motors.drive(0.0f, cmd);
      return;
    }
    robot_.motors.stop();
    const TuningRule rule = useThesisTune() ? TuningRule::TyreusLuybenPid : cfg_.rule;
#if ENCODERLESS_WITH_THESIS_MODE
    tuning_ = useThesisTune() ? search_.result(rule) : relay_.result(rule);
#else
    tuning_ = relay_.result(rule);
#endif
    if (tuning_.status != Status::Ok && !useThesisTune() && !retuned_) {
      // A relay too weak to get the robot out of its dead band never switches: once more, harder.
      retuned_ = true;
      RelayAutotunerConfig c;
      c.relayRateDps = 0.8f * robot_.motors.maxYawRateDps();
      c.hysteresisDeg = cfg_.relayHysteresisDeg;
      relay_ = RelayAutotuner(c);
      relay_.begin(now_, wallHeading_);
      return;
    }
    if (tuning_.status != Status::Ok) {
      fail(tuning_.status);
      return;
    }
    rec_->pidKu = tuning_.ultimateGain;
    rec_->pidTuS = tuning_.ultimatePeriodS;
    rec_->pidKp = tuning_.gains.kp;
    rec_->pidKi = tuning_.gains.ki;
    rec_->pidKd = tuning_.gains.kd;
    rec_->pidRule = uint8_t(rule);
    rec_->stepsDone |= kStepPidTune;
    if (!useThesisTune()) rec_->stepsDone |= kStepRelayTuner;
    faceThen(cfg_.gyroScale && !useThesisGyro() ? CalibStep::GyroScale : CalibStep::LinearSpeed, tuning_.gains);
  }

  // ---------------------------------------------------------------- gyro scale
  // Facing the wall at distance d0, turn back by the margin, then turn steadily by 360 deg plus
  // twice the margin. The IR distance dips below d0 + band twice, symmetrically about the wall's
  // normal each time; the gyro angle between the two dips' middles is what it reads for 360 deg.
  // The ranger's filter lag shifts both middles alike (same rate, same direction) and cancels.
  void startScale() {
    const float d = robot_.ir.distanceCm();
    if (robot_.ir.status() != Status::Ok) {  // no clean reading: keep the scale, go on
      faceThen(CalibStep::LinearSpeed, tuning_.gains);
      return;
    }
    scaleLevelCm_ = d + cfg_.scaleBandCm;
    pass_ = 0;
    belowMask_ = 0;
    midCount_ = 0;
    midSum_ = 0.0f;
    for (uint8_t i = 0; i < kScaleSightings; ++i) mid_[i] = NAN;
    target_ = wallHeading_ - cfg_.scaleMarginDeg;
    pid_.reset();
    startPhase(0);  // 0: back to the start angle; 1: the measuring turn
    lastUs_ = now_;
    settleUs_ = 0;
  }

  // Each dip is crossed at kScaleLevels distance levels (d0 + band, + 2 cm, ...); the dip's middle
  // is the mean of the levels' middles, which averages the ranger's noise down.
  static const uint8_t kScaleLevels = 4;
  /// Sightings of the wall: kScaleSightings - 1 full turns between the first and the last.
  static const uint8_t kScaleSightings = 3;
  float scaleLevel(uint8_t k) const { return scaleLevelCm_ + 2.0f * float(k); }

  void scaleSighting() {
    const float d = robot_.ir.distanceCm();
    const bool seen = robot_.ir.status() == Status::Ok || robot_.ir.status() == Status::TooClose;
    const float y = yaw();
    if (pass_ >= kScaleSightings || !seen) {
      lastSeen_ = false;
      return;
    }
    // The ranger's value changes only every ~38 ms (3.4 deg at 90 deg/s): a level's crossing is
    // interpolated between the two readings around it, at the angles where each first appeared.
    if (lastSeen_ && d == lastD_) return;
    const bool wasSeen = lastSeen_;
    const float d0 = lastD_, y0 = lastY_;
    lastSeen_ = true;
    lastD_ = d;
    lastY_ = y;
    if (!wasSeen) return;
    for (uint8_t k = 0; k < kScaleLevels; ++k) {
      const float level = scaleLevel(k);
      if ((d - level) * (d0 - level) > 0.0f || d == d0) continue;
      const float yc = y0 + (level - d0) * (y - y0) / (d - d0);
      const uint8_t bit = uint8_t(1u << k);
      if (d < level) {  // going in
        belowMask_ |= bit;
        downDeg_[k] = yc;
      } else if (belowMask_ & bit) {  // coming out of a dip tens of degrees wide (not a glint)
        belowMask_ &= uint8_t(~bit);
        if (yc - downDeg_[k] > 15.0f) {
          midSum_ += 0.5f * (downDeg_[k] + yc);
          ++midCount_;
        }
      }
    }
    // The dip is over once the lowest level is left again: close this sighting.
    if (d > scaleLevel(kScaleLevels - 1) && midCount_ > 0 && belowMask_ == 0) {
      mid_[pass_++] = midSum_ / float(midCount_);
      midSum_ = 0.0f;
      midCount_ = 0;
    }
  }

  void scale() {
    const float dtS = elapsedS(now_, lastUs_);
    lastUs_ = now_;
    const float span = 360.0f * float(kScaleSightings - 1) + 2.0f * cfg_.scaleMarginDeg;
    if (phase_ == 1) {
      target_ += cfg_.scaleTurnDps * dtS;
      fraction_ = (target_ - (wallHeading_ - cfg_.scaleMarginDeg)) / span;
    }
    if (stepS() > 4.0f + 2.0f * span / cfg_.scaleTurnDps) {
      fail(Status::Timeout);
      return;
    }
    const float ff = phase_ == 1 ? cfg_.scaleTurnDps : 0.0f;
    const float cmd = ff + pid_.updateHeading(target_, yaw(), dtS, robot_.motors.last().yawSaturated);
    robot_.motors.drive(0.0f, cmd);
    if (phase_ == 0) {
      const bool there = absOf(angleDiffDeg(target_, yaw())) < 2.0f;
      settleUs_ = there ? settleUs_ + secondsToUs(dtS) : 0;
      if (settleUs_ > 200000u) {
        startPhase(1);
        target_ = yaw();
        belowMask_ = 0;
        midCount_ = 0;
        midSum_ = 0.0f;
        lastSeen_ = false;
      }
      return;
    }
    if (pass_ < kScaleSightings && target_ - (wallHeading_ - cfg_.scaleMarginDeg) < span) return;
    robot_.motors.stop();
    const float measured = scaleMeasuredDeg();
    // A MEMS gyro's scale is within +-3 %: anything further off is a bad sighting, not the gyro.
    if (pass_ == kScaleSightings && absOf(measured - 360.0f) < 12.0f) {
      const float k = 360.0f / measured;
      rec_->gyroScale *= k;
      robot_.imu.setScaleCorrection(rec_->gyroScale);
      // The normal, in the corrected frame: k times its raw angle from here.
      wallHeading_ = yaw() + k * (mid_[kScaleSightings - 1] - yaw());
    }  // else: the wall was not seen twice; the scale stays as it was
    faceThen(CalibStep::LinearSpeed, tuning_.gains);
  }

  // ---------------------------------------------------------------- E: linear speed
  // Default runs: 0 away slow, 1 toward fast, 2 away fast, 3 toward slow. Each drives with the
  // heading held until the IR distance leaves [nearCm, farCm] on its far side; the speed is the
  // slope of distance against time over that stretch. Thesis runs: away at the full speed to past
  // 35 cm, then toward at a third of it, timing 30 -> 10 cm; four times.
  void startSpeed() {
    run_ = 0;
    speedSum_ = 0.0f;
    speedFail_ = Status::Ok;
    const float maxFwd = minOf(maxForwardRadS(robot_.motors.leftMap(), robot_.motors.rightMap(), false),
                               maxForwardRadS(robot_.motors.leftMap(), robot_.motors.rightMap(), true));
    maxFwdRadS_ = maxFwd;
    for (uint8_t d = 0; d < 2; ++d) rec_->speedPointCount[d] = 0;
    pid_.setGains(tuning_.gains);
    // Every run must cross the whole stretch: start toward the wall when beyond it, away from it
    // when near its near end, and from the middle back off first (unmeasured).
    const float d0 = robot_.ir.distanceCm();
    const bool far = robot_.ir.status() == Status::OutOfRange ||
                     (robot_.ir.status() == Status::Ok && d0 > cfg_.farCm + 2.0f);
    const bool near = robot_.ir.status() == Status::TooClose ||
                      (robot_.ir.status() == Status::Ok && d0 <= cfg_.nearCm + 5.0f);
    positioning_ = !useThesisSpeed() && !far && !near;
    firstToward_ = !near;
    startRun();
  }

  bool runToward() const {
    if (useThesisSpeed()) return (run_ & 1) != 0;
    return !positioning_ && (((run_ & 1) == 0) == firstToward_);
  }
  float runCommand() const {
    if (useThesisSpeed()) return (run_ & 1) ? maxFwdRadS_ / 3.0f : maxFwdRadS_;
    // away runs take the speeds in order, toward runs start with the fastest (so a robot that
    // starts near the wall backs off slowly first and never drives into it fast twice running)
    const uint8_t n = cfg_.speedCount, k = uint8_t(run_ / 2);
    if (positioning_) return minOf(cfg_.speedsRadS[n / 2], 0.9f * maxFwdRadS_);
    const float c = cfg_.speedsRadS[runToward() ? (k + n - 1) % n : k];
    return minOf(c, 0.9f * maxFwdRadS_);
  }
  uint8_t runCount() const { return uint8_t(2 * (useThesisSpeed() ? cfg_.thesisRuns : cfg_.speedCount)); }

  void startRun() {
    pid_.reset();
    approach_ = Approach();
    approach_.reset();
    approach_.setBinUs(200000u);  // a fast run crosses the stretch in ~2 s: still 8+ bins
    approach_.setWindowUs(60000000u);
    approach_.setMinPoints(5);
    approach_.setStretch(cfg_.nearCm, cfg_.farCm, runToward() ? WallMotion::Toward : WallMotion::Away);
    markUs_ = 0;
    mark_ = 0.0f;
    startPhase(1);
    lastUs_ = now_;
  }

  void speed() {
    fraction_ = (float(run_) + 0.5f) / float(runCount());
    const float dtS = elapsedS(now_, lastUs_);
    lastUs_ = now_;
    if (phase_ == 0) {  // pause between runs
      robot_.motors.stop();
      if (phaseS() >= 0.2f) startRun();
      return;
    }
    if (phaseS() > cfg_.runTimeoutS) {
      speedFail_ = Status::Timeout;
      fail(Status::NoWall);
      return;
    }
    const bool toward = runToward();
    const float c = runCommand();
    const float cmd = pid_.updateHeading(wallHeading_, yaw(), dtS, robot_.motors.last().yawSaturated);
    robot_.motors.drive(toward ? c : -c, cmd);

    if (!irFresh_) return;
    float d = robot_.ir.distanceCm();
    bool valid = robot_.ir.status() == Status::Ok;
    const bool fitValid = valid;
    if (toward && robot_.ir.status() == Status::TooClose) {  // closer than the ranger's first 10 cm
      d = cfg_.wallMinCm;
      valid = true;
    }
    if (useThesisSpeed()) {
      thesisRun(toward, c, d, valid);
      return;
    }
    if (positioning_) {
      if ((valid && d > cfg_.farCm + 2.0f) || robot_.ir.status() == Status::OutOfRange) {
        positioning_ = false;
        robot_.motors.stop();
        startPhase(0);
      }
      return;
    }
    // The first half second is the ramp up: left out of the fit.
    if (phaseS() > 0.5f) approach_.add(now_, d, fitValid);
    const bool past = valid && (toward ? d < cfg_.nearCm : d > cfg_.farCm + 2.0f);
    const bool outOfRange = robot_.ir.status() == Status::OutOfRange && !toward;
    if (!past && !outOfRange) return;
    robot_.motors.stop();
    if (approach_.status() != Status::Ok) {
      speedFail_ = approach_.status();
      fail(Status::Outliers);
      return;
    }
    const float v = absOf(approach_.rangeRateCmPerS());
    addSpeedPoint(!toward, c, v);
    nextRun();
  }

  void thesisRun(bool toward, float c, float d, bool valid) {
    if (!toward) {
      if (valid && d > 35.0f) nextRun();
      if (robot_.ir.status() == Status::OutOfRange) nextRun();
      return;
    }
    if (!valid) return;
    if (markUs_ == 0 && d < 30.0f) {
      markUs_ = now_ | 1u;
      mark_ = d;
    } else if (markUs_ != 0 && d <= 10.0f) {
      const float v = (mark_ - d) / elapsedS(now_, markUs_);
      if (!(v > 0.0f)) {
        speedFail_ = Status::NotEnoughData;
        fail(Status::Outliers);
        return;
      }
      speedSum_ += c / v;  // the thesis's speed_k, rad/s per cm/s
      nextRun();
    }
  }

  void addSpeedPoint(bool backward, float c, float v) {
    const uint8_t d = backward ? kBackward : kForward;
    uint8_t n = rec_->speedPointCount[d];
    if (n >= kSpeedPointsMax) return;
    // keep the points ascending by command
    while (n > 0 && rec_->speed[d][n - 1].commandRadS > c) {
      rec_->speed[d][n] = rec_->speed[d][n - 1];
      --n;
    }
    rec_->speed[d][n].commandRadS = c;
    rec_->speed[d][n].speedCmS = v;
    rec_->speedPointCount[d]++;
  }

  void nextRun() {
    robot_.motors.stop();
    ++run_;
    if (run_ < runCount()) {
      startPhase(0);
      return;
    }
    if (useThesisSpeed()) {
      // One gain for both directions, as the thesis stored it.
      const float k = speedSum_ / float(cfg_.thesisRuns);
      const float c = maxFwdRadS_ / 3.0f;
      rec_->speedPointCount[kForward] = rec_->speedPointCount[kBackward] = 0;
      addSpeedPoint(false, c, c / k);
      addSpeedPoint(true, c, c / k);
    }
    rec_->stepsDone |= kStepLinearSpeed;
    faceThen(CalibStep::Done, tuning_.gains);
  }

  RobotT& robot_;
  SelfCalibrationConfig cfg_;
  CalibrationRecord* rec_ = nullptr;
  Status status_ = Status::NotStarted;
  Status speedFail_ = Status::Ok;
  CalibStep step_ = CalibStep::Idle, failedStep_ = CalibStep::Idle, afterFace_ = CalibStep::Done;
  uint32_t startUs_ = 0, stepStartUs_ = 0, phaseUs_ = 0, markUs_ = 0, lastUs_ = 0, settleUs_ = 0, now_ = 0;
  float scaleLevelCm_ = 0.0f, target_ = 0.0f, midSum_ = 0.0f;
  float downDeg_[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  uint8_t belowMask_ = 0, midCount_ = 0;
  float mid_[kScaleSightings] = {};
  uint8_t pass_ = 0, probe_ = 0;
  float lastD_ = 0.0f, lastY_ = 0.0f;
  bool lastSeen_ = false;
  bool positioning_ = false, firstToward_ = true, retuned_ = false;
  float fraction_ = 0.0f, mark_ = 0.0f, ema_ = 0.0f, wallHeading_ = 0.0f, speedSum_ = 0.0f, maxFwdRadS_ = 0.0f;
  uint16_t pulseUs_ = 0, edgePulseUs_ = 0, failPulseUs_ = 0, motorStartUs_ = 0;
  uint8_t phase_ = 0, side_ = 0, moving_ = 0, wallSeen_ = 0, run_ = 0, failMotor_ = 0xFF;
  bool edgeFound_ = false, irFresh_ = false, irPending_ = false;
  uint32_t tickUs_ = 0;
  Pid pid_;
  TuningResult tuning_ = {Status::NotStarted, 0, 0, 0, 0, 0, TuningRule::TyreusLuybenPid, {0, 0, 0}};
  // The working objects of the steps, one step at a time: each is made (assigned a fresh object)
  // where its step starts, so they share their RAM.
  struct ThesisEdges {  // B in the thesis's way: each side's dead-zone edge, for C
    uint16_t pulseUs[4];
    float rateRadS[4];
  };
  union {
    LineFit fit_;        // B/C
    ThesisEdges edges_;  // B/C, thesis
    RelayAutotuner relay_;  // D
#if ENCODERLESS_WITH_THESIS_MODE
    UltimateGainSearch search_;  // D, thesis
#endif
    ApproachSpeed<32> approach_;  // E: 6.4 s of 200 ms bins: a slow run keeps its last 20 cm
  };
  typedef ApproachSpeed<32> Approach;
  static_assert(__is_trivially_copyable(LineFit) && __is_trivially_copyable(RelayAutotuner) &&
                    __is_trivially_copyable(Approach),
                "SelfCalibration starts its union members by assignment");
#if ENCODERLESS_WITH_THESIS_MODE
  static_assert(__is_trivially_copyable(UltimateGainSearch), "see above");
#endif
};

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_SELF_CALIBRATION_H
