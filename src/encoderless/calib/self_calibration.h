// Self-calibration in front of a wall with only the gyro and the IR ranger, as one non-blocking
// state machine (the thesis's steps A-E):
//   A  gyro bias at rest;
//   B  dead zone of each motor and direction (the robot pivots on the stopped wheel, the gyro
//      sees the rotation the driven wheel causes);
//   C  top of the linear region of each motor and direction -> the servo maps;
//   D  yaw PID auto-tune (relay by default, the thesis's Kp/1.5 search as an option);
//   (beyond the thesis) the gyro's scale factor: two turns of 360 deg past the wall, which the IR
//      ranger sees three times; the angle between two sightings of the wall's normal is 360 deg;
//   E  linear speed at three speeds, forward and backward, from the slope of the IR distance while
//      driving at the wall and away from it with the heading held -> the speed model (its shape
//      between and beyond those speeds from the rates C's staircase saw).
// The robot turns back to face the wall between steps. Every step is bounded in time; a failure
// names its reason and leaves the caller's stored calibration untouched (nothing is saved here).
// Each step can also run the thesis's way (SelfCalibrationConfig::thesis()), so both can be
// compared on the same robot.
//
// ENCODERLESS_WITH_THESIS_MODE (0 or 1) says whether the thesis-faithful paths are compiled in.
// Default: 1 on the host (tests, simulator), 0 on AVR, where they would cost ~3 KB of flash an
// Uno does not have; a sketch that wants them on a board defines it as 1 before including
// Encoderless.h. Without them, a configuration asking for one fails at begin() with
// InvalidArgument.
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
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "../control/pid.h"
#include "../control/relay_autotuner.h"
#include "../control/tuning_rules.h"
#if ENCODERLESS_WITH_THESIS_MODE
#include "../control/ultimate_gain_search.h"
#endif
#include "../core/angle.h"
#include "../core/line_fit.h"
#include "../core/numeric.h"
#include "../core/stats.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "../motor/mixer.h"
#include "../motor/servo_map.h"
#include "../sense/sharp_ir_model.h"
#include "calibration_maps.h"
#include "calibration_record.h"
#include "speed_run_fit.h"

namespace encoderless {

/// Where the procedure is. Values are stable (printed in reports).
enum class CalibStep : uint8_t {
  Idle = 0,
  WallCheck,    ///< a wall must be seen within 10-60 cm before anything moves
  Gyro,         ///< A
  DeadZone,     ///< B
  TopSpeed,     ///< C
  Tune,         ///< D
  LinearSpeed,  ///< E
  FaceWall,     ///< turning back to the starting heading between steps
  Done,
  Failed,
  GyroScale     ///< two slow turns past the wall and back to it: the gyro's scale factor
};

inline FlashStr toString(CalibStep s) {
  // One packed string: a switch over eleven names costs a table of pointers and a jump.
  return packedFlashString(ENCODERLESS_FSTR("idle\0wall check\0A gyro at rest\0B dead zones\0C top speeds\0"
                                            "D yaw PID tuning\0E linear speed\0facing the wall\0done\0failed\0"
                                            "gyro scale at the wall"),
                           uint8_t(s) <= uint8_t(CalibStep::GyroScale) ? uint8_t(s) : uint8_t(CalibStep::Failed));
}

/// What a sketch may choose; the procedure's other numbers are the constants below (nobody tuned
/// them per robot, and as constants they cost neither RAM nor a constructor).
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

  TuningRule rule = TuningRule::TyreusLuybenPid;  ///< D: the rule from Ku, Tu to the PID gains
  bool gyroScale = true;  ///< measure the gyro's scale factor (default mode only)
  /// E: per-wheel commands measured, 0.01 rad/s, strictly ascending (clamped to the motors' limit), each
  /// once toward the wall and once away: they scale the speed model, whose kSpeedPointsMax points
  /// lie evenly up to the fastest. The model's shape comes from the B/C staircase, so the runs only
  /// measure one constant per direction: two runs are enough, and a third at 0.35 rad/s (11 s of
  /// driving) did not make the virtual robots more accurate.
  uint8_t speedsCentiRadS[3] = {50, 100, 100};
  uint8_t speedCount = 2;  ///< 2..3

  // wall check
  static constexpr uint8_t wallMinCm = 10, wallMaxCm = 60;  // past ~60 cm a wall and no wall read alike
  static constexpr uint32_t wallTimeoutUs = 1500000;
  // A
  static constexpr float gyroWindowS = 2.5f;  ///< averaging window at rest, s
  static constexpr float gyroTimeoutS = 30.0f;
  // B/C: a staircase out of the dead band, least squares over the linear part
  static constexpr uint16_t startPulseUs = 1490;  ///< a pulse inside the dead band of a typical servo, us
  static constexpr uint8_t stepUs = 10;           ///< pulse step, us
  static constexpr uint32_t stepHoldUs = 60000;   ///< each step is held this long (in gyro samples) ...
  static constexpr uint32_t measureUs = 30000;    ///< ... and the rate is the mean over its last 30 ms
  static constexpr uint32_t measurePartUs = 10000;  ///< ... and its thirds', for the settling it missed
  static constexpr float motionRadS = 0.06f;      ///< |rate| above this = the wheel moves (dead-zone edge)
  static constexpr float topRadS = 1.1f;          ///< stop the staircase once |rate| reaches this
  static constexpr uint16_t maxSweepUs = 400;     ///< give up (NoMotion) this far from startPulseUs
  static constexpr uint32_t spinDownUs = 300000;  ///< both wheels stopped this long between sides
  // D
  static constexpr float relayFraction = 0.5f;  ///< relay amplitude as a fraction of the max yaw rate
  static constexpr float relayHysteresisDeg = 0.5f;
  // facing the wall
  static constexpr float faceToleranceDeg = 1.0f;
  static constexpr uint32_t faceTimeoutUs = 6000000;
  // gyro scale
  static constexpr float scaleTurnDps = 100.0f;  ///< rate of the measuring turn, deg/s
  static constexpr float scaleMarginDeg = 60.0f; ///< the turn starts this far before the wall's normal
  static constexpr float scaleBandCm = 4.0f;     ///< the wall is "seen" closer than the facing distance + this
  // E
  static constexpr float nearCm = 16.0f, farCm = 35.0f;  ///< the stretch the IR regression uses
  /// A run's start-up left out of its fit: a new command acts at the servos' next 50 Hz frame
  /// (20 ms), the wheels then lag first order (~23 ms, the thesis's step response: 1 % left after
  /// 4.6 lags, ~105 ms), and a reading shows the distance of up to one ranger period (38 ms)
  /// before. Runs that start inside the stretch lose what this leaves out, ~1 cm per 0.1 s at
  /// 10 cm/s (0.5 s cost the fast away runs ~4.5 of their ~19 cm).
  static constexpr uint32_t runSettleUs = 200000;
  static constexpr uint32_t runTimeoutUs = 20000000;
  // thesis mode
  static constexpr float thesisSettleDegPerMin = 0.5f;
  static constexpr float thesisSettleTimeoutS = 60.0f;
  static constexpr uint16_t thesisStartPulseUs = 1472;
  static constexpr uint32_t thesisStepUs = 50000;
  static constexpr float thesisMotionRadS = 0.15f;
  static constexpr uint16_t thesisTopLowUs = 1300, thesisTopHighUs = 1650;
  static constexpr uint8_t thesisRuns = 4;
};

/// Runs the calibration on a Robot (robot.h): its imu, motors, ir, and the two servos directly.
/// Usage: begin(now, record) then update(now) every loop until isDone(); the record is filled as
/// the steps succeed (the procedure keeps only a pointer to it). While it runs nothing else may
/// drive the motors.
template <class RobotT>
class SelfCalibration {
  typedef SelfCalibrationConfig Cfg;

 public:
  /// The procedure runs (and drives) at most this often; update() may be called faster.
  static const uint32_t kControlPeriodUs = 5000;

  explicit SelfCalibration(RobotT& robot, const SelfCalibrationConfig& cfg = SelfCalibrationConfig())
      : robot_(robot), cfg_(cfg), stair_() {}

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
    speedFail_ = Status::Ok;
    failMotor_ = 0xFF;
    failPulseUs_ = 0;
    wallSeen_ = 0;
    tuning_.status = Status::NotStarted;
    scaleSightings_ = 0;
    scaleMeasuredDeg_ = NAN;
    out.stepsDone = 0;
    robot_.imu.setScaleCorrection(out.gyroScale);  // the scale step measures relative to it
    robot_.ir.setModel(SharpIrModel(out.irKVoltCm, out.irCVolt));  // this sensor's fit, if stored
    robot_.motors.stop();
    robot_.imu.setStationary(false);
    enter(CalibStep::WallCheck);
    if (thesisRefused()) fail(Status::InvalidArgument);  // a thesis path was asked for and is not compiled in
  }

  /// Advance; call every loop. Also updates the robot's imu and ir. Returns Busy, then Ok or the
  /// failure (NoWall, Moved, NoMotion, NoOscillation, Timeout, a sensor/bus status...).
  Status update(uint32_t nowUs) {
    if (status_ != Status::Busy) return status_;
    robot_.imu.update(nowUs);
    if (uint8_t(uint8_t(step_) - uint8_t(CalibStep::DeadZone)) < 2) stairMark();  // B, C: at each gyro sample
    if (robot_.ir.update(nowUs)) {
      irPending_ = true;
      // The wall sightings are timed at the reading itself, not at the next control step.
      if (step_ == CalibStep::GyroScale && phase_ == 1) scaleSighting();
    }
    // Control at the gyro's own pace: a sketch loop far faster than the gyro would make the PID's
    // derivative see a staircase of spikes.
    const uint32_t dt = elapsedUs(nowUs, tickUs_);
    if (dt < kControlPeriodUs) return status_;
    dtUs_ = dt;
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
  /// Progress of the current step, 0..1: the time in it against what it takes on a GNBot-like
  /// robot (B and C count as one step).
  float fraction() const {
    // Deciseconds per step, halved (CalibStep order): a table is smaller than a formula per step.
    static const uint8_t kHalfDs[]
#if defined(__AVR__)
        PROGMEM
#endif
        = {1, 1, 13, 28, 28, 3, 65, 2, 1, 1, 42};
    const uint8_t i = uint8_t(step_) < sizeof kHalfDs ? uint8_t(step_) : 0;
    return minOf(float(elapsedUs(now_, stepStartUs_)) / (float(uint8_t(detail::flashByte(reinterpret_cast<const char*>(&kHalfDs[i])))) * 2e5f), 1.0f);
  }
  /// Seconds since begin().
  float elapsedSeconds(uint32_t nowUs) const { return elapsedS(nowUs, startUs_); }
  /// For NoMotion: the motor (kLeftMotor/kRightMotor) and the last pulse tried (us).
  uint8_t failedMotor() const { return failMotor_; }
  uint16_t failedPulseUs() const { return failPulseUs_; }
  /// The heading (deg) the robot faced the wall with, after step A.
  float wallHeadingDeg() const { return wallHeading_; }
  /// Gyro-scale step: wall sightings found (kScaleSightings = measured) and the gyro angle
  /// between two sightings a turn apart (deg; NaN until measured).
  uint8_t scaleSightings() const { return scaleSightings_; }
  float scaleMeasuredDeg() const { return scaleMeasuredDeg_; }
  /// Ku/Tu of step D (status Ok when it succeeded; NotStarted before it ran).
  const TuningResult& tuning() const { return tuning_; }
  /// Step E in the default mode, once it is done (until the next begin()): the speed (cm/s)
  /// the wall run at configured speed i measured toward the wall (backward = false) or away, and
  /// that run's per-wheel command (rad/s).
  float runSpeedCmS(bool backward, uint8_t i) const { return runs_.speedCmS[backward ? kBackward : kForward][i]; }
  float runCommandRadS(uint8_t i) const { return runCommandAt(i); }

  /// One readable line for the failure, e.g. "left motor did not move up to 1700 us".
  template <class Out>
  void printFailure(Out& out) const {
    switch (status_) {
      case Status::NoWall:
        static_assert(Cfg::wallMinCm == 10 && Cfg::wallMaxCm == 60, "the text below gives the wall range");
        out.print(ENCODERLESS_FSTR("no wall within 10-60 cm"));
        return;
      case Status::Moved: out.print(ENCODERLESS_FSTR("robot moved during gyro calibration")); return;
      case Status::NoMotion:
        out.print(failMotor_ == kLeftMotor ? ENCODERLESS_FSTR("left") : ENCODERLESS_FSTR("right"));
        out.print(ENCODERLESS_FSTR(" motor did not move up to "));
        out.print(unsigned(failPulseUs_));
        out.print(ENCODERLESS_FSTR(" us"));
        return;
      case Status::NoOscillation: out.print(ENCODERLESS_FSTR("no sustained oscillation at any gain")); return;
      case Status::InvalidArgument:
        if (failedStep_ == CalibStep::Done && rec_ && rec_->problem()) {
          out.print(ENCODERLESS_FSTR("implausible result: "));
          out.print(rec_->problem());
          return;
        }
        if (thesisRefused()) {
          out.print(ENCODERLESS_FSTR("thesis mode not compiled in (ENCODERLESS_WITH_THESIS_MODE)"));
          return;
        }
        break;
      default: break;
    }
    out.print(toString(failedStep_));
    out.print(ENCODERLESS_FSTR(": "));
    out.print(toString(status_));
    if (speedFail_ != Status::Ok) {
      out.print(ENCODERLESS_FSTR(" (speed run: "));
      out.print(toString(speedFail_));
      out.print(ENCODERLESS_FSTR(")"));
    }
  }

 private:
  // ---------------------------------------------------------------- plumbing
#if ENCODERLESS_WITH_THESIS_MODE
  bool thesisRefused() const { return false; }
#else
  bool thesisRefused() const { return cfg_.thesisGyro || cfg_.thesisMotors || cfg_.thesisTune || cfg_.thesisSpeed; }
#endif

  void enter(CalibStep s) {
    step_ = s;
    failedStep_ = s;
    stepStartUs_ = now_;
    phase_ = 0;
  }

  void fail(Status why) {
    robot_.motors.stop();
    failedStep_ = step_;
    step_ = CalibStep::Failed;
    status_ = why;
  }

  void failMotor(uint8_t motor, uint16_t pulseUs) {
    failMotor_ = motor;
    failPulseUs_ = pulseUs;
    fail(Status::NoMotion);
  }

  void finishAll() {
    robot_.motors.stop();
    rec_->calibrationDurationS = elapsedS(now_, startUs_);
    rec_->libraryVersion = kCalibrationLibraryVersion;
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisGyro && cfg_.thesisMotors && cfg_.thesisTune && cfg_.thesisSpeed) rec_->stepsDone |= kStepThesisMode;
#endif
    step_ = CalibStep::Done;
    status_ = Status::Ok;
    if (!rec_->isPlausible()) {
      status_ = Status::InvalidArgument;
      failedStep_ = CalibStep::Done;
    }
  }

  uint32_t stepUs() const { return elapsedUs(now_, stepStartUs_); }
  uint32_t phaseUs() const { return elapsedUs(now_, phaseUs_); }
  void startPhase(uint8_t p) {
    phase_ = p;
    phaseUs_ = now_;
  }
  float yaw() const { return robot_.imu.yawDeg(); }
  float dtS() const { return float(dtUs_) * 1e-6f; }
  void markYaw() {
    mark_ = yaw();
    markUs_ = now_;
  }
  /// Yaw rate since markYaw(), rad/s.
  ENCODERLESS_AVR_NOINLINE float markedRateRadS() const { return degToRad(yaw() - mark_) / elapsedS(now_, markUs_); }

  void driveOne(uint8_t motor, uint16_t us) {
    if (motor == kLeftMotor) {
      robot_.rightServo().stop();
      robot_.leftServo().writeMicroseconds(us);
    } else {
      robot_.leftServo().stop();
      robot_.rightServo().writeMicroseconds(us);
    }
  }
  void stopMotors() {
    robot_.leftServo().stop();
    robot_.rightServo().stop();
  }

  /// Drive at `forwardRadS` (per wheel, signed) while the PID holds `targetDeg`, plus a
  /// feed-forward yaw rate: the one control law of facing, the scale turn and the speed runs.
  ENCODERLESS_AVR_NOINLINE void steer(float targetDeg, float feedForwardDps, float forwardRadS) {
    const float cmd = pid_.updateHeading(targetDeg, yaw(), dtS(), robot_.motors.last().yawSaturated);
    robot_.motors.drive(forwardRadS, feedForwardDps + cmd);
  }

  /// The IR reading as the steps use it: true with its distance when Ok (and, with tooClose,
  /// when closer than the ranger's first 10 cm, reported as wallMinCm).
  bool irCm(float& d, bool tooClose = false) const {  // an Ok distance is positive (10-80 cm)
    d = robot_.ir.distanceCm();
    const Status s = robot_.ir.status();
    if (tooClose && s == Status::TooClose) {
      d = Cfg::wallMinCm;
      return true;
    }
    return s == Status::Ok;
  }

  // ---------------------------------------------------------------- wall check
  void wallCheck() {
    float d;
    const bool ok = irCm(d) && !detail::lessPositive(d, Cfg::wallMinCm) && !detail::lessPositive(float(Cfg::wallMaxCm), d);
    if (!ok) wallSeen_ = 0;
    else if (irFresh_ && ++wallSeen_ >= 5) {  // five fresh readings in a row: a wall, not a glint
      startGyro();
      return;
    }
    if (stepUs() > Cfg::wallTimeoutUs) fail(Status::NoWall);
  }

  // ---------------------------------------------------------------- A: gyro
  void startGyro() {
    enter(CalibStep::Gyro);
    stopMotors();
    robot_.imu.calibrationConfig().windowS = Cfg::gyroWindowS;
    robot_.imu.calibrationConfig().timeoutS = Cfg::gyroTimeoutS;
    robot_.imu.calibrateAtRest(now_);
  }

  void gyro() {
    if (phase_ == 0) {
      const Status s = robot_.imu.calibrationStatus();
      if (s == Status::Busy) return;
      if (s != Status::Ok) {
        fail(s);
        return;
      }
      rec_->gyroBiasDps = robot_.imu.biasDps();
#if ENCODERLESS_WITH_THESIS_MODE
      if (cfg_.thesisGyro) {
        // The thesis: every ~200 ms, drift rate in deg/min into an EMA (0.6 old, 0.4 new) starting
        // at 10; settled at <= 0.5 deg/min.
        startPhase(1);
        ema_ = 10.0f;
        mark_ = yaw();
        return;
      }
#endif
      gyroDone();
      return;
    }
#if ENCODERLESS_WITH_THESIS_MODE
    if (float(stepUs()) * 1e-6f > Cfg::gyroTimeoutS + Cfg::thesisSettleTimeoutS) {
      fail(Status::Timeout);
      return;
    }
    if (phaseUs() < 200000u) return;
    const float rate = absOf(yaw() - mark_) / (float(phaseUs()) * 1e-6f) * 60.0f;
    ema_ = 0.6f * ema_ + 0.4f * rate;
    mark_ = yaw();
    phaseUs_ = now_;
    if (ema_ <= Cfg::thesisSettleDegPerMin) gyroDone();
#endif
  }

  void gyroDone() {
    rec_->stepsDone |= kStepGyro;
    memset(rec_->speed, 0, sizeof rec_->speed);  // the staircase's shape goes here (no shape: zeros)
    stair_ = StairState();
    wallHeading_ = yaw();
    side_ = 0;
    enter(CalibStep::DeadZone);
    startSide();
  }

  // ---------------------------------------------------------------- B + C: motors
  // Sides in order: left forward, left backward, right forward, right backward. Which pulse side is
  // "forward" is not known yet: side 0/2 sweep down from the start pulse, 1/3 up; the learned yaw
  // sign says afterwards which one rolled the wheel forward (left forward turns the robot CW).
  uint8_t sideMotor() const { return side_ >> 1; }
  int16_t sideStepUs() const { return (side_ & 1) ? int16_t(Cfg::stepUs) : -int16_t(Cfg::stepUs); }

  void startSide() {
    stopMotors();
    startPhase(0);  // spin down
    edgeFound_ = false;
    moving_ = 0;
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisMotors) {  // the thesis keeps its edges where the fit would be
      pulseUs_ = Cfg::thesisStartPulseUs;
      return;
    }
#endif
    stair_.fit.reset();
    stair_.perThird = uint8_t(clamp(float(Cfg::measurePartUs) * 1e-6f / robot_.imu.samplePeriodS() + 0.5f, 1.0f, 20.0f));
    // The first side of a motor first makes sure its start pulse stands still (a servo whose
    // dead band is narrow or off-centre may turn there); the second side reuses that pulse.
    if ((side_ & 1) == 0) {
      motorStartUs_ = Cfg::startPulseUs;
      probe_ = 1;
    }
    pulseUs_ = motorStartUs_;
    step_ = CalibStep::DeadZone;
  }

  void motors() {
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisMotors) {
      thesisMotors();
      return;
    }
#endif
    if (phase_ == 0) {  // wheels spinning down after the previous side
      if (phaseUs() < Cfg::spinDownUs) return;
      stairCommand();
      return;
    }
    if (phase_ <= 4) {  // stairMark() has marks to take
      if (phaseUs() > 4 * Cfg::stepHoldUs) fail(Status::Timeout);  // the gyro stopped sending samples
      return;
    }
    const float rateRadS = stairRateRadS(0, 3);
    const bool moves = absOf(rateRadS) > Cfg::motionRadS;
    if (probe_ > 0) {
      if (!moves) {  // still: sweep from here
        probe_ = 0;
        motorStartUs_ = pulseUs_;
      } else if (probe_ > 8) {  // turns at every pulse within +-80 us: no dead band to start from
        failMotor(sideMotor(), pulseUs_);
        return;
      } else {  // try -20, +20, -40, +40 ... us around the configured start
        const int16_t off = int16_t(20 * ((probe_ + 1) / 2));
        pulseUs_ = uint16_t(int16_t(Cfg::startPulseUs) + ((probe_ & 1) ? -off : off));
        ++probe_;
        stopMotors();
        startPhase(0);
        return;
      }
    }
    if (moves) {
      if (++moving_ >= 2 && !edgeFound_) {
        // Two moving steps in a row: the first was the edge.
        edgeFound_ = true;
        edgePulseUs_ = uint16_t(int16_t(pulseUs_) - sideStepUs());
        step_ = CalibStep::TopSpeed;
      }
      // The thirds' magnitudes (a moving step's thirds all turn the way its mean does: the
      // wheel speeds up within a step, from a speed of that sign or standing still).
      float m[3];
      for (uint8_t j = 0; j < 3; ++j) m[j] = absOf(stairRateRadS(j, uint8_t(j + 1)));
      stair_.settling.add(m[0], m[1], m[2]);
      const uint8_t i = stair_.fit.count();
      if (i < kSweepMax) {
        stair_.rate[i] = uint16_t(minOf(absOf(rateRadS), 7.9f) * (1.0f / kStairUnit));
        stair_.lack[i] = int16_t(clamp(m[2] - m[0], -3.9f, 3.9f) * (1.0f / kStairUnit));
      }
      stair_.fit.add(float(pulseUs_), rateRadS);
      if (edgeFound_ && stair_.fit.count() >= 4 && absOf(rateRadS) >= Cfg::topRadS) {
        sideFitted();
        return;
      }
    } else {
      moving_ = 0;
      if (!edgeFound_) stair_.fit.reset();
    }
    const int16_t next = int16_t(pulseUs_) + sideStepUs();
    if (absOf(int16_t(next - int16_t(motorStartUs_))) > int16_t(Cfg::maxSweepUs)) {
      if (edgeFound_ && stair_.fit.count() >= 4) {  // a weak servo: its top is where the sweep ends
        sideFitted();
        return;
      }
      failMotor(sideMotor(), pulseUs_);
      return;
    }
    pulseUs_ = uint16_t(next);
    stairCommand();
  }

  // A step of the staircase starts: the pulse goes out, and the step is timed by the gyro's
  // samples from here on (stairMark()).
  void stairCommand() {
    startPhase(1);
    stair_.startSamples = gyroSamples();
    driveOne(sideMotor(), pulseUs_);
  }

  // Phase 1 to 4 of a step: the marks 3, 4, 5 and 6 thirds' worth of gyro samples after its
  // command (30, 40, 50 and 60 ms; 6, 8, 10, 12 samples at 200 Hz): the starts of the measuring
  // window's thirds (see sweepShape()) and its end. Taken at update()'s call that brought the
  // sample, not at the next control step: thirds marked at control steps would be as unequal as
  // those steps' spacing and the samples' (5 and 6 ms apart: one third three samples, the next
  // one), and sweepShape() needs them equal.
  void stairMark() {
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisMotors) return;
#endif
    static_assert(Cfg::stepHoldUs == 2 * Cfg::measureUs && Cfg::measureUs == 3 * Cfg::measurePartUs,
                  "the marks below are thirds of the last half of a step");
    if (phase_ < 1 || phase_ > 4) return;
    const uint8_t n = gyroSamples();
    if (uint8_t(n - stair_.startSamples) < uint8_t((2 + phase_) * stair_.perThird)) return;
    stair_.markDeg[phase_ - 1] = yaw();
    stair_.markSamples[phase_ - 1] = n;
    ++phase_;
  }

  /// The gyro's sample count, low byte (a staircase step spans 12 samples at 200 Hz).
  uint8_t gyroSamples() const { return uint8_t(robot_.imu.counters().samples); }
  /// Mean yaw rate, rad/s, between two of a staircase step's marks: over the gyro's samples, not
  /// the control steps' times (a third is two samples, and a control step just after a sample
  /// instead of just before one would make it three).
  ENCODERLESS_AVR_NOINLINE float stairRateRadS(uint8_t from, uint8_t to) const {
    const uint8_t n = uint8_t(stair_.markSamples[to] - stair_.markSamples[from]);
    return degToRad(stair_.markDeg[to] - stair_.markDeg[from]) / (float(n ? n : 1) * robot_.imu.samplePeriodS());
  }

  // The side's top is the pulse just measured (pulseUs_).
  void sideFitted() {
    const LineFit& fit_ = stair_.fit;
    if (!fit_.valid() || fit_.slope() == 0.0f) {
      failMotor(sideMotor(), pulseUs_);
      return;
    }
    // The least-squares line over the moving steps: where it meets zero is the dead-zone edge of
    // the map; stored as two points on the line so the record rebuilds exactly this line.
    float zero = fit_.meanX() - fit_.meanY() / fit_.slope();
    float edgeRate = fit_.predict(float(edgePulseUs_));
    const float topRate = fit_.predict(float(pulseUs_));
    if (edgeRate * topRate < 0.0f) {  // the line meets zero outside the band: start it at the edge
      edgeRate = 0.0f;
      zero = float(edgePulseUs_);
    }
    storeSide(edgePulseUs_, edgeRate, pulseUs_, topRate, zero);
    sweepShape(ServoMap::lineThrough(edgePulseUs_, edgeRate, pulseUs_, topRate), topRate < 0.0f);
    nextSide();
  }

  void nextSide() {
    if (++side_ >= 4) {
      motorsDone();
      return;
    }
    startSide();
  }

  // The speed model's shape from the staircase (beyond the thesis). A wheel's rim speed is the
  // separation times its yaw-rate contribution, so the robot's speed at a forward command x is
  // proportional to the rate the two wheels truly give at the pulses their maps choose for x. The
  // map is one line per direction and a servo's response is not (a rounded foot, a knee, flats
  // in between): at some commands the wheels give 10 % more than asked, at others less. The
  // staircase saw the true rates, 10 us apart: the rate at the pulse the map gives for each
  // speed-model command is summed into that point (two motors per wheel direction) until step E
  // scales the sums to cm/s.
  //
  // A step's rate is measured before the wheel has settled: the pulse acts at the servo's next
  // frame, then the wheel lags, so the step still lacks part of its change from the step before.
  // How much depends on where the command fell against the frames (and on a control step that came
  // late), so it differs from step to step and from side to side; each step's thirds show its own
  // (StairSettling): the points sum the thirds' m3 - m1 at them too, and motorsDone() adds the
  // factor pooled over the four sides' steps times them. Until then each point's command holds
  // that sum (the command is gridCommand(j), known at any time; the RAM is not to spare).
  void sweepShape(const ServoDirection& line, bool negative) {
    const uint8_t m = sideMotor();
    const uint8_t d = (m == kLeftMotor) == negative ? kForward : kBackward;
    const uint8_t n = uint8_t(minOf(uint16_t(stair_.fit.count()), uint16_t(kSweepMax)));
    if (!line.valid()) return;
    const float usPerRadS = (line.topPulseUs - line.zeroPulseUs) / absOf(line.topRateRadS);
    const float k0 = (line.zeroPulseUs - float(edgePulseUs_)) / float(sideStepUs());  // <= 0
    for (uint8_t j = 0; j < kSpeedPointsMax; ++j) {
      // steps from the edge (the staircase's first sample) to the map's pulse for point j
      float lack;
      const float g = stairRateAt(stair_.rate, stair_.lack, n, k0 + gridCommand(j) * usPerRadS / float(sideStepUs()), k0, &lack);
      SpeedPoint& p = rec_->speed[d][j];
      if (m == kLeftMotor) p.speedCmS = p.commandRadS = 0.0f;
      p.speedCmS += 0.5f * g;
      p.commandRadS += 0.5f * lack;
    }
  }
  /// The settling the four sides' staircases missed (sweepShape()), added to the shape; the
  /// points get their commands.
  void settleShape() {
    const float f = stair_.settling.factor();
    for (uint8_t d = 0; d < 2; ++d)
      for (uint8_t j = 0; j < kSpeedPointsMax; ++j) {
        SpeedPoint& p = rec_->speed[d][j];
        p.speedCmS += f * p.commandRadS;
        p.commandRadS = gridCommand(j);
      }
  }
  /// Command of speed-model point j: kSpeedPointsMax points evenly up to the fastest run's command.
  float gridCommand(uint8_t j) const {
    return float(cfg_.speedsCentiRadS[cfg_.speedCount - 1]) * (0.01f / float(kSpeedPointsMax)) * float(j + 1);
  }

  void storeSide(uint16_t edgeUs, float edgeRate, uint16_t topUs, float topRate, float zeroUs) {
    // Left wheel forward turns the robot clockwise (negative yaw), right wheel forward CCW.
    const uint8_t m = sideMotor();
    const bool negative = topRate < 0.0f;
    const bool forward = (m == kLeftMotor) == negative;
    ServoSideCalib& s = rec_->servo[m][forward ? kForward : kBackward];
    s.deadZoneRateRadS = edgeRate;
    s.topRateRadS = topRate;
    s.deadZonePulseUs = edgeUs;
    s.topPulseUs = topUs;
    s.stopPulseUs = uint16_t(zeroUs + 0.5f);
    s.yawSign = negative ? -1 : 1;
    s.reserved = 0;
  }

  void motorsDone() {
    stopMotors();
    ServoMap maps[2];
    // The stop pulse of each motor: halfway between its two zero crossings.
    for (uint8_t m = 0; m < 2; ++m) {
      ServoSideCalib& f = rec_->servo[m][kForward];
      ServoSideCalib& b = rec_->servo[m][kBackward];
      if (f.yawSign == b.yawSign) {  // both sweeps turned the robot the same way
        failMotor(m, f.topPulseUs);
        return;
      }
      f.stopPulseUs = b.stopPulseUs = uint16_t((uint32_t(f.stopPulseUs) + b.stopPulseUs) / 2u);
      // A rounded foot can put a fitted line's zero past the other side's (a dead band narrower
      // than the knee): then let each line start at its own dead-zone edge, which always leaves
      // the band between them.
      for (uint8_t attempt = 0;; ++attempt) {
        maps[m] = servoMapFromCalibration(f, b);
        if (maps[m].valid()) break;
        if (attempt) {
          failMotor(m, f.topPulseUs);
          return;
        }
        f.deadZoneRateRadS = b.deadZoneRateRadS = 0.0f;
      }
    }
    rec_->stepsDone |= kStepDeadZone | kStepTop;
#if ENCODERLESS_WITH_THESIS_MODE
    if (!cfg_.thesisMotors)
#endif
      settleShape();
    robot_.motors.setMaps(maps[0], maps[1]);
    // Turn back to the wall with a plain P controller (the PID is not tuned yet).
    faceThen(CalibStep::Tune, PidGains{3.0f, 0.0f, 0.0f});
  }

#if ENCODERLESS_WITH_THESIS_MODE
  // The thesis: 1 us steps every 50 ms until |rate| >= 0.15 rad/s (dead-zone edge); later the
  // top pulse is held 0.5 s and its rate measured over the next 0.5 s.
  void thesisMotors() {
    if (step_ == CalibStep::DeadZone) {
      if (phase_ == 0) {
        if (phaseUs() < Cfg::spinDownUs) return;
        startPhase(1);
        markYaw();
        driveOne(sideMotor(), pulseUs_);
        return;
      }
      if (elapsedUs(now_, markUs_) < Cfg::thesisStepUs) return;
      const float rateRadS = markedRateRadS();
      markYaw();
      if (absOf(rateRadS) >= Cfg::thesisMotionRadS) {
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
      const int16_t next = int16_t(pulseUs_) + ((side_ & 1) ? 1 : -1);
      if (absOf(int16_t(next - int16_t(Cfg::thesisStartPulseUs))) > int16_t(Cfg::maxSweepUs)) {
        failMotor(sideMotor(), pulseUs_);
        return;
      }
      pulseUs_ = uint16_t(next);
      driveOne(sideMotor(), pulseUs_);
      return;
    }
    // C: tops
    const uint16_t top = (side_ & 1) ? Cfg::thesisTopHighUs : Cfg::thesisTopLowUs;
    if (phase_ == 0) {
      if (phaseUs() < Cfg::spinDownUs) return;
      startPhase(1);
      driveOne(sideMotor(), top);
      return;
    }
    if (phase_ == 1 && phaseUs() >= 500000u) {
      phase_ = 2;
      markYaw();
      return;
    }
    if (phase_ != 2 || elapsedUs(now_, markUs_) < 500000u) return;
    const float topRate = markedRateRadS();
    const ServoDirection d = ServoMap::lineThrough(edges_.pulseUs[side_], edges_.rateRadS[side_], top, topRate);
    if (!d.valid()) {
      failMotor(sideMotor(), top);
      return;
    }
    storeSide(edges_.pulseUs[side_], edges_.rateRadS[side_], top, topRate, d.zeroPulseUs);
    stopMotors();
    startPhase(0);
    if (++side_ >= 4) motorsDone();
  }
#endif

  // ---------------------------------------------------------------- facing the wall
  void faceThen(CalibStep next, const PidGains& g) {
    pid_.setGains(g);
    pid_.setOutputLimit(0.6f * robot_.motors.maxYawRateDps());
    pid_.reset();
    afterFace_ = next;
    enter(CalibStep::FaceWall);
    settleUs_ = stillUs_ = 0;
  }

  void face() {
    const float err = absOf(angleDiffDeg(wallHeading_, yaw()));
    // (magnitudes: compared as integers, see orderedLess in core/numeric.h)
    const bool still = orderedLess(absOf(robot_.imu.rateDps()), 5.0f), close = orderedLess(err, 4.0f);
    settleUs_ = (orderedLess(err, Cfg::faceToleranceDeg) && still) ? settleUs_ + dtUs_ : 0;
    stillUs_ = still && close ? stillUs_ + dtUs_ : 0;
    const bool late = stepUs() > Cfg::faceTimeoutUs;
    // Settled; or standing close enough that what follows does not suffer from it (a P
    // controller's last degree may ask for less than the servos' dead bands let through), for half
    // a second or at the time limit.
    if (settleUs_ >= 150000u || (close && (late || stillUs_ >= 500000u))) {
      robot_.motors.stop();
      const CalibStep next = afterFace_;
      enter(next);
      if (next == CalibStep::Tune) startTune();
      else if (next == CalibStep::GyroScale) startScale();
      else if (next == CalibStep::LinearSpeed) startSpeed();
      else finishAll();
      return;
    }
    if (late) {
      fail(Status::Timeout);
      return;
    }
    steer(wallHeading_, 0.0f, 0.0f);
  }

  // ---------------------------------------------------------------- D: tuning
  void startTune() {
    retuned_ = false;
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisTune) {
      UltimateGainSearchConfig c;
      c.maxRateDps = robot_.motors.maxYawRateDps();
      c.refineSteps = 0;  // the thesis stops at the first gain that does not oscillate
      // ... and judged a trial by its crossings past the noise band alone: at the start gain the
      // loop is a limit cycle whose peaks jitter (1.8-2.9 deg over 20 half-cycles), which the decay
      // test can read as decay.
      c.sustainRatio = 0.0f;
      search_ = UltimateGainSearch(c);
      search_.begin(now_, yaw());
      return;
    }
#endif
    startRelay(Cfg::relayFraction);
  }

  void startRelay(float fraction) {
    RelayAutotunerConfig c;
    c.relayRateDps = fraction * robot_.motors.maxYawRateDps();
    c.hysteresisDeg = Cfg::relayHysteresisDeg;
    relay_ = RelayAutotuner(c);
    relay_.begin(now_, wallHeading_);
  }

  void tune() {
    TuningRule rule = cfg_.rule;
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisTune) {
      const float cmd = search_.update(now_, yaw());
      if (!search_.isDone()) {
        robot_.motors.drive(0.0f, cmd);
        return;
      }
      rule = TuningRule::TyreusLuybenPid;
      tuning_ = search_.result(rule);
    } else
#endif
    {
      const float cmd = relay_.update(now_, yaw());
      if (!relay_.isDone()) {
        robot_.motors.drive(0.0f, cmd);
        return;
      }
      tuning_ = relay_.result(rule);
      if (tuning_.status != Status::Ok && !retuned_) {
        // A relay too weak to get the robot out of its dead band never switches: once more, harder.
        retuned_ = true;
        robot_.motors.stop();
        startRelay(0.8f);
        return;
      }
      rec_->stepsDone |= kStepRelayTuner;
    }
    robot_.motors.stop();
    if (tuning_.status != Status::Ok) {
      fail(tuning_.status);
      return;
    }
    // Kp, Ki, Kd then Ku, Tu lie side by side in both (checked below): two copies, not five.
    memcpy(&rec_->pidKp, &tuning_.gains, 3 * sizeof(float));
    memcpy(&rec_->pidKu, &tuning_.ultimateGain, 2 * sizeof(float));
    rec_->pidRule = uint8_t(rule);
    rec_->stepsDone |= kStepPidTune;
    faceThen(cfg_.gyroScale && !thesisGyro() ? CalibStep::GyroScale : CalibStep::LinearSpeed, tuning_.gains);
  }

#if ENCODERLESS_WITH_THESIS_MODE
  bool thesisGyro() const { return cfg_.thesisGyro; }
  bool thesisSpeed() const { return cfg_.thesisSpeed; }
#else
  static constexpr bool thesisGyro() { return false; }
  static constexpr bool thesisSpeed() { return false; }
#endif

  // ---------------------------------------------------------------- gyro scale
  // Facing the wall at distance d0, turn back by the margin, then turn steadily by two turns plus
  // twice the margin. The IR distance dips below d0 + band three times, symmetrically about the
  // wall's normal each time; the gyro angle between the first and the last dip's middles is what
  // it reads for 720 deg. The ranger's filter lag shifts all middles alike (same rate, same
  // direction) and cancels.
  //
  // Each dip is crossed at kScaleLevels distance levels (d0 + band, + 2 cm, ...); the dip's middle
  // is the mean of the levels' middles, which averages the ranger's noise down.
  static const uint8_t kScaleLevels = 4;
  /// Sightings of the wall: kScaleSightings - 1 full turns between the first and the last.
  static const uint8_t kScaleSightings = 3;
  static constexpr float kScaleSpanDeg = 360.0f * float(kScaleSightings - 1) + 2.0f * Cfg::scaleMarginDeg;

  void startScale() {
    float d;
    if (!irCm(d)) {  // no clean reading: keep the scale, go on
      faceThen(CalibStep::LinearSpeed, tuning_.gains);
      return;
    }
    scale_ = ScaleState();
    scale_.levelCm = d + Cfg::scaleBandCm;
    target_ = wallHeading_ - Cfg::scaleMarginDeg;
    pid_.reset();
    scale_.settleUs = 0;  // phase 0: back to the start angle; 1: the measuring turn
  }

  void scaleSighting() {
    ScaleState& s = scale_;
    const float d = robot_.ir.distanceCm();
    const bool seen = robot_.ir.status() == Status::Ok || robot_.ir.status() == Status::TooClose;
    const float y = yaw();
    if (scaleSightings_ >= kScaleSightings || !seen) {
      s.lastSeen = false;
      return;
    }
    // The ranger's value changes only every ~38 ms (3.4 deg at 90 deg/s): a level's crossing is
    // interpolated between the two readings around it, at the angles where each first appeared.
    if (s.lastSeen && d == s.lastD) return;
    const bool wasSeen = s.lastSeen;
    const float d0 = s.lastD, y0 = s.lastY;
    s.lastSeen = true;
    s.lastD = d;
    s.lastY = y;
    if (!wasSeen) return;
    const float degPerCm = (y - y0) / (d - d0);  // d != d0 here
    float level = s.levelCm;
    for (uint8_t k = 0; k < kScaleLevels; ++k, level += 2.0f) {
      const bool in = detail::lessPositive(d, level);
      if (in == detail::lessPositive(d0, level)) continue;  // this level was not crossed
      const float yc = y0 + (level - d0) * degPerCm;
      const uint8_t bit = uint8_t(1u << k);
      if (in) {  // going in
        s.belowMask |= bit;
        s.downDeg[k] = yc;
      } else if (s.belowMask & bit) {  // coming out of a dip tens of degrees wide (not a glint)
        s.belowMask &= uint8_t(~bit);
        if (yc - s.downDeg[k] > 15.0f) {
          s.midSum += 0.5f * (s.downDeg[k] + yc);
          ++s.midCount;
        }
      }
    }
    // The dip is over once the lowest level is left again: close this sighting.
    if (detail::lessPositive(level - 2.0f, d) && s.midCount > 0 && s.belowMask == 0) {
      const float mid = s.midSum / float(s.midCount);
      if (scaleSightings_ == 0) s.firstMid = mid;
      s.lastMid = mid;
      ++scaleSightings_;
      s.midSum = 0.0f;
      s.midCount = 0;
    }
  }

  void scale() {
    const float start = wallHeading_ - Cfg::scaleMarginDeg;
    if (phase_ == 1) target_ += Cfg::scaleTurnDps * dtS();
    if (float(stepUs()) * 1e-6f > 4.0f + 2.0f * kScaleSpanDeg / Cfg::scaleTurnDps) {
      fail(Status::Timeout);
      return;
    }
    steer(target_, phase_ == 1 ? Cfg::scaleTurnDps : 0.0f, 0.0f);
    if (phase_ == 0) {
      // The turn starts from a robot held at the start angle by the same PID (its integral then
      // carries into the turn: a fresh start measured the scale ~0.1 % worse in the virtual GNBot).
      scale_.settleUs = absOf(angleDiffDeg(target_, yaw())) < 2.0f ? scale_.settleUs + dtUs_ : 0;
      if (scale_.settleUs > 200000u) {
        startPhase(1);
        target_ = yaw();
      }
      return;
    }
    if (scaleSightings_ < kScaleSightings && target_ - start < kScaleSpanDeg) return;
    robot_.motors.stop();
    if (scaleSightings_ >= 2) {  // (two sightings, a turn apart, when the last dip was missed)
      const float measured = (scale_.lastMid - scale_.firstMid) / float(scaleSightings_ - 1);
      scaleMeasuredDeg_ = measured;
      // A MEMS gyro's scale is within +-3 %: anything further off is a bad sighting, not the gyro.
      if (absOf(measured - 360.0f) < 12.0f) {
        const float k = 360.0f / measured;
        rec_->gyroScale *= k;
        robot_.imu.setScaleCorrection(rec_->gyroScale);
        // The normal, in the corrected frame: k times its raw angle from here.
        wallHeading_ = yaw() + k * (scale_.lastMid - yaw());
      }
    }  // else: the wall was not seen often enough; the scale stays as it was
    faceThen(CalibStep::LinearSpeed, tuning_.gains);
  }

  // ---------------------------------------------------------------- E: linear speed
  // Default runs: 0 away slow, 1 toward fast, 2 away fast, 3 toward slow... Each drives with the
  // heading held until the IR distance leaves [nearCm, farCm] on its far side; the speed is the
  // slope of distance against time over that stretch. Thesis runs: away at the full speed to past
  // 35 cm, then toward at a third of it, timing 30 -> 10 cm; four times.
  void startSpeed() {
    run_ = 0;
    speedFail_ = Status::Ok;
    const ServoMap& l = robot_.motors.leftMap();
    const ServoMap& r = robot_.motors.rightMap();
    maxFwdRadS_ = minOf(maxForwardRadS(l, r, false), maxForwardRadS(l, r, true));
    rec_->speedPointCount[kForward] = rec_->speedPointCount[kBackward] = 0;
    pid_.setGains(tuning_.gains);
    // Every run must cross the whole stretch: start toward the wall when beyond it, away from it
    // when near its near end, and from the middle back off first (unmeasured).
    float d0;
    const bool ok = irCm(d0);
    const Status s = robot_.ir.status();
    const bool far = s == Status::OutOfRange || (ok && detail::lessPositive(Cfg::farCm + 2.0f, d0));
    const bool near = s == Status::TooClose || (ok && !detail::lessPositive(Cfg::nearCm + 5.0f, d0));
    positioning_ = !thesisSpeed() && !far && !near;
    firstToward_ = !near;
#if ENCODERLESS_WITH_THESIS_MODE
    speedSum_ = 0.0f;
#endif
    startRun();
  }

  bool runToward() const {
    if (thesisSpeed()) return (run_ & 1) != 0;
    return !positioning_ && (((run_ & 1) == 0) == firstToward_);
  }
  float runCommand() const {
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisSpeed) return (run_ & 1) ? maxFwdRadS_ / 3.0f : maxFwdRadS_;
#endif
    // away runs take the speeds in order, toward runs start with the fastest (so a robot that
    // starts near the wall backs off slowly first and never drives into it fast twice running)
    return runCommandAt(runIndex());
  }
  float runCommandAt(uint8_t i) const { return minOf(float(cfg_.speedsCentiRadS[i]) * 0.01f, 0.9f * maxFwdRadS_); }
  /// Which of the configured speeds this run drives at (also its point's index in the record).
  uint8_t runIndex() const {
    const uint8_t n = cfg_.speedCount, k = uint8_t(run_ >> 1);
    // (backing off to the stretch's far end is not measured: at the fastest speed, away from the wall)
    return positioning_ ? uint8_t(n - 1) : (runToward() ? uint8_t((k + n - 1) % n) : k);
  }
  uint8_t runCount() const {
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisSpeed) return uint8_t(2 * Cfg::thesisRuns);
#endif
    return uint8_t(2 * cfg_.speedCount);
  }

  void startRun() {
    pid_.reset();
    // An away run drives on to farCm + 2 (speed()), and its fit takes all of that: ended at the
    // first reading past farCm, it would end at the first one that read long, ~2 cm early at
    // 35 cm (the ranger's noise there), and the readings kept before it would be those that read
    // short, pulling the slope down. A toward run starts from where the last one stopped, about
    // there anyway.
    const bool toward = runToward();
    runs_.fit.begin(Cfg::nearCm, toward ? Cfg::farCm : Cfg::farCm + 2.0f, toward);
#if ENCODERLESS_WITH_THESIS_MODE
    markUs_ = 0;
    mark_ = 0.0f;
#endif
    startPhase(1);
  }

  void speed() {
    if (phase_ == 0) {  // pause between runs
      robot_.motors.stop();
      if (phaseUs() >= 200000u) startRun();
      return;
    }
    if (phaseUs() > Cfg::runTimeoutUs) {
      speedFail_ = Status::Timeout;
      fail(Status::NoWall);
      return;
    }
    const bool toward = runToward();
    const float c = runCommand();
    steer(wallHeading_, 0.0f, toward ? c : -c);

    if (!irFresh_) return;
    float d;
    const bool fitValid = irCm(d);
    const bool valid = irCm(d, toward);  // closer than the ranger's first 10 cm counts as the wall
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisSpeed) {
      thesisRun(toward, c, d, valid);
      return;
    }
#endif
    if (positioning_) {
      if ((valid && detail::lessPositive(Cfg::farCm + 2.0f, d)) || robot_.ir.status() == Status::OutOfRange) {
        positioning_ = false;
        robot_.motors.stop();
        startPhase(0);
      }
      return;
    }
    if (phaseUs() > Cfg::runSettleUs) runs_.fit.add(now_, d, fitValid);
    const bool past = valid && (toward ? detail::lessPositive(d, Cfg::nearCm) : detail::lessPositive(Cfg::farCm + 2.0f, d));
    const bool outOfRange = robot_.ir.status() == Status::OutOfRange && !toward;
    if (!past && !outOfRange) return;
    robot_.motors.stop();
    const Status fs = runs_.fit.status();
    if (fs != Status::Ok) {
      speedFail_ = fs;
      fail(Status::Outliers);
      return;
    }
    runs_.speedCmS[toward ? kForward : kBackward][runIndex()] = absOf(runs_.fit.rateCmPerS());
    nextRun();
  }

#if ENCODERLESS_WITH_THESIS_MODE
  void thesisRun(bool toward, float c, float d, bool valid) {
    if (!toward) {
      if ((valid && d > 35.0f) || robot_.ir.status() == Status::OutOfRange) nextRun();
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
#endif

  /// Point i of a direction: each speed runs once each way, so the points end up in the order
  /// of the configured (ascending) speeds, all n of them, without sorting.
  void addSpeedPoint(bool backward, uint8_t i, float c, float v) {
    const uint8_t d = backward ? kBackward : kForward;
    rec_->speed[d][i].commandRadS = c;
    rec_->speed[d][i].speedCmS = v;
    rec_->speedPointCount[d]++;
  }

  void nextRun() {
    robot_.motors.stop();
    if (++run_ < runCount()) {
      startPhase(0);
      return;
    }
#if ENCODERLESS_WITH_THESIS_MODE
    if (cfg_.thesisSpeed) {
      // One gain for both directions, as the thesis stored it.
      const float k = speedSum_ / float(Cfg::thesisRuns);
      const float c = maxFwdRadS_ / 3.0f;
      addSpeedPoint(false, 0, c, c / k);
      addSpeedPoint(true, 0, c, c / k);
    }
#endif
    if (!thesisSpeed()) speedPoints();
    rec_->stepsDone |= kStepLinearSpeed;
    faceThen(CalibStep::Done, tuning_.gains);
  }

  /// Staircase samples kept per side for the speed model's shape (sweepShape()), and their unit.
  static const uint8_t kSweepMax = 24;
  struct StairState {
    LineFit fit;                  ///< this side's line over the moving steps
    uint16_t rate[kSweepMax];     ///< their |rates| from the edge on, kStairUnit
    int16_t lack[kSweepMax];      ///< and their thirds' m3 - m1 (StairSettling), kStairUnit
    StairSettling settling;       ///< pooled over the four sides' moving steps
    float markDeg[4];             ///< yaw at the start of the step's window's thirds and at its end
    uint8_t markSamples[4];       ///< gyroSamples() there
    uint8_t startSamples;         ///< gyroSamples() at the step's command
    uint8_t perThird;             ///< gyro samples in measurePartUs (>= 1)
  };

  struct SpeedRuns {
    SpeedRunFit fit;       ///< the run going on
    float speedCmS[2][3];  ///< each run's speed, [direction][speed index]
  };

  // The speed model (beyond the thesis): the staircase's shape, scaled by the runs. Run i at
  // command c_i measured v_i where the shape says the wheels give g(c_i), so its track constant
  // (cm/s per rad/s of true rate: the wheel separation times the floor's factor) is v_i / g(c_i).
  // One constant per direction serves every command, so the runs are pooled: a run's slope
  // scatters by a share that grows as the root of its speed (fewer readings, over less time), so
  // each counts as 1/g(c_i). Without a usable shape (the thesis's motor steps, a shape that does
  // not rise) the runs themselves are the points, as in the thesis.
  void speedPoints() {
    for (uint8_t d = 0; d < 2; ++d) {
      SpeedPoint* const p = rec_->speed[d];
      bool shaped = true;
      for (uint8_t j = 0; j < kSpeedPointsMax; ++j)
        shaped = shaped && isPositiveFinite(p[j].speedCmS) && (j == 0 || !orderedLess(p[j].speedCmS, p[j - 1].speedCmS));
      TrackConstant k;
      for (uint8_t i = 0; i < cfg_.speedCount; ++i) {
        const float c = runCommandAt(i);
        if (shaped) k.add(runs_.speedCmS[d][i], shapeAt(p, kSpeedPointsMax, c));
        else addSpeedPoint(d == kBackward, i, c, runs_.speedCmS[d][i]);
      }
      if (!shaped) continue;
      for (uint8_t j = 0; j < kSpeedPointsMax; ++j) p[j].speedCmS *= k.value();
      rec_->speedPointCount[d] = kSpeedPointsMax;
    }
  }

  // The scale step's working state.
  struct ScaleState {
    float levelCm = 0.0f, midSum = 0.0f, firstMid = 0.0f, lastMid = 0.0f;
    float downDeg[kScaleLevels] = {0.0f, 0.0f, 0.0f, 0.0f};
    float lastD = 0.0f, lastY = 0.0f;
    uint8_t belowMask = 0, midCount = 0;
    bool lastSeen = false;
    uint32_t settleUs = 0;
  };

  // Only what the accessors show before begin() starts with a value; the rest is set where its
  // step starts (a constructor storing ~50 zeros is ~200 bytes of AVR code). The most used members
  // come first: AVR loads and stores reach 63 bytes past the object's address in one instruction,
  // anything further costs pointer arithmetic at every use.
  RobotT& robot_;
  CalibrationRecord* rec_ = nullptr;
  uint32_t now_ = 0;
  uint8_t phase_, side_;
  CalibStep step_ = CalibStep::Idle;
  Status status_ = Status::NotStarted;
  uint8_t probe_, run_, moving_, wallSeen_;
  CalibStep failedStep_ = CalibStep::Idle, afterFace_;
  Status speedFail_;
  uint8_t failMotor_ = 0xFF, scaleSightings_ = 0;
  bool edgeFound_, irFresh_, irPending_, positioning_, firstToward_, retuned_;
  uint16_t pulseUs_, edgePulseUs_, motorStartUs_;
  uint16_t failPulseUs_ = 0;
  uint32_t markUs_, phaseUs_, settleUs_, stillUs_, dtUs_;
  float wallHeading_ = 0.0f, mark_, target_;
  // from here on the rarely used ones
  uint32_t stepStartUs_ = 0, startUs_ = 0, tickUs_;
  float maxFwdRadS_, scaleMeasuredDeg_ = NAN;
#if ENCODERLESS_WITH_THESIS_MODE
  float ema_, speedSum_;
#endif
  SelfCalibrationConfig cfg_;
  Pid pid_;
  TuningResult tuning_;  ///< valid once step D has run
  // The working objects of the steps, one step at a time: each is made (assigned a fresh object)
  // where its step starts, so they share their RAM.
#if ENCODERLESS_WITH_THESIS_MODE
  struct ThesisEdges {  // B in the thesis's way: each side's dead-zone edge, for C
    uint16_t pulseUs[4];
    float rateRadS[4];
  };
#endif
  union {
    StairState stair_;       // B/C
    RelayAutotuner relay_;   // D
    ScaleState scale_;       // gyro scale
    SpeedRuns runs_;         // E
#if ENCODERLESS_WITH_THESIS_MODE
    ThesisEdges edges_;          // B/C, thesis
    UltimateGainSearch search_;  // D, thesis
#endif
  };
  static_assert(offsetof(CalibrationRecord, pidKd) == offsetof(CalibrationRecord, pidKp) + 8 &&
                    offsetof(CalibrationRecord, pidTuS) == offsetof(CalibrationRecord, pidKu) + 4 &&
                    offsetof(TuningResult, ultimatePeriodS) == offsetof(TuningResult, ultimateGain) + 4 &&
                    sizeof(PidGains) == 3 * sizeof(float),
                "tune() copies the PID fields as two blocks");
  static_assert(__is_trivially_copyable(StairState) && __is_trivially_copyable(RelayAutotuner) &&
                    __is_trivially_copyable(SpeedRuns) && __is_trivially_copyable(ScaleState),
                "SelfCalibration starts its union members by assignment");
#if ENCODERLESS_WITH_THESIS_MODE
  static_assert(__is_trivially_copyable(UltimateGainSearch), "see above");
#endif
};

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_SELF_CALIBRATION_H
