// fit-ir: fit the Sharp GP2Y0A21YK0F model v = K/d + C to your own sensor's calibration table,
// with the library's own fit code (src/encoderless/sense). Built and run by extras/tools/fit-ir.
//
//   fit-ir [--vref VOLTS] [--max-raw COUNT] [--method best|two-point|least-squares] FILE.csv
//
// FILE.csv: a header line naming distance_cm and either adc, or adc_min and adc_max (their mean
// is used); '#' lines are comments. Prints both fits and the error table, and ends with one line
//   K=<V·cm> C=<V> max_error_10_40_cm=<cm>
// for the chosen fit (default "best": the one with the smaller max error over 10-40 cm).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <string>

#include "encoderless/sense/sharp_ir_fit.h"
#include "encoderless/sense/sharp_ir_model.h"
#include "support/ir_curve.h"

using namespace encoderless;

namespace {

const float kErrLoCm = 10.0f, kErrHiCm = 40.0f;  // where the thesis judged its fit
const float kLsLoCm = 10.0f, kLsHiCm = 60.0f;    // points the least-squares fit uses

int usage() {
  fprintf(stderr,
          "usage: fit-ir [--vref VOLTS] [--max-raw COUNT] [--method best|two-point|least-squares] FILE.csv\n"
          "  FILE.csv columns: distance_cm,adc_min,adc_max  or  distance_cm,adc  ('#' lines ignored)\n"
          "  --vref     ADC reference, V (default 5.0)\n"
          "  --max-raw  ADC full scale count (default 1023; volts = adc * vref / (max-raw + 1))\n"
          "  --method   which fit the last line reports (default best: smaller max error 10-40 cm)\n");
  return 2;
}

float maxError(const SharpIrModel& m, const testsupport::IrCurve& c) {
  return sharpMaxErrorCm(m, c.cm.data(), c.volts.data(), uint16_t(c.size()), kErrLoCm, kErrHiCm);
}

const char* flagName(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::TooClose: return "too close";
    case Status::OutOfRange: return "out of range";
    case Status::SensorAbsent: return "sensor absent";
    default: return "?";
  }
}

void printModelCell(const SharpIrModel& m, float cm, float volts, bool ok) {
  if (!ok) {
    printf("  %8s %7s", "-", "-");
    return;
  }
  const float d = m.distanceCmUnchecked(volts);
  if (isnan(d))
    printf("  %8s %7s", "none", "-");
  else
    printf("  %8.2f %+7.2f", d, d - cm);
}

}  // namespace

int main(int argc, char** argv) {
  float vref = 5.0f;
  long maxRaw = 1023;
  std::string method = "best", path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--vref" && i + 1 < argc) {
      vref = float(atof(argv[++i]));
    } else if (a == "--max-raw" && i + 1 < argc) {
      maxRaw = atol(argv[++i]);
    } else if (a == "--method" && i + 1 < argc) {
      method = argv[++i];
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage();
    } else if (path.empty()) {
      path = a;
    } else {
      return usage();
    }
  }
  if (path.empty() || !(vref > 0.0f) || maxRaw < 1 || maxRaw > 65535 ||
      (method != "best" && method != "two-point" && method != "least-squares"))
    return usage();

  const testsupport::IrCurve c = testsupport::loadIrCurve(path, vref, uint16_t(maxRaw));
  if (!c.ok()) {
    fprintf(stderr, "fit-ir: %s\n", c.error.c_str());
    return 1;
  }
  printf("# fit-ir: %s: %u points, v = adc * %.3g / %ld V\n", path.c_str(), unsigned(c.size()), vref,
         maxRaw + 1);

  // Two-point fit, the thesis's method, from the logged points nearest 10 and 40 cm.
  SharpIrModel tp;
  const uint16_t n = uint16_t(c.size());
  const uint16_t ia = sharpNearestPoint(c.cm.data(), n, kSharpFitNearCm);
  const uint16_t ib = sharpNearestPoint(c.cm.data(), n, kSharpFitFarCm);
  const Status tpStatus = fitSharpTwoPointNearest(c.cm.data(), c.volts.data(), n, tp);
  const bool tpOk = tpStatus == Status::Ok;
  if (tpOk)
    printf("# two-point fit from %g and %g cm: K=%.3f V*cm C=%.3f V\n", c.cm[ia], c.cm[ib], tp.kVoltCm(),
           tp.cVolts());
  else
    printf("# two-point fit: failed (%s)\n", toString(tpStatus));

  // Least squares over 10-60 cm.
  SharpIrLeastSquares ls;
  for (size_t i = 0; i < c.size(); ++i)
    if (c.cm[i] >= kLsLoCm && c.cm[i] <= kLsHiCm) ls.add(c.cm[i], c.volts[i]);
  SharpIrModel lsm;
  const Status lsStatus = ls.fit(lsm);
  const bool lsOk = lsStatus == Status::Ok;
  if (lsOk)
    printf("# least-squares fit over %g-%g cm (%u points): K=%.3f V*cm C=%.3f V rms=%.3f V\n", kLsLoCm,
           kLsHiCm, unsigned(ls.count()), lsm.kVoltCm(), lsm.cVolts(), ls.residualRmsVolts());
  else
    printf("# least-squares fit over %g-%g cm: failed (%s)\n", kLsLoCm, kLsHiCm, toString(lsStatus));

  // Which fit the last line reports.
  const float tpErr = tpOk ? maxError(tp, c) : NAN;
  const float lsErr = lsOk ? maxError(lsm, c) : NAN;
  bool useLs;
  if (method == "two-point")
    useLs = false;
  else if (method == "least-squares")
    useLs = true;
  else
    useLs = lsOk && (!tpOk || !(tpErr <= lsErr));  // prefer two-point on a tie or when LS failed
  if ((useLs && !lsOk) || (!useLs && !tpOk)) {
    fprintf(stderr, "fit-ir: the %s fit failed\n", useLs ? "least-squares" : "two-point");
    return 1;
  }
  const SharpIrModel& chosen = useLs ? lsm : tp;

  // Error table. The flag is what the library reports for that reading with the chosen fit, plus
  // two warnings from the table's shape: points closer than the voltage peak lie on the fold-back
  // side; a point past the peak reading higher than a closer one saw something other than the wall.
  size_t peak = 0;
  for (size_t i = 1; i < c.size(); ++i)
    if (c.volts[i] > c.volts[peak]) peak = i;
  printf("#\n# %11s %7s %6s  %8s %7s  %8s %7s  %s\n", "distance_cm", "adc", "volts", "two_pt", "err_cm",
         "lsq", "err_cm", "flag (chosen fit)");
  for (size_t i = 0; i < c.size(); ++i) {
    printf("  %11g %7.1f %6.3f", c.cm[i], c.adc[i], c.volts[i]);
    printModelCell(tp, c.cm[i], c.volts[i], tpOk);
    printModelCell(lsm, c.cm[i], c.volts[i], lsOk);
    float d = 0.0f;
    const Status s = chosen.rawToDistanceCm(uint16_t(c.adc[i] + 0.5f), uint16_t(maxRaw), vref, d);
    std::string flag = flagName(s);
    if (c.cm[i] < c.cm[peak]) flag += ", fold-back side";
    bool rises = false;
    for (size_t j = peak; j < i; ++j) rises = rises || (c.cm[j] < c.cm[i] && c.volts[i] > c.volts[j]);
    if (rises) flag += ", higher than closer points: not the wall?";
    printf("  %s\n", flag.c_str());
  }
  printf("#\n# max |error| over %g-%g cm: two-point %.2f cm, least squares %.2f cm\n", kErrLoCm, kErrHiCm,
         tpErr, lsErr);
  printf("# reported: %s%s\n", useLs ? "least squares" : "two-point",
         method == "best" ? " (smaller max error over 10-40 cm)" : " (--method)");
  const float err = useLs ? lsErr : tpErr;
  if (isnan(err)) {
    fprintf(stderr, "fit-ir: no logged point within %g-%g cm to judge the fit\n", kErrLoCm, kErrHiCm);
    return 1;
  }
  printf("K=%.3f C=%.3f max_error_10_40_cm=%.2f\n", chosen.kVoltCm(), chosen.cVolts(), err);
  return 0;
}
