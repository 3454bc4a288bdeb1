// IrSensorFit: fit the Sharp GP2Y0A21YK0F model v = K/d + C to YOUR sensor, and store K and C
// with the robot's calibration record. Every unit differs (on the GNBot robots K varied by 10 %
// and C by 0.15 V), and the thesis's generic constants put one of them 9 cm off at 37 cm.
//
// You need a flat, light, matt wall and a ruler. Open the Serial Monitor at 115200 baud. For each
// distance the sketch asks for, place the robot with the sensor's lens that far from the wall,
// facing it squarely, then press Enter (with "No line ending", type any letter and Send). It reads
// the sensor for 5 s and keeps the median of its 100 ms means (a mean resolves below one ADC count).
// Type s to skip a distance, f to fit with what you have. It then prints the two-point fit (the
// thesis's: 10 and 40 cm), the least-squares fit over 10-60 cm, the error table, and the line
// "K=... C=... max_error_10_40_cm=..." of the better one (the same as extras/tools/fit-ir prints
// for a logged table); type y to store it in EEPROM.
#include <Encoderless.h>

using namespace encoderless;

const uint8_t kIrPin = A0;  // the GNBot's IR pin
const float kDistancesCm[] = {10, 15, 20, 25, 30, 40, 50, 60};
const uint8_t kCount = sizeof(kDistancesCm) / sizeof(kDistancesCm[0]);
const uint32_t kMeasureUs = 5000000;  // readings per distance
const uint32_t kKeepEveryUs = 100000;  // one mean kept per 100 ms (~2.6 sensor cycles)
const uint8_t kKeep = 50;

AnalogPin irPin(kIrPin);
SharpIr<AnalogPin> ir(irPin);
EepromStorage eeprom;
CalibrationStore<EepromStorage> store(eeprom);

float cm[kCount], volts[kCount];  // the measured points, in order
uint8_t points = 0;
uint8_t next = 0;  // index into kDistancesCm
float kept[kKeep];
uint8_t keptCount = 0;
float windowVolts = 0;  // sum of the raw samples since the last kept value
uint8_t windowSamples = 0;
uint16_t worstSpread = 0;
bool absent = false;
uint32_t startUs = 0, lastKeepUs = 0;
SharpIrModel chosen;
enum State { kAsk, kWaitEnter, kMeasure, kFit, kAskStore, kIdle } state = kAsk;

// A line typed in the Serial Monitor: its first character ('\n' for an empty line) once the
// line is complete (CR, LF or CRLF; or 50 ms of silence with "No line ending"), else 0.
char readLine() {
  static char first = 0;
  static bool pending = false, afterCr = false;
  static uint32_t lastUs = 0;
  while (Serial.available()) {
    const char c = char(Serial.read());
    lastUs = micros();
    if (c == '\n' && afterCr) {  // the LF of a CRLF
      afterCr = false;
      continue;
    }
    afterCr = c == '\r';
    if (c == '\r' || c == '\n') {
      const char line = pending ? first : '\n';
      pending = false;
      return line;
    }
    if (!pending) {
      pending = true;
      first = c;
    }
  }
  if (pending && micros() - lastUs > 50000) {
    pending = false;
    return first;
  }
  return 0;
}

void printModelCell(const SharpIrModel& m, bool ok, float d, float v) {
  if (!ok) {
    Serial.print(F("       -       -"));
    return;
  }
  const float e = sharpErrorCm(m, d, v);
  Serial.print(F("  "));
  Serial.print(m.distanceCmUnchecked(v), 2);
  Serial.print(F("  "));
  if (e >= 0) Serial.print('+');
  Serial.print(e, 2);
}

void fit() {
  SharpIrModel tp, lsm;
  const Status tpStatus = fitSharpTwoPointNearest(cm, volts, points, tp);
  SharpIrLeastSquares ls;
  for (uint8_t i = 0; i < points; ++i)
    if (cm[i] >= 10.0f && cm[i] <= 60.0f) ls.add(cm[i], volts[i]);
  const Status lsStatus = ls.fit(lsm);
  const bool tpOk = tpStatus == Status::Ok, lsOk = lsStatus == Status::Ok;
  if (!tpOk && !lsOk) {
    // Not enough data: fewer than two distances. Invalid argument: the voltage did not fall
    // with distance (robot not moved, or a point on the fold-back below ~7 cm).
    Serial.print(F("# no fit: two-point: "));
    Serial.print(toString(tpStatus));
    Serial.print(F(", least squares: "));
    Serial.println(toString(lsStatus));
    Serial.println(F("# done; reset the board to fit again"));
    state = kIdle;
    return;
  }
  const float tpErr = tpOk ? sharpMaxErrorCm(tp, cm, volts, points) : NAN;
  const float lsErr = lsOk ? sharpMaxErrorCm(lsm, cm, volts, points) : NAN;
  if (tpOk) {
    Serial.print(F("# two-point fit: K="));
    Serial.print(tp.kVoltCm(), 3);
    Serial.print(F(" C="));
    Serial.println(tp.cVolts(), 3);
  }
  if (lsOk) {
    Serial.print(F("# least-squares fit 10-60 cm: K="));
    Serial.print(lsm.kVoltCm(), 3);
    Serial.print(F(" C="));
    Serial.println(lsm.cVolts(), 3);
  }
  Serial.println(F("# distance_cm  volts  two_pt  err_cm  lsq  err_cm"));
  for (uint8_t i = 0; i < points; ++i) {
    Serial.print(F("  "));
    Serial.print(cm[i], 0);
    Serial.print(F("  "));
    Serial.print(volts[i], 3);
    printModelCell(tp, tpOk, cm[i], volts[i]);
    printModelCell(lsm, lsOk, cm[i], volts[i]);
    Serial.println();
  }
  // The better fit over 10-40 cm; two-point on a tie (the same rule as extras/tools/fit-ir).
  const bool useLs = lsOk && (!tpOk || !(tpErr <= lsErr));
  chosen = useLs ? lsm : tp;
  const float err = useLs ? lsErr : tpErr;
  Serial.print(useLs ? F("# reported: least squares") : F("# reported: two-point"));
  Serial.println(isnan(err) ? F(" (no point within 10-40 cm to judge it)") : F(""));
  Serial.print(F("K="));
  Serial.print(chosen.kVoltCm(), 3);
  Serial.print(F(" C="));
  Serial.print(chosen.cVolts(), 3);
  Serial.print(F(" max_error_10_40_cm="));
  Serial.println(err, 2);
  Serial.println(F("Type y to store K and C in EEPROM with the calibration record (anything else: don't)."));
  state = kAskStore;
}

void storeFit() {
  CalibrationRecord r;
  const Status loaded = store.load(r);
  if (loaded == Status::Empty) {
    r.setDefaults();  // nothing stored yet: the thesis defaults for the rest
  } else if (loaded != Status::Ok) {
    // Do not overwrite a record that is there but unreadable or of another format: the
    // self-calibration (examples/SelfCalibrate) writes a fresh one.
    Serial.print(F("store: not saved, the stored record is "));
    Serial.println(toString(loaded));
    return;
  }
  r.irKVoltCm = chosen.kVoltCm();
  r.irCVolt = chosen.cVolts();
  r.stepsDone |= kStepIrFit;
  if (!r.isPlausible()) {
    Serial.print(F("store: not saved, implausible field "));
    Serial.println(r.problem());
    return;
  }
  const Status saved = store.save(r);
  Serial.print(F("store: "));
  Serial.println(toString(saved));
}

void setup() {
  Serial.begin(115200);
  Serial.println(F("# IrSensorFit: Sharp GP2Y0A21YK0F v = K/d + C, distances from the lens to a flat wall"));
  ir.begin(micros());
}

void loop() {
  const uint32_t now = micros();
  const bool sampled = ir.update(now);
  switch (state) {
    case kAsk:
      if (next >= kCount) {
        state = kFit;
        break;
      }
      Serial.print(F("Place the lens "));
      Serial.print(kDistancesCm[next], 0);
      Serial.println(F(" cm from the wall, then press Enter (s: skip, f: fit now)."));
      state = kWaitEnter;
      break;
    case kWaitEnter: {
      const char c = readLine();
      if (c == 0) break;
      if (c == 's' || c == 'S') {
        ++next;
        state = kAsk;
      } else if (c == 'f' || c == 'F') {
        state = kFit;
      } else {
        keptCount = 0;
        windowVolts = 0;
        windowSamples = 0;
        worstSpread = 0;
        absent = false;
        startUs = lastKeepUs = now;
        state = kMeasure;
      }
      break;
    }
    case kMeasure:
      if (sampled) {  // every raw sample counts: the mean of a window resolves below one count
        windowVolts += ir.newestVolts();
        ++windowSamples;
      }
      if (ir.isFresh(now) && now - lastKeepUs >= kKeepEveryUs && keptCount < kKeep) {
        lastKeepUs = now;
        // Volts, not distance: the model is what is being fitted. Only a pin at a rail is refused.
        if (ir.status() == Status::SensorAbsent) absent = true;
        if (ir.spreadRaw() > worstSpread) worstSpread = ir.spreadRaw();
        if (windowSamples > 0) kept[keptCount++] = windowVolts / windowSamples;
        windowVolts = 0;
        windowSamples = 0;
      }
      if (now - startUs < kMeasureUs) break;
      if (absent || keptCount < 5) {
        Serial.println(absent ? F("  sensor absent or shorted (ADC at a rail): check the wiring; again.")
                              : F("  too few readings; again."));
        state = kAsk;
        break;
      }
      cm[points] = kDistancesCm[next];
      volts[points] = medianInPlace(kept, keptCount);
      Serial.print(F("  "));
      Serial.print(cm[points], 0);
      Serial.print(F(" cm: "));
      Serial.print(volts[points], 3);
      Serial.print(F(" V (median of 100 ms means: "));
      Serial.print(keptCount);
      Serial.print(F("; largest spread in a 40 ms window: "));
      Serial.print(worstSpread);
      Serial.println(F(" counts)"));
      ++points;
      ++next;
      state = kAsk;
      break;
    case kFit:
      fit();
      break;
    case kAskStore: {
      const char c = readLine();
      if (c == 0) break;
      if (c == 'y' || c == 'Y') storeFit();
      else Serial.println(F("store: not saved"));
      Serial.println(F("# done; reset the board to fit again"));
      state = kIdle;
      break;
    }
    case kIdle:
      break;
  }
}
