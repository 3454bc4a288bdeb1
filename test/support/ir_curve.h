// A Sharp IR calibration table read from CSV: columns distance_cm and either adc (one reading) or
// adc_min and adc_max (the GNBot logs: the extremes over a 300 ms window; their mean is used, as
// the thesis did). Counts become volts as on AVR, v = adc * vref / 1024 (the transfer of
// adcToVolts in arduino/analog_pin.h, on the mean count, which may be a half count). Used by
// the sense tests and by extras/tools/fit-ir.
#ifndef ENCODERLESS_TEST_SUPPORT_IR_CURVE_H
#define ENCODERLESS_TEST_SUPPORT_IR_CURVE_H

#include <stdint.h>

#include <string>
#include <vector>

#include "support/csv_table.h"

namespace encoderless {
namespace testsupport {

struct IrCurve {
  std::vector<float> cm;     // distance to the wall, cm
  std::vector<float> adc;    // ADC count (mean of min and max when both are given)
  std::vector<float> volts;  // adc * vref / 1024
  std::string error;         // empty when the file was read

  bool ok() const { return error.empty(); }
  size_t size() const { return cm.size(); }

  /// The points with lo <= cm <= hi (as parallel vectors in a new curve).
  IrCurve within(float loCm, float hiCm) const {
    IrCurve out;
    for (size_t i = 0; i < size(); ++i)
      if (cm[i] >= loCm && cm[i] <= hiCm) out.push(cm[i], adc[i], volts[i]);
    return out;
  }
  /// The curve without the points at these distances (e.g. readings that saw another object).
  IrCurve without(const std::vector<float>& distancesCm) const {
    IrCurve out;
    for (size_t i = 0; i < size(); ++i) {
      bool drop = false;
      for (float d : distancesCm) drop = drop || cm[i] == d;
      if (!drop) out.push(cm[i], adc[i], volts[i]);
    }
    return out;
  }
  void push(float d, float a, float v) {
    cm.push_back(d);
    adc.push_back(a);
    volts.push_back(v);
  }
};

/// Reads path; on failure the curve is empty and error says why.
inline IrCurve loadIrCurve(const std::string& path, float vref = 5.0f, uint16_t maxRaw = 1023) {
  IrCurve c;
  CsvTable t(path);
  if (!t.ok()) {
    c.error = "cannot read " + path;
    return c;
  }
  const int cd = t.column("distance_cm"), ca = t.column("adc"), cmin = t.column("adc_min"),
            cmax = t.column("adc_max");
  if (cd < 0 || (ca < 0 && (cmin < 0 || cmax < 0))) {
    c.error = path + ": need columns distance_cm and adc, or distance_cm, adc_min and adc_max";
    return c;
  }
  for (size_t i = 0; i < t.rows(); ++i) {
    const float d = float(t.number(i, cd));
    const float a = ca >= 0 ? float(t.number(i, ca))
                            : float(0.5 * (t.number(i, cmin) + t.number(i, cmax)));
    if (!(d > 0.0f) || a < 0.0f || a > float(maxRaw)) {
      c.error = path + ": row " + std::to_string(i + 1) + " is not a distance > 0 and an ADC count";
      c.cm.clear();
      c.adc.clear();
      c.volts.clear();
      return c;
    }
    c.push(d, a, a * vref / (float(maxRaw) + 1.0f));
  }
  if (c.size() == 0) c.error = path + ": no data rows";
  return c;
}

}  // namespace testsupport
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_SUPPORT_IR_CURVE_H
