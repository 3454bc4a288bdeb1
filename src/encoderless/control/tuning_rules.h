// Closed-loop tuning rules: from the ultimate gain Ku and period Tu to PID gains. Each rule is a
// row of the textbook table (Kp as a multiple of Ku, Ti and Td as multiples of Tu); the gains come
// out in per-second form, Ki = Kp/Ti and Kd = Kp*Td. Also the result struct both auto-tuners fill.
#ifndef ENCODERLESS_CONTROL_TUNING_RULES_H
#define ENCODERLESS_CONTROL_TUNING_RULES_H

#include <stdint.h>
#include <string.h>
#if defined(__AVR__)
#include <avr/pgmspace.h>
#endif

#include "../core/flash_string.h"
#include "../core/numeric.h"
#include "../core/status.h"
#include "pid.h"

namespace encoderless {

/// Numbers are stable (stored in the calibration record as kTuningRule*); append, never renumber.
enum class TuningRule : uint8_t {
  None = 0,
  ZieglerNicholsPid = 1,   ///< classic: 0.6 Ku, Ti = Tu/2, Td = Tu/8
  ThesisZieglerNichols = 2,///< the thesis's ZN row: Ku/1.7, Tu/2, Tu/8
  TyreusLuybenPid = 3,     ///< Ku/2.2, 2.2 Tu, Tu/6.3 (what the thesis used)
  TyreusLuybenPi = 4,      ///< Ku/3.2, 2.2 Tu
  PessenIntegral = 5,      ///< 0.7 Ku, 0.4 Tu, 0.15 Tu
  SomeOvershoot = 6,       ///< 0.33 Ku, Tu/2, 0.33 Tu
  NoOvershoot = 7,         ///< 0.2 Ku, Tu/2, 0.33 Tu
  ZieglerNicholsPi = 8,    ///< 0.45 Ku, Tu/1.2
  ZieglerNicholsP = 9      ///< 0.5 Ku
};

/// One row of the table: Kp = kpPerKu*Ku, Ti = tiPerTu*Tu (0: no integral), Td = tdPerTu*Tu.
struct TuningConstants {
  float kpPerKu;
  float tiPerTu;
  float tdPerTu;
};

namespace detail {
/// The row of a rule; false (row untouched) for None or an unknown value. The table lives in
/// flash on AVR (a switch would become a lookup table in RAM).
ENCODERLESS_ALWAYS_INLINE inline bool loadTuningRow(TuningRule rule, TuningConstants& row) {
  // Rows in enum order from ZieglerNicholsPid (1) to ZieglerNicholsP (9): Kp/Ku, Ti/Tu, Td/Tu.
  static const TuningConstants kRows[9]
#if defined(__AVR__)
      PROGMEM
#endif
      = {
          {0.6f, 0.5f, 0.125f},                // ZieglerNicholsPid
          {1.0f / 1.7f, 0.5f, 0.125f},         // ThesisZieglerNichols
          {1.0f / 2.2f, 2.2f, 1.0f / 6.3f},    // TyreusLuybenPid
          {1.0f / 3.2f, 2.2f, 0.0f},           // TyreusLuybenPi
          {0.7f, 0.4f, 0.15f},                 // PessenIntegral
          {0.33f, 0.5f, 0.33f},                // SomeOvershoot
          {0.2f, 0.5f, 0.33f},                 // NoOvershoot
          {0.45f, 1.0f / 1.2f, 0.0f},          // ZieglerNicholsPi
          {0.5f, 0.0f, 0.0f},                  // ZieglerNicholsP
      };
  const uint8_t i = uint8_t(uint8_t(rule) - 1u);
  if (i >= 9) return false;
  copyFromFlash(row, kRows[i]);
  return true;
}
}  // namespace detail

/// The row for a rule (all zero for None or an unknown value).
inline TuningConstants tuningConstants(TuningRule rule) {
  TuningConstants c = {0.0f, 0.0f, 0.0f};
  detail::loadTuningRow(rule, c);
  return c;
}

/// Readable rule name (flash on AVR).
inline FlashStr toString(TuningRule rule) {
  // In enum order; a switch of returns would become a table of pointers in RAM on AVR.
  const uint8_t i = uint8_t(rule);
  const FlashStr name = i > uint8_t(TuningRule::ZieglerNicholsP) ? nullptr : packedFlashString(ENCODERLESS_FSTR(
      "none\0Ziegler-Nichols PID\0Ziegler-Nichols (thesis row)\0Tyreus-Luyben PID\0Tyreus-Luyben PI\0"
      "Pessen integral\0some overshoot\0no overshoot\0Ziegler-Nichols PI\0Ziegler-Nichols P"), i);
  return name != nullptr ? name : ENCODERLESS_FSTR("unknown");
}

/// PID gains for a rule: kp = c.kpPerKu*Ku, ki = kp/Ti (per second), kd = kp*Td (seconds).
/// ultimateGain in output units per error unit (1/s for deg -> deg/s), ultimatePeriodS in s.
/// Non-positive or non-finite inputs give all-zero gains.
inline PidGains gainsFor(TuningRule rule, float ultimateGain, float ultimatePeriodS) {
  PidGains g = {0.0f, 0.0f, 0.0f};
  TuningConstants c;
  if (!isPositiveFinite(ultimateGain) || !isPositiveFinite(ultimatePeriodS) || !detail::loadTuningRow(rule, c))
    return g;
  g.kp = c.kpPerKu * ultimateGain;
  const float ti = c.tiPerTu * ultimatePeriodS;
  if (bitsOf(ti) != 0) g.ki = g.kp / ti;  // ti >= 0; 0: no integral term
  g.kd = g.kp * c.tdPerTu * ultimatePeriodS;
  return g;
}

/// What an auto-tuner found, with units in the names. Gains are valid only when status is Ok.
struct TuningResult {
  Status status;          ///< Ok, Busy, NoOscillation, Timeout, OutOfRange (heading bound), Aborted...
  float ultimateGain;     ///< Ku: (deg/s of yaw rate) per deg of error = 1/s
  float ultimatePeriodS;  ///< Tu, s
  float amplitudeDeg;     ///< heading-error amplitude of the oscillation used, deg
  float durationS;        ///< how long the experiment ran, s
  uint8_t trials;         ///< gains tried (search) or cycles measured (relay)
  TuningRule rule;
  PidGains gains;         ///< kp 1/s, ki 1/s^2, kd dimensionless (deg/s per deg/s)
};

/// Fill rule and gains of a result from its Ku and Tu (leaves gains zero unless status is Ok).
ENCODERLESS_ALWAYS_INLINE inline void applyRule(TuningResult& r, TuningRule rule) {
  r.rule = rule;
  r.gains = gainsFor(r.status == Status::Ok ? rule : TuningRule::None, r.ultimateGain, r.ultimatePeriodS);
}

}  // namespace encoderless

#endif  // ENCODERLESS_CONTROL_TUNING_RULES_H
