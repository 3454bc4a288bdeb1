// Sharp IR model, two-point fit, the median-filtered reader and the fold-back guard, on synthetic
// inputs (the real curves are in sense_real_curves_test.cpp).
// Status has its own toString() (found by ADL, returns a C string) that doctest's unqualified
// call would pick and fail on; a qualified call prints statuses as their numbers (core/status.h).
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>
#include <math.h>

#include <vector>

#include "encoderless/sense/fold_back_guard.h"
#include "encoderless/sense/sharp_ir.h"
#include "encoderless/sense/sharp_ir_fit.h"
#include "encoderless/sense/sharp_ir_model.h"
#include "fakes/fake_analog.h"

using namespace encoderless;
using encoderless::fakes::FakeAnalog;

namespace {

/// Raw count for a distance with the default model (rounded).
uint16_t rawFor(float cm) {
  return uint16_t(SharpIrModel().voltsAtCm(cm) * 1024.0f / 5.0f + 0.5f);
}

/// Calls update every stepUs from t0 for durationUs; returns the time reached.
template <typename Ir>
uint32_t run(Ir& ir, uint32_t t0, uint32_t durationUs, uint32_t stepUs = 1000) {
  uint32_t t = t0;
  for (uint32_t e = 0; e <= durationUs; e += stepUs, t = t0 + e) ir.update(t);
  return t;
}

}  // namespace

TEST_CASE("model: v = K/d + C and its inverse, with the thesis defaults") {
  const SharpIrModel m;
  CHECK(m.kVoltCm() == 21.6f);
  CHECK(m.cVolts() == 0.16f);
  CHECK(m.voltsAtCm(10.0f) == doctest::Approx(2.32f));
  CHECK(m.voltsAtCm(40.0f) == doctest::Approx(0.70f));
  for (int i = 0; i <= 10; ++i) {  // 10, 17, ..., 80 cm: both ends of the range are inside it
    const float d = 10.0f + 7.0f * float(i);
    float back = 0.0f;
    REQUIRE(m.toDistanceCm(m.voltsAtCm(d), back) == Status::Ok);
    CHECK(back == doctest::Approx(d).epsilon(1e-3));
  }
  CHECK(isnan(m.distanceCmUnchecked(0.16f)));
  CHECK(isnan(m.distanceCmUnchecked(0.1f)));
}

TEST_CASE("model: readings outside the range are flags with a bound, not distances") {
  const SharpIrModel m;
  float d = 0.0f;
  CHECK(m.toDistanceCm(m.voltsAtCm(81.0f), d) == Status::OutOfRange);
  CHECK(d == 80.0f);
  CHECK(m.toDistanceCm(0.12f, d) == Status::OutOfRange);  // below C: no finite distance at all
  CHECK(d == 80.0f);
  CHECK(m.toDistanceCm(m.voltsAtCm(9.5f), d) == Status::TooClose);
  CHECK(d == 10.0f);
  CHECK(m.toDistanceCm(3.1f, d) == Status::TooClose);  // the peak at 5-7 cm
  CHECK(m.toDistanceCm(NAN, d) == Status::InvalidArgument);
  CHECK(isnan(d));
  // A different range is honoured.
  SharpIrModel narrow;
  narrow.setRangeCm(15.0f, 40.0f);
  CHECK(narrow.toDistanceCm(narrow.voltsAtCm(12.0f), d) == Status::TooClose);
  CHECK(narrow.toDistanceCm(narrow.voltsAtCm(45.0f), d) == Status::OutOfRange);
  CHECK(narrow.toDistanceCm(narrow.voltsAtCm(30.0f), d) == Status::Ok);
}

TEST_CASE("model: a pin at a rail or outside any Sharp output is SensorAbsent") {
  const SharpIrModel m;
  float d = 0.0f;
  CHECK(m.rawToDistanceCm(0, 1023, 5.0f, d) == Status::SensorAbsent);
  CHECK(isnan(d));
  CHECK(m.rawToDistanceCm(1023, 1023, 5.0f, d) == Status::SensorAbsent);
  CHECK(m.rawToDistanceCm(12, 1023, 5.0f, d) == Status::SensorAbsent);   // 0.06 V
  CHECK(m.rawToDistanceCm(800, 1023, 5.0f, d) == Status::SensorAbsent);  // 3.9 V: above any peak
  CHECK(m.rawToDistanceCm(46, 1023, 5.0f, d) == Status::OutOfRange);     // 0.22 V: far wall / none
  CHECK(m.rawToDistanceCm(640, 1023, 5.0f, d) == Status::TooClose);      // 3.1 V peak
  CHECK(m.rawToDistanceCm(300, 1023, 5.0f, d) == Status::Ok);
  // On a 3.3 V board the 3.1 V peak is near full scale but not at the rail.
  CHECK(m.rawToDistanceCm(962, 1023, 3.3f, d) == Status::TooClose);
  CHECK(m.rawToDistanceCm(1020, 1023, 3.3f, d) == Status::SensorAbsent);
}

TEST_CASE("counts become volts dividing by 1024, as the AVR ADC does") {
  CHECK(detail::sharpCountsToVolts(512, 1023, 5.0f) == doctest::Approx(2.5f));
  CHECK(detail::sharpCountsToVolts(1023, 1023, 5.0f) == doctest::Approx(5.0f - 5.0f / 1024.0f));
  CHECK(detail::sharpCountsToVolts(2048, 4095, 3.3f) == doctest::Approx(1.65f));
  // The model sees the same volts (count 470 is 2.295 V: 10.1 cm with the defaults).
  float d = 0.0f;
  CHECK(SharpIrModel().rawToDistanceCm(470, 1023, 5.0f, d) == Status::Ok);
  CHECK(d == doctest::Approx(21.6f / (470.0f * 5.0f / 1024.0f - 0.16f)));
}

TEST_CASE("two-point fit: the thesis equations, and refusals") {
  const SharpIrModel truth(22.0f, 0.1f);
  SharpIrModel m(1.0f, 2.0f, 12.0f, 70.0f);
  REQUIRE(fitSharpTwoPoint(10.0f, truth.voltsAtCm(10.0f), 40.0f, truth.voltsAtCm(40.0f), m) == Status::Ok);
  CHECK(m.kVoltCm() == doctest::Approx(22.0f));
  CHECK(m.cVolts() == doctest::Approx(0.1f).epsilon(1e-3));
  CHECK(m.minCm() == 12.0f);  // range kept
  CHECK(m.maxCm() == 70.0f);
  // Order of the two points does not matter.
  SharpIrModel r;
  REQUIRE(fitSharpTwoPoint(40.0f, truth.voltsAtCm(40.0f), 10.0f, truth.voltsAtCm(10.0f), r) == Status::Ok);
  CHECK(r.kVoltCm() == doctest::Approx(22.0f));
  const SharpIrModel before = m;
  CHECK(fitSharpTwoPoint(10.0f, 2.0f, 10.0f, 1.0f, m) == Status::InvalidArgument);  // same distance
  CHECK(fitSharpTwoPoint(0.0f, 2.0f, 40.0f, 1.0f, m) == Status::InvalidArgument);
  CHECK(fitSharpTwoPoint(10.0f, 0.7f, 40.0f, 2.0f, m) == Status::InvalidArgument);  // rising: K < 0
  CHECK(fitSharpTwoPoint(10.0f, NAN, 40.0f, 2.0f, m) == Status::InvalidArgument);
  CHECK(m.kVoltCm() == before.kVoltCm());
  CHECK(m.cVolts() == before.cVolts());
}

TEST_CASE("least squares: refusals") {
  SharpIrLeastSquares ls;
  SharpIrModel m;
  CHECK(ls.fit(m) == Status::NotEnoughData);
  CHECK_FALSE(ls.add(0.0f, 1.0f));
  CHECK_FALSE(ls.add(10.0f, NAN));
  CHECK(ls.add(20.0f, 1.2f));
  CHECK(ls.add(20.0f, 1.3f));
  CHECK(ls.fit(m) == Status::NotEnoughData);  // one distance only
  ls.reset();
  ls.add(10.0f, 0.5f);
  ls.add(40.0f, 1.5f);
  CHECK(ls.fit(m) == Status::InvalidArgument);  // voltage rising with distance
  CHECK(m.kVoltCm() == kSharpDefaultKVoltCm);    // untouched
}

TEST_CASE("nearest-point helpers pick the thesis's calibration points") {
  const float cm[] = {1, 5, 8, 11, 14, 37, 48};
  CHECK(sharpNearestPoint(cm, 7, 10.0f) == 3);
  CHECK(sharpNearestPoint(cm, 7, 40.0f) == 5);
  const float one[] = {20};
  const float v[] = {1.2f};
  SharpIrModel m;
  CHECK(fitSharpTwoPointNearest(one, v, 1, m) == Status::NotEnoughData);
  const float same[] = {25, 26};
  const float vs[] = {1.0f, 0.97f};
  CHECK(fitSharpTwoPointNearest(same, vs, 2, m) == Status::Ok);  // 25 nearest 10, 26 nearest 40
}

TEST_CASE("sharpMaxErrorCm: over the range only; no point is NaN, no distance is infinite") {
  const SharpIrModel m;  // 21.6, 0.16
  const float cm[] = {5.0f, 10.0f, 20.0f, 40.0f, 60.0f};
  float v[5];
  for (int i = 0; i < 5; ++i) v[i] = m.voltsAtCm(cm[i]);
  v[2] = m.voltsAtCm(21.5f);  // reads 1.5 cm far at 20 cm
  v[4] = m.voltsAtCm(90.0f);  // 60 cm is outside 10-40: ignored
  CHECK(sharpMaxErrorCm(m, cm, v, 5) == doctest::Approx(1.5f).epsilon(1e-3));
  CHECK(sharpMaxErrorCm(m, cm, v, 5, 10.0f, 60.0f) == doctest::Approx(30.0f).epsilon(1e-3));
  CHECK(isnan(sharpMaxErrorCm(m, cm, v, 5, 70.0f, 80.0f)));
  v[1] = 0.1f;  // below C: the model has no distance for it
  CHECK(isinf(sharpMaxErrorCm(m, cm, v, 5)));
}

TEST_CASE("SharpIr: waits for the sensor to warm up and for a full window") {
  FakeAnalog adc;
  adc.setRaw(rawFor(25.0f));
  SharpIr<FakeAnalog> ir(adc);
  ir.begin(1000);
  CHECK(ir.status() == Status::NoData);
  CHECK_FALSE(ir.update(1000 + 52000));  // before 53 ms: no read
  CHECK(adc.reads() == 0);
  CHECK(ir.update(1000 + 53000));
  CHECK(ir.status() == Status::NoData);  // 1 of 5
  CHECK_FALSE(ir.isFresh(1000 + 53000));
  run(ir, 1000 + 54000, 40000);  // 4 more samples
  CHECK(adc.reads() == 5);
  CHECK(ir.status() == Status::Ok);
  CHECK(ir.distanceCm() == doctest::Approx(25.0f).epsilon(0.01));
  CHECK(ir.isFresh(1000 + 95000));
  CHECK_FALSE(ir.isFresh(1000 + 93000 + 20001));  // caller stopped calling update()
}

TEST_CASE("SharpIr: one sample per period, on schedule, whatever the loop rate") {
  FakeAnalog adc;
  adc.setRaw(rawFor(30.0f));
  SharpIr<FakeAnalog> ir(adc);
  ir.begin(0);
  run(ir, 0, 1053000, 300);  // a 0.3 ms loop for ~1 s after warm-up
  CHECK(adc.reads() == 101);   // 53 ms, 63 ms, ..., 1053 ms
  SharpIr<FakeAnalog> slow(adc);
  const uint32_t before = adc.reads();
  slow.begin(0);
  run(slow, 0, 1053000, 25000);  // a loop slower than the period: one sample per call, no bursts
  CHECK(adc.reads() - before == 40);  // calls at 75, 100, ..., 1050 ms
}

TEST_CASE("SharpIr: the median rejects spikes shorter than half the window") {
  FakeAnalog adc;
  adc.setRaw(rawFor(20.0f));
  SharpIr<FakeAnalog> ir(adc);
  ir.begin(0);
  uint32_t t = run(ir, 0, 200000);
  REQUIRE(ir.status() == Status::Ok);
  const float d = ir.distanceCm();
  adc.setScript({1023, 5, rawFor(20.0f)});  // two LED spikes in a row, then the wall again
  for (int i = 0; i < 5; ++i) {
    t += 10000;
    REQUIRE(ir.update(t));
    CHECK(ir.status() == Status::Ok);
    CHECK(ir.distanceCm() == d);
  }
  // The spread of the window shows the spikes while they are in it.
  CHECK(ir.spreadRaw() == 1023 - 5);
  ir.update(t += 10000);
  ir.update(t += 10000);
  CHECK(ir.spreadRaw() == 0);
  // Three of five bad samples do win: the median is a median.
  adc.setScript({1023, 1023, 1023, rawFor(20.0f)});
  for (int i = 0; i < 3; ++i) ir.update(t += 10000);
  CHECK(ir.status() == Status::SensorAbsent);
  CHECK(ir.spreadRaw() > 500);
}

TEST_CASE("SharpIr: newestVolts is the last raw sample unfiltered, so means over many resolve below a count") {
  FakeAnalog adc;
  SharpIr<FakeAnalog> ir(adc);
  ir.begin(0);
  // A sensor output of 200.25 counts with noise dithering it: three samples in four read 200,
  // one reads 201. The median of five is 200 whatever the order; the mean of the samples is 200.25.
  const std::vector<uint16_t> script = {200, 201, 200, 200, 200, 201, 200, 200, 200, 201, 200, 200};
  adc.setScript(script);
  uint32_t t = 0;
  double sum = 0;
  size_t n = 0;
  for (int i = 0; i < 2000 && n < script.size(); ++i, t += 1000) {
    if (!ir.update(t)) continue;
    CHECK(ir.newestVolts() == float(script[n]) * 5.0f / 1024.0f);
    sum += ir.newestVolts();
    ++n;
  }
  REQUIRE(n == script.size());
  CHECK(ir.medianRaw() == 200);
  CHECK(sum / double(n) == doctest::Approx(200.25 * 5.0 / 1024.0).epsilon(1e-6));
  CHECK(ir.volts() == doctest::Approx(200.0f * 5.0f / 1024.0f));
}

TEST_CASE("SharpIr: statuses follow the filtered reading") {
  FakeAnalog adc;
  SharpIr<FakeAnalog> ir(adc);
  ir.begin(0);
  adc.setRaw(rawFor(100.0f));
  uint32_t t = run(ir, 0, 200000);
  CHECK(ir.status() == Status::OutOfRange);
  CHECK(ir.distanceCm() == 80.0f);
  adc.setRaw(rawFor(7.0f));
  t = run(ir, t, 60000);
  CHECK(ir.status() == Status::TooClose);
  adc.setRaw(0);
  t = run(ir, t, 60000);
  CHECK(ir.status() == Status::SensorAbsent);
  CHECK(isnan(ir.distanceCm()));
  adc.setRaw(rawFor(35.0f));
  t = run(ir, t, 60000);
  CHECK(ir.status() == Status::Ok);
  // A new model applies at once.
  ir.setModel(SharpIrModel(21.6f, 0.16f, 40.0f, 80.0f));
  CHECK(ir.status() == Status::TooClose);
  CHECK(ir.volts() == doctest::Approx(SharpIrModel().voltsAtCm(35.0f)).epsilon(0.01));
}

TEST_CASE("SharpIr: the filtered value is stamped at the middle of its window, across the wrap") {
  FakeAnalog adc;
  adc.setRaw(rawFor(30.0f));
  SharpIr<FakeAnalog> ir(adc);
  const uint32_t t0 = 0xFFFFFFFFu - 70000u;  // micros() wraps 17 ms after the first sample
  ir.begin(t0);
  uint32_t t = t0;
  for (int i = 0; i < 200; ++i) ir.update(t += 1000);
  CHECK(ir.status() == Status::Ok);
  // Samples at t0 + 53, 63, ... ms: the last five end at the newest; the middle is 20 ms before.
  const uint32_t newest = t0 + 53000u + 14u * 10000u;
  CHECK(ir.timeUs() == newest - 20000u);
  CHECK(ir.isFresh(t));
}

TEST_CASE("FoldBackGuard: a growing reading near the wall while approaching is fold-back") {
  FoldBackGuard g;
  CHECK(g.update(Status::Ok, 20.0f, WallMotion::Toward) == Status::Ok);
  CHECK(g.update(Status::Ok, 12.0f, WallMotion::Toward) == Status::Ok);
  // Skipped the peak between two readings (fast robot): 12 -> 17 cm while approaching.
  CHECK(g.update(Status::Ok, 17.0f, WallMotion::Toward) == Status::TooClose);
  CHECK(g.latched());
  CHECK(g.update(Status::Ok, 18.0f, WallMotion::StillOrUnknown) == Status::TooClose);
  // Backing out: still fold-back until the peak is passed again.
  CHECK(g.update(Status::Ok, 16.0f, WallMotion::Away) == Status::TooClose);
  CHECK(g.update(Status::TooClose, 10.0f, WallMotion::Away) == Status::TooClose);
  CHECK(g.update(Status::Ok, 11.0f, WallMotion::Away) == Status::Ok);
  CHECK_FALSE(g.latched());
  CHECK(g.update(Status::Ok, 25.0f, WallMotion::Away) == Status::Ok);
  // Far from the wall, growth while approaching is not taken as fold-back (another object, noise).
  CHECK(g.update(Status::Ok, 30.0f, WallMotion::Toward) == Status::Ok);
  CHECK(g.update(Status::Ok, 36.0f, WallMotion::Toward) == Status::Ok);
  // Other statuses pass through; reset() forgets.
  CHECK(g.update(Status::SensorAbsent, NAN, WallMotion::Toward) == Status::SensorAbsent);
  CHECK(g.update(Status::TooClose, 10.0f, WallMotion::Toward) == Status::TooClose);
  g.reset();
  CHECK(g.update(Status::Ok, 25.0f, WallMotion::StillOrUnknown) == Status::Ok);
}

TEST_CASE("SharpIr: the smallest and largest windows fill, then follow the reading") {
  FakeAnalog adc;
  adc.setRaw(rawFor(30.0f));
  SharpIr<FakeAnalog, 1> one(adc);
  SharpIr<FakeAnalog, 31> many(adc);
  one.begin(0);
  many.begin(0);
  CHECK(one.update(53000));
  CHECK(one.status() == Status::Ok);  // a window of one sample is full at once
  uint32_t t = 53000;
  for (int i = 0; i < 30; ++i) {
    many.update(t);
    CHECK(many.status() == Status::NoData);
    CHECK(isnan(many.distanceCm()));
    t += 10000;
  }
  many.update(t);
  REQUIRE(many.status() == Status::Ok);
  CHECK(many.distanceCm() == doctest::Approx(30.0f).epsilon(0.01));
  CHECK(many.spreadRaw() == 0);
  adc.setRaw(0);
  for (int i = 0; i < 16; ++i) many.update(t += 10000);
  CHECK(many.status() == Status::SensorAbsent);  // 16 of 31 at the rail: the median is there
  CHECK(isnan(many.distanceCm()));
}
