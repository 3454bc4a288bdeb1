// A continuous-rotation servo driving one wheel: pulse width -> wheel shaft speed, either from a
// parametric curve (dead band, slope at the band edge, saturation, per-direction values) or from a
// measured table (pulse -> rate), a first-order lag, and "no pulses = stopped". Two inputs: pulses
// (pulse(): a pulse of W µs ended at t, acted on from t, as a servo's electronics act on a pulse
// when it ends; the firmware harness and the native runtime's pulse train), or a width to send
// (command(): the model makes its own 50 Hz frames and a new width acts from the next frame's
// start; for tests and rigs that drive the world's servos directly). Host-only (C++17).
#ifndef ENCODERLESS_SIM_MODELS_SERVO_MODEL_H
#define ENCODERLESS_SIM_MODELS_SERVO_MODEL_H

#include <stdint.h>

#include <cmath>
#include <string>
#include <vector>

namespace sim {

enum class ServoShape { Tanh, Linear };

/// Units of a servo curve's rates (table values, slopes and saturation levels).
///  PivotRadS: robot yaw rate while this wheel turns and the other stands still (the GNBot sweeps),
///             i.e. rim speed / wheel separation, measured on a robot with unitsWheelRadiusCm and
///             unitsSeparationCm;
///  WheelRadS: wheel shaft speed; RimCmS: rim speed of a wheel of unitsWheelRadiusCm.
enum class RateUnits { PivotRadS, WheelRadS, RimCmS };

struct ServoParams {
  // The curve. Its sign convention: positive for pulses BELOW the dead band (short pulses), as in
  // the GNBot sweep files for both motors; `mount` then says which way that drives the wheel.
  bool useTable = false;
  std::vector<double> tablePulseUs, tableRate;  // sorted by pulse; linear interpolation, clamped
  std::string tableSource;                      // where the table came from (for reports)
  double tableZeroBelow = 0.01;                 // |rate| below this reads as 0 (gyro quantisation)
  double tableSmoothUs = 0;                     // > 0: local linear fit over +- this many us, each
                                                // side of the dead band alone (removes the sweep's
                                                // measurement noise, keeps the band edges)
  double deadLowUs = 1435, deadHighUs = 1507;   // parametric dead band (inclusive)
  double slopeLow = 0.0104, slopeHigh = 0.0104; // |rate| per us at the band edges
  double satLow = 1.8, satHigh = 1.8;           // |rate| far from the band
  ServoShape shape = ServoShape::Tanh;          // tanh knee, or linear then a hard limit
  RateUnits units = RateUnits::PivotRadS;
  double unitsWheelRadiusCm = 0, unitsSeparationCm = 0;  // 0 = this robot's own
  double gain = 1.0;      // multiplies every rate (unit-to-unit spread)
  double offsetUs = 0.0;  // the whole curve is shifted by this (a pulse p acts like p - offset)
  int mount = +1;         // +1: short pulses turn the wheel forward; -1: backward (mirrored side)
  double lagMs = 25.0;    // first-order time constant of the wheel speed
  double framePeriodMs = 20.0;
  double framePhaseMs = 0.0;  // when this servo's first frame starts
};

class ServoModel {
 public:
  ServoModel() = default;
  /// wheelRadiusCm and separationCm are the robot's own (used for unit conversion).
  ServoModel(const ServoParams& p, double wheelRadiusCm, double separationCm);

  /// The curve at a pulse, in the params' units (before mount sign, gain applied).
  double curveRate(double pulseUs) const;
  /// Steady wheel shaft speed for a constant pulse, rad/s, positive = wheel forward.
  double steadyWheelRadS(double pulseUs) const;

  /// From the next frame on, send pulses of this width.
  void command(uint16_t pulseUs);
  /// From the next frame on, send no pulses (the servo stops). After pulses: the servo stops now
  /// (from the step that holds the call; a pulse still to act is dropped).
  void stop();
  /// A pulse of this width ended at endUs (>= the start of the step not yet taken): the servo acts
  /// on it from endUs (within a step, the lag runs on the old width up to endUs, on the new one
  /// after it) and holds it until the next pulse or stop(). The model's own frames are left until
  /// the next command().
  void pulse(uint16_t widthUs, uint64_t endUs);
  /// One step of dtS starting at stepStartUs: a frame that started at or before stepStartUs latches
  /// the command (or a pulse that ended in the step acts from its end); then the lag moves the
  /// speed toward the latched width's response.
  void advance(uint64_t stepStartUs, double dtS);

  /// Current wheel shaft speed, rad/s, positive = forward.
  double wheelRadS() const { return rate_; }
  bool commanded() const { return commanded_; }
  uint16_t commandedUs() const { return cmdUs_; }
  /// Width the servo is acting on (0 = no pulses seen in the last frame).
  uint16_t latchedUs() const { return latchedUs_; }
  /// True while the servo is driven by pulse() (not by its own frames).
  bool pulsed() const { return pulsed_; }
  const ServoParams& params() const { return p_; }

 private:
  double toShaft_ = 1.0;  // units -> shaft rad/s
  ServoParams p_;
  bool commanded_ = false;
  uint16_t cmdUs_ = 0, latchedUs_ = 0;
  uint64_t nextFrameUs_ = 0, frameUs_ = 20000;
  double target_ = 0, rate_ = 0;
  double alphaDt_ = -1, alpha_ = 1;  // cached lag factor for the last dt
  bool pulsed_ = false, pulsePending_ = false;
  uint16_t pulseUs_ = 0;
  uint64_t pulseEndUs_ = 0;
  void latch(uint16_t w);
  double lagFactor(double dtS) const { return p_.lagMs > 0 ? 1.0 - std::exp(-dtS * 1000.0 / p_.lagMs) : 1.0; }
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_MODELS_SERVO_MODEL_H
