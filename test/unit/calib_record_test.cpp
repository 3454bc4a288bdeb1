#include <doctest/doctest.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "encoderless/calib/calibration_record.h"

using namespace encoderless;

namespace {

// Last data row of a CSV file from extras/data as numbers; false if the file cannot be read.
bool lastRow(const char* name, float* out, int n, bool firstRowMatching = false, float key = 0) {
  char path[512];
  snprintf(path, sizeof path, "%s/gnbot/%s", EL_DATA_DIR, name);
  FILE* f = fopen(path, "r");
  if (!f) return false;
  char line[256];
  bool found = false;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || (line[0] < '0' || line[0] > '9')) continue;
    float v[8] = {0};
    char* p = line;
    int k = 0;
    for (; k < n; ++k) {
      char* end = nullptr;
      v[k] = strtof(p, &end);
      if (end == p) break;
      p = end + (*end == ',' ? 1 : 0);
    }
    if (k != n) continue;
    if (firstRowMatching && fabsf(v[0] - key) > 1e-4f) continue;
    for (int i = 0; i < n; ++i) out[i] = v[i];
    found = true;
    if (firstRowMatching) break;
  }
  fclose(f);
  return found;
}

}  // namespace

TEST_CASE("the record has the same fixed layout on every target") {
  CHECK(sizeof(CalibrationRecord) == 208);
  CHECK(offsetof(CalibrationRecord, gyroBiasDps) == 0);
  CHECK(offsetof(CalibrationRecord, servo) == 8);
  CHECK(offsetof(CalibrationRecord, pidKp) == 72);
  CHECK(offsetof(CalibrationRecord, speed) == 92);
  CHECK(offsetof(CalibrationRecord, irKVoltCm) == 188);
  CHECK(offsetof(CalibrationRecord, calibrationDurationS) == 196);
  CHECK(offsetof(CalibrationRecord, libraryVersion) == 200);
  CHECK(offsetof(CalibrationRecord, speedPointCount) == 202);
  CHECK(offsetof(CalibrationRecord, pidRule) == 204);
  CHECK(offsetof(CalibrationRecord, stepsDone) == 205);
  CHECK(offsetof(ServoSideCalib, stopPulseUs) == 8);
  CHECK(offsetof(ServoSideCalib, yawSign) == 14);
}

TEST_CASE("defaults are the thesis's typical values and are plausible") {
  const CalibrationRecord r = CalibrationRecord::defaults();
  CHECK(r.isPlausible());
  CHECK(r.problem() == nullptr);
  CHECK(r.irKVoltCm == doctest::Approx(21.6f));
  CHECK(r.irCVolt == doctest::Approx(0.16f));
  CHECK(r.gyroScale == 1.0f);
  CHECK(r.stepsDone == 0);
  CHECK(r.libraryVersion == kCalibrationLibraryVersion);
  for (uint8_t m = 0; m < 2; ++m) {
    const ServoSideCalib& f = r.servo[m][kForward];
    const ServoSideCalib& b = r.servo[m][kBackward];
    // One side of the dead band 1435–1507 µs each, tops at 1300 / 1650 µs, ±1.15 rad/s.
    CHECK(((f.deadZonePulseUs == 1435 && b.deadZonePulseUs == 1507) ||
           (f.deadZonePulseUs == 1507 && b.deadZonePulseUs == 1435)));
    CHECK(((f.topPulseUs == 1300 && b.topPulseUs == 1650) || (f.topPulseUs == 1650 && b.topPulseUs == 1300)));
    CHECK(fabsf(f.topRateRadS) == doctest::Approx(1.15f));
    CHECK(f.topRateRadS == doctest::Approx(-b.topRateRadS));
    CHECK(f.yawSign == -b.yawSign);
  }
  // A wheel rolling forward turns the robot opposite ways for the left and the right motor.
  CHECK(r.servo[kLeftMotor][kForward].yawSign == -r.servo[kRightMotor][kForward].yawSign);
  // Tyreus–Luyben from Ku, Tu.
  CHECK(r.pidRule == uint8_t(TuningRule::TyreusLuybenPid));
  CHECK(r.pidKp == doctest::Approx(r.pidKu / 2.2f));
  CHECK(r.pidKi == doctest::Approx(r.pidKp / (2.2f * r.pidTuS)));
  CHECK(r.pidKd == doctest::Approx(r.pidKp * r.pidTuS / 6.3f));
  // The same numbers as the control component's Tyreus–Luyben row.
  const TuningConstants tl = tuningConstants(TuningRule::TyreusLuybenPid);
  CHECK(r.pidKp == doctest::Approx(tl.kpPerKu * r.pidKu));
  CHECK(r.pidKi == doctest::Approx(r.pidKp / (tl.tiPerTu * r.pidTuS)));
  CHECK(r.pidKd == doctest::Approx(r.pidKp * tl.tdPerTu * r.pidTuS));
}

TEST_CASE("default Ku, Tu and speed points come from the thesis logs") {
  const CalibrationRecord r = CalibrationRecord::defaults();
  float row[5];
  REQUIRE(lastRow("pid_autotune_trace_1.csv", row, 5));  // millis, kp, tu_s, err_peak, err
  CHECK(r.pidKu == doctest::Approx(row[1]));
  CHECK(r.pidTuS == doctest::Approx(row[2]));
  for (uint8_t i = 0; i < r.speedPointCount[kForward]; ++i) {
    float s[3];  // cmd_rad_s, speed_backward_cm_s (negative), speed_forward_cm_s
    REQUIRE(lastRow("linear_speed_1.csv", s, 3, true, r.speed[kForward][i].commandRadS));
    CHECK(r.speed[kForward][i].speedCmS == doctest::Approx(s[2]));
    CHECK(r.speed[kBackward][i].commandRadS == doctest::Approx(s[0]));
    CHECK(r.speed[kBackward][i].speedCmS == doctest::Approx(-s[1]));
  }
}

TEST_CASE("isPlausible rejects every kind of bad field") {
  struct Case {
    const char* what;
    void (*spoil)(CalibrationRecord&);
  };
  const Case cases[] = {
      {"gyro bias NaN", [](CalibrationRecord& r) { r.gyroBiasDps = nanf(""); }},
      {"gyro bias huge", [](CalibrationRecord& r) { r.gyroBiasDps = 300.0f; }},
      {"gyro scale 0", [](CalibrationRecord& r) { r.gyroScale = 0.0f; }},
      {"stop pulse 400", [](CalibrationRecord& r) { r.servo[0][0].stopPulseUs = 400; }},
      {"top pulse 2600", [](CalibrationRecord& r) { r.servo[1][1].topPulseUs = 2600; }},
      {"top inside dead zone",
       [](CalibrationRecord& r) { r.servo[0][0].topPulseUs = uint16_t(r.servo[0][0].deadZonePulseUs); }},
      {"dead edge across stop",
       [](CalibrationRecord& r) {
         ServoSideCalib& s = r.servo[1][0];
         s.deadZonePulseUs = uint16_t(2 * s.stopPulseUs - s.deadZonePulseUs);
       }},
      {"both directions one side", [](CalibrationRecord& r) { r.servo[0][1] = r.servo[0][0]; }},
      {"yaw sign disagrees", [](CalibrationRecord& r) { r.servo[1][0].yawSign = int8_t(-r.servo[1][0].yawSign); }},
      {"yaw sign 3", [](CalibrationRecord& r) { r.servo[1][0].yawSign = 3; }},
      {"rate inf", [](CalibrationRecord& r) { r.servo[0][1].topRateRadS = INFINITY; }},
      {"edge rate beyond top", [](CalibrationRecord& r) { r.servo[0][1].deadZoneRateRadS = 2.0f; }},
      {"edge rate wrong sign",
       [](CalibrationRecord& r) { r.servo[0][1].deadZoneRateRadS = -r.servo[0][1].deadZoneRateRadS; }},
      {"Kp zero", [](CalibrationRecord& r) { r.pidKp = 0.0f; }},
      {"Kp NaN", [](CalibrationRecord& r) { r.pidKp = nanf(""); }},
      {"Ki negative", [](CalibrationRecord& r) { r.pidKi = -1.0f; }},
      {"Kd NaN", [](CalibrationRecord& r) { r.pidKd = nanf(""); }},
      {"Tu inf", [](CalibrationRecord& r) { r.pidTuS = INFINITY; }},
      {"rule unknown", [](CalibrationRecord& r) { r.pidRule = 99; }},
      {"no speed points", [](CalibrationRecord& r) { r.speedPointCount[kForward] = 0; }},
      {"too many speed points", [](CalibrationRecord& r) { r.speedPointCount[kBackward] = 5; }},
      {"speed not ascending", [](CalibrationRecord& r) { r.speed[kForward][2].commandRadS = 0.2f; }},
      {"speed negative", [](CalibrationRecord& r) { r.speed[kBackward][0].speedCmS = -1.0f; }},
      {"IR K NaN", [](CalibrationRecord& r) { r.irKVoltCm = nanf(""); }},
      {"IR C 9 V", [](CalibrationRecord& r) { r.irCVolt = 9.0f; }},
      {"duration inf", [](CalibrationRecord& r) { r.calibrationDurationS = INFINITY; }},
  };
  for (const Case& c : cases) {
    CalibrationRecord r = CalibrationRecord::defaults();
    c.spoil(r);
    INFO(c.what);
    CHECK_FALSE(r.isPlausible());
    CHECK(r.problem() != nullptr);
  }
}

TEST_CASE("an unused speed point slot is not checked, and fewer points are fine") {
  CalibrationRecord r = CalibrationRecord::defaults();
  r.speedPointCount[kForward] = 2;
  r.speed[kForward][3].commandRadS = nanf("");
  CHECK(r.isPlausible());
}
