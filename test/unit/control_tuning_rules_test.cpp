// Every tuning-rule constant against the textbook table (closed-loop rules; Ki = Kp/Ti and
// Kd = Kp*Td). The table's Ki and Kd columns multiply Ku/Tu and Ku*Tu and are printed with 2 or 3
// decimals (0.206 for 1/2.2^2 = 0.2066, 0.11 for 0.33^2 = 0.1089), so they are checked to one unit
// of their last printed digit; Kp, Ti and Td are checked exactly.
#include <doctest/doctest.h>
#include <math.h>
#include <string.h>

#include "encoderless/control/tuning_rules.h"

using namespace encoderless;

namespace {
struct Row {
  TuningRule rule;
  float kp, ti, td;  // Kp/Ku, Ti/Tu, Td/Tu (0 = term absent)
  float ki, kd;      // Ki/(Ku/Tu), Kd/(Ku*Tu) as printed in the table
  float kiUnit, kdUnit;  // one unit of the last printed digit
};
// Kp, Ti and Td exactly as the table writes them (fractions where it writes fractions).
const Row kTable[] = {
    {TuningRule::ZieglerNicholsP, 0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.01f, 0.01f},
    {TuningRule::ZieglerNicholsPi, 0.45f, 1.0f / 1.2f, 0.0f, 0.54f, 0.0f, 0.01f, 0.01f},
    {TuningRule::ZieglerNicholsPid, 0.6f, 0.5f, 0.125f, 1.2f, 0.075f, 0.1f, 0.001f},
    {TuningRule::PessenIntegral, 0.7f, 0.4f, 0.15f, 1.75f, 0.105f, 0.01f, 0.001f},
    {TuningRule::SomeOvershoot, 0.33f, 0.5f, 0.33f, 0.66f, 0.11f, 0.01f, 0.01f},
    {TuningRule::NoOvershoot, 0.2f, 0.5f, 0.33f, 0.4f, 0.066f, 0.1f, 0.001f},
    {TuningRule::TyreusLuybenPi, 1.0f / 3.2f, 2.2f, 0.0f, 0.142f, 0.0f, 0.001f, 0.01f},
    {TuningRule::TyreusLuybenPid, 1.0f / 2.2f, 2.2f, 1.0f / 6.3f, 0.206f, 0.072f, 0.001f, 0.001f},
    // the thesis's table 2.1, ZN row
    {TuningRule::ThesisZieglerNichols, 1.0f / 1.7f, 0.5f, 0.125f, 2.0f / 1.7f, 0.125f / 1.7f, 1e-5f, 1e-5f},
};
}  // namespace

TEST_CASE("each rule's constants are the textbook row") {
  for (const Row& r : kTable) {
    CAPTURE(toString(r.rule));
    const TuningConstants c = tuningConstants(r.rule);
    CHECK(c.kpPerKu == doctest::Approx(r.kp).epsilon(1e-6));
    CHECK(c.tiPerTu == doctest::Approx(r.ti).epsilon(1e-6));
    CHECK(c.tdPerTu == doctest::Approx(r.td).epsilon(1e-6));
  }
}

TEST_CASE("gains in per-second form match the table's Ki and Kd columns") {
  const float ku = 24.0f, tu = 0.3f;
  for (const Row& r : kTable) {
    CAPTURE(toString(r.rule));
    const PidGains g = gainsFor(r.rule, ku, tu);
    CHECK(g.kp == doctest::Approx(r.kp * ku).epsilon(1e-5));
    CHECK(fabsf(g.ki / (ku / tu) - r.ki) <= r.kiUnit);
    CHECK(fabsf(g.kd / (ku * tu) - r.kd) <= r.kdUnit);
    // and exactly Ki = Kp/Ti, Kd = Kp*Td
    if (r.ti > 0.0f) CHECK(g.ki == doctest::Approx(g.kp / (r.ti * tu)).epsilon(1e-5));
    else CHECK(g.ki == 0.0f);
    CHECK(g.kd == doctest::Approx(g.kp * r.td * tu).epsilon(1e-5));
  }
}

TEST_CASE("the thesis's example: Tyreus-Luyben from its logged Ku and Tu") {
  // thesis firmware comment "Tu=0.24 Ku=45" (per-wheel units; the rule is linear in Ku anyway)
  const PidGains g = gainsFor(TuningRule::TyreusLuybenPid, 45.0f, 0.24f);
  CHECK(g.kp == doctest::Approx(45.0f / 2.2f));
  CHECK(g.ki == doctest::Approx(45.0f / 2.2f / (2.2f * 0.24f)));
  CHECK(g.kd == doctest::Approx(45.0f / 2.2f * 0.24f / 6.3f));
}

TEST_CASE("bad Ku or Tu give zero gains, never NaN") {
  const float bad[] = {0.0f, -1.0f, NAN, INFINITY};
  for (float b : bad) {
    PidGains g = gainsFor(TuningRule::TyreusLuybenPid, b, 0.3f);
    CHECK(g.kp == 0.0f);
    CHECK(g.ki == 0.0f);
    CHECK(g.kd == 0.0f);
    g = gainsFor(TuningRule::TyreusLuybenPid, 20.0f, b);
    CHECK(g.kp == 0.0f);
    CHECK(g.ki == 0.0f);
  }
  const PidGains none = gainsFor(TuningRule::None, 20.0f, 0.3f);
  CHECK(none.kp == 0.0f);
}

TEST_CASE("results get gains only when the tuner succeeded") {
  TuningResult r = {Status::Ok, 20.0f, 0.3f, 5.0f, 3.0f, 4, TuningRule::None, {0, 0, 0}};
  applyRule(r, TuningRule::ZieglerNicholsPid);
  CHECK(int(r.rule) == int(TuningRule::ZieglerNicholsPid));  // int: doctest would find encoderless::toString by ADL
  CHECK(r.gains.kp == doctest::Approx(12.0f));
  r.status = Status::NoOscillation;
  applyRule(r, TuningRule::ZieglerNicholsPid);
  CHECK(r.gains.kp == 0.0f);
}

TEST_CASE("rule names are distinct and readable") {
  for (const Row& a : kTable)
    for (const Row& b : kTable)
      if (a.rule != b.rule) CHECK(strcmp(toString(a.rule), toString(b.rule)) != 0);
  CHECK(strcmp(toString(TuningRule::TyreusLuybenPid), "Tyreus-Luyben PID") == 0);
}
