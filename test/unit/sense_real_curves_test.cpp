// The Sharp model and fits on the four real GNBot IR curves (extras/data/gnbot, CC BY-SA 4.0, see
// its README.md): mean of adc_min and adc_max, 5 V reference, v = adc * 5 / 1024 (AVR).
// "Model error" at a logged point = model distance for its volts minus the logged distance, cm;
// the error over 10-40 cm is the largest |error| over the logged points with 10 <= d <= 40.
// ir_robot1's 78 and 100 cm points saw something other than the wall (README) and are left out.
// Status has its own toString() (found by ADL, returns a C string) that doctest's unqualified
// call would pick and fail on; a qualified call prints statuses as their numbers (core/status.h).
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>
#include <math.h>
#include <stdio.h>

#include <string>
#include <vector>

#include "encoderless/sense/fold_back_guard.h"
#include "encoderless/sense/sharp_ir_fit.h"
#include "encoderless/sense/sharp_ir_model.h"
#include "support/ir_curve.h"

using namespace encoderless;
using testsupport::IrCurve;

namespace {

const std::string kFiles[] = {"ir_sensor_a", "ir_robot1", "ir_robot2", "ir_robot2_b"};

IrCurve load(const std::string& name) {
  IrCurve c = testsupport::loadIrCurve(std::string(EL_DATA_DIR) + "/gnbot/" + name + ".csv");
  REQUIRE_MESSAGE(c.ok(), c.error);
  if (name == "ir_robot1") c = c.without({78.0f, 100.0f});
  return c;
}

/// Largest |model error| over the logged points in [lo, hi] cm; +inf if the model gives no
/// distance for one of them.
float maxErrorCm(const SharpIrModel& m, const IrCurve& c, float lo = 10.0f, float hi = 40.0f) {
  float worst = 0.0f;
  int n = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    if (c.cm[i] < lo || c.cm[i] > hi) continue;
    const float e = sharpErrorCm(m, c.cm[i], c.volts[i]);
    worst = isnan(e) ? INFINITY : fmaxf(worst, fabsf(e));
    ++n;
  }
  REQUIRE(n >= 3);  // an error over too few points would say nothing
  return worst;
}

SharpIrModel twoPoint(const IrCurve& c) {
  SharpIrModel m;
  REQUIRE(fitSharpTwoPointNearest(c.cm.data(), c.volts.data(), uint16_t(c.size()), m) == Status::Ok);
  return m;
}

SharpIrModel leastSquares(const IrCurve& c, float lo, float hi) {
  SharpIrLeastSquares ls;
  for (size_t i = 0; i < c.size(); ++i)
    if (c.cm[i] >= lo && c.cm[i] <= hi) CHECK(ls.add(c.cm[i], c.volts[i]));
  SharpIrModel m;
  REQUIRE(ls.fit(m) == Status::Ok);
  return m;
}

}  // namespace

TEST_CASE("each curve's own two-point fit (points nearest 10 and 40 cm) is within 2 cm over 10-40 cm") {
  for (const std::string& f : kFiles) {
    CAPTURE(f);
    const IrCurve c = load(f);
    const uint16_t a = sharpNearestPoint(c.cm.data(), uint16_t(c.size()), 10.0f);
    const uint16_t b = sharpNearestPoint(c.cm.data(), uint16_t(c.size()), 40.0f);
    const SharpIrModel m = twoPoint(c);
    // The fit is exact at the two points it used.
    CHECK(m.voltsAtCm(c.cm[a]) == doctest::Approx(c.volts[a]).epsilon(1e-4));
    CHECK(m.voltsAtCm(c.cm[b]) == doctest::Approx(c.volts[b]).epsilon(1e-4));
    const float err = maxErrorCm(m, c);
    MESSAGE(f << ": two-point from " << c.cm[a] << " and " << c.cm[b] << " cm: K = " << m.kVoltCm()
              << " V cm, C = " << m.cVolts() << " V, max error 10-40 cm = " << err << " cm");
    CHECK(err <= 2.0f);
    CHECK(fabsf(m.kVoltCm() / kSharpDefaultKVoltCm - 1.0f) <= 0.12f);
    // The library's own error helper (used by fit-ir and the example) agrees with this file's.
    CHECK(sharpMaxErrorCm(m, c.cm.data(), c.volts.data(), uint16_t(c.size())) == err);
  }
}

// The issue expected the least-squares fit over 10-60 cm to be no worse over 10-40 cm than the
// two-point fit. It is not so on every sensor: least squares minimises the error in volts over
// 10-60 cm (where the curve is flat, so small volt errors are large cm errors at 48-61 cm pull
// the fit), while the two-point fit is exact at 10 and 40 cm. Measured, and asserted both ways so
// a change in either fit shows up: no worse on ir_sensor_a and ir_robot2_b, worse on ir_robot1
// (1.95 vs 0.86 cm) and ir_robot2 (0.92 vs 0.52 cm); within 2 cm on all four.
TEST_CASE("least squares over 10-60 cm against the two-point fit, over 10-40 cm") {
  struct Expect {
    std::string file;
    bool lsNoWorse;
  };
  const Expect expected[] = {
      {"ir_sensor_a", true}, {"ir_robot1", false}, {"ir_robot2", false}, {"ir_robot2_b", true}};
  for (const Expect& e : expected) {
    CAPTURE(e.file);
    const IrCurve c = load(e.file);
    const float tp = maxErrorCm(twoPoint(c), c);
    const SharpIrModel ls = leastSquares(c, 10.0f, 60.0f);
    const float lsErr = maxErrorCm(ls, c);
    MESSAGE(e.file << ": least squares 10-60 cm: K = " << ls.kVoltCm() << " V cm, C = " << ls.cVolts()
                   << " V, max error 10-40 cm = " << lsErr << " cm (two-point: " << tp << " cm)");
    CHECK(lsErr <= 2.0f);
    CHECK(fabsf(ls.kVoltCm() / kSharpDefaultKVoltCm - 1.0f) <= 0.12f);
    if (e.lsNoWorse)
      CHECK(lsErr <= tp);
    else
      CHECK(lsErr > tp);
  }
}

TEST_CASE("least squares reproduces the line v(1/d) it was given") {
  // Points generated from known constants: the fit must return them (checks slope = K,
  // intercept = C and the x = 1/d transform, independently of any real data).
  SharpIrLeastSquares ls;
  const SharpIrModel truth(19.3f, 0.21f);
  for (float d = 10.0f; d <= 60.0f; d += 5.0f) ls.add(d, truth.voltsAtCm(d));
  SharpIrModel m;
  REQUIRE(ls.fit(m) == Status::Ok);
  CHECK(m.kVoltCm() == doctest::Approx(19.3f).epsilon(1e-4));
  CHECK(m.cVolts() == doctest::Approx(0.21f).epsilon(1e-3));
  CHECK(ls.residualRmsVolts() < 1e-4f);
}

TEST_CASE("the thesis's generic constants are far off on ir_robot2_b: fit each sensor") {
  const IrCurve c = load("ir_robot2_b");
  const SharpIrModel generic;  // K = 21.6 V cm, C = 0.16 V
  const float genericErr = maxErrorCm(generic, c);
  const float ownErr = maxErrorCm(twoPoint(c), c);
  const float lsErr = maxErrorCm(leastSquares(c, 10.0f, 60.0f), c);
  MESSAGE("ir_robot2_b, max error 10-40 cm: generic constants " << genericErr << " cm, own two-point "
                                                               << ownErr << " cm, own least squares "
                                                               << lsErr << " cm");
  CHECK(genericErr > 2.0f);  // beyond the tolerance a per-sensor fit meets
  CHECK(genericErr > 2.0f * ownErr);
  CHECK(genericErr > 2.0f * lsErr);
  // Where: at 37 cm this sensor gives 0.63 V; the generic curve puts that at ~46 cm.
  const uint16_t i37 = sharpNearestPoint(c.cm.data(), uint16_t(c.size()), 37.0f);
  CHECK(c.cm[i37] == 37.0f);
  CHECK(generic.distanceCmUnchecked(c.volts[i37]) > 44.0f);
}

TEST_CASE("readings of the real curves outside the rated range are flagged, fold-back is not") {
  for (const std::string& f : kFiles) {
    CAPTURE(f);
    const IrCurve c = load(f);
    const SharpIrModel m = twoPoint(c);
    for (size_t i = 0; i < c.size(); ++i) {
      CAPTURE(c.cm[i]);
      float d = 0.0f;
      const Status s = m.rawToDistanceCm(uint16_t(c.adc[i] + 0.5f), 1023, 5.0f, d);
      if (c.cm[i] >= 4.0f && c.cm[i] <= 9.0f) {
        CHECK(s == Status::TooClose);  // the rising part up to the ~3.1 V peak
        CHECK(d == m.minCm());
      } else if (c.cm[i] >= 11.0f && c.cm[i] <= 61.0f) {
        CHECK(s == Status::Ok);
      } else if (c.cm[i] >= 86.0f) {
        CHECK(s == Status::OutOfRange);  // the flat tail
        CHECK(d == m.maxCm());
      } else if (c.cm[i] <= 2.0f) {
        // Fold-back: at 1-2 cm the sensor reads like a wall in the rated range. One reading
        // cannot tell (FoldBackGuard uses the history).
        CHECK(s == Status::Ok);
        CHECK(d > 10.0f);
      }
    }
  }
}

TEST_CASE("FoldBackGuard flags the fold-back on a real approach to contact and back") {
  // Drive ir_robot2 from 61 cm to 1 cm and back, one logged reading per step (a step between
  // logged distances takes a few sensor periods, so the guard sees each logged distance).
  const IrCurve c = load("ir_robot2");
  const SharpIrModel m = twoPoint(c);
  FoldBackGuard guard;
  std::vector<size_t> order;
  for (size_t i = c.size(); i-- > 0;)
    if (c.cm[i] <= 61.0f) order.push_back(i);  // far to near
  int unguardedWrong = 0;
  for (size_t i : order) {
    CAPTURE(c.cm[i]);
    float d = 0.0f;
    const Status raw = m.toDistanceCm(c.volts[i], d);
    const Status s = guard.update(raw, d, WallMotion::Toward);
    if (c.cm[i] >= 11.0f) {
      CHECK(s == Status::Ok);
    } else {
      CHECK(s == Status::TooClose);
      if (raw == Status::Ok) ++unguardedWrong;  // a fold-back reading the model alone took as real
    }
  }
  CHECK(unguardedWrong >= 2);  // 1 and 2 cm: the guard caught what one reading cannot show
  for (size_t k = order.size(); k-- > 0;) {  // near to far
    const size_t i = order[k];
    CAPTURE(c.cm[i]);
    float d = 0.0f;
    const Status s = guard.update(m.toDistanceCm(c.volts[i], d), d, WallMotion::Away);
    CHECK(s == (c.cm[i] >= 11.0f ? Status::Ok : Status::TooClose));
  }
  CHECK_FALSE(guard.latched());
}
