#include "models/servo_model.h"

#include <algorithm>
#include <cmath>

namespace sim {

ServoModel::ServoModel(const ServoParams& p, double wheelRadiusCm, double separationCm) : p_(p) {
  // A measured table's quantisation floor (the gyro's last bit inside the dead band) reads as 0.
  for (double& v : p_.tableRate)
    if (std::fabs(v) < p_.tableZeroBelow) v = 0;
  if (p_.useTable && p_.tableSmoothUs > 0) {
    const std::vector<double>& x = p_.tablePulseUs;
    const std::vector<double> y = p_.tableRate;
    for (size_t i = 0; i < x.size(); ++i) {
      if (y[i] == 0) continue;
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (size_t j = 0; j < x.size(); ++j) {
        if (std::fabs(x[j] - x[i]) > p_.tableSmoothUs || (y[j] > 0) != (y[i] > 0) || y[j] == 0) continue;
        const double u = x[j] - x[i];
        n += 1, sx += u, sy += y[j], sxx += u * u, sxy += u * y[j];
      }
      const double den = n * sxx - sx * sx;
      // value of the local line at x[i] (u = 0): its intercept; the plain mean if degenerate
      double v = den > 1e-12 ? (sy * sxx - sx * sxy) / den : sy / n;
      if ((v > 0) != (y[i] > 0)) v = 0;  // never flip a point across the band
      p_.tableRate[i] = v;
    }
  }
  const double r = p.unitsWheelRadiusCm > 0 ? p.unitsWheelRadiusCm : wheelRadiusCm;
  const double d = p.unitsSeparationCm > 0 ? p.unitsSeparationCm : separationCm;
  switch (p.units) {
    case RateUnits::PivotRadS: toShaft_ = d / r; break;
    case RateUnits::WheelRadS: toShaft_ = 1.0; break;
    case RateUnits::RimCmS: toShaft_ = 1.0 / r; break;
  }
  frameUs_ = uint64_t(std::llround(p.framePeriodMs * 1000.0));
  if (frameUs_ == 0) frameUs_ = 1;
  nextFrameUs_ = uint64_t(std::llround(std::max(0.0, p.framePhaseMs) * 1000.0));
}

double ServoModel::curveRate(double pulseUs) const {
  const double q = pulseUs - p_.offsetUs;
  double r = 0;
  if (p_.useTable) {
    const auto& x = p_.tablePulseUs;
    const auto& y = p_.tableRate;
    if (x.empty()) return 0;
    if (q <= x.front()) {
      r = y.front();
    } else if (q >= x.back()) {
      r = y.back();
    } else {
      const size_t i = size_t(std::upper_bound(x.begin(), x.end(), q) - x.begin());  // x[i-1] <= q < x[i]
      const double f = (q - x[i - 1]) / (x[i] - x[i - 1]);
      r = y[i - 1] + f * (y[i] - y[i - 1]);
    }
  } else if (q < p_.deadLowUs) {
    const double u = p_.deadLowUs - q;
    r = p_.shape == ServoShape::Tanh ? p_.satLow * std::tanh(p_.slopeLow * u / p_.satLow)
                                     : std::min(p_.slopeLow * u, p_.satLow);
  } else if (q > p_.deadHighUs) {
    const double u = q - p_.deadHighUs;
    r = -(p_.shape == ServoShape::Tanh ? p_.satHigh * std::tanh(p_.slopeHigh * u / p_.satHigh)
                                       : std::min(p_.slopeHigh * u, p_.satHigh));
  }
  return p_.gain * r;
}

double ServoModel::steadyWheelRadS(double pulseUs) const { return p_.mount * toShaft_ * curveRate(pulseUs); }

void ServoModel::command(uint16_t pulseUs) {
  commanded_ = true;
  cmdUs_ = pulseUs;
  pulsed_ = pulsePending_ = false;
}

void ServoModel::stop() {
  commanded_ = false;
  if (pulsed_) {
    // The caller knows the pulses have ceased (a missing one, a detach): no frame to wait for.
    pulsed_ = pulsePending_ = false;
    latch(0);
  }
}

void ServoModel::pulse(uint16_t widthUs, uint64_t endUs) {
  // One pulse per frame reaches a step at most, unless steps are longer than a frame: an older
  // one still waiting acts now.
  if (pulsePending_) latch(pulseUs_);
  pulsed_ = pulsePending_ = true;
  commanded_ = true;
  cmdUs_ = pulseUs_ = widthUs;
  pulseEndUs_ = endUs;
}

void ServoModel::latch(uint16_t w) {
  if (w != latchedUs_) {
    latchedUs_ = w;
    target_ = w ? steadyWheelRadS(w) : 0.0;
  }
}

void ServoModel::advance(uint64_t nowUs, double dtS) {  // nowUs = the step's start
  if (nowUs >= nextFrameUs_) {
    // Every frame that started up to now latches the current command; only the last one matters
    // (while pulses drive the servo the frames pass unused).
    const uint64_t n = (nowUs - nextFrameUs_) / frameUs_ + 1;
    nextFrameUs_ += n * frameUs_;
    if (!pulsed_) latch(commanded_ ? cmdUs_ : 0);
  }
  if (pulsePending_) {
    const double intoS = pulseEndUs_ > nowUs ? double(pulseEndUs_ - nowUs) * 1e-6 : 0.0;
    if (intoS < dtS) {
      pulsePending_ = false;
      if (intoS > 0 && pulseUs_ != latchedUs_) {
        // The pulse ends inside the step: the old width up to its end, the new one after it.
        rate_ += (target_ - rate_) * lagFactor(intoS);
        latch(pulseUs_);
        rate_ += (target_ - rate_) * lagFactor(dtS - intoS);
        return;
      }
      latch(pulseUs_);
    }
  }
  if (dtS != alphaDt_) {
    alphaDt_ = dtS;
    alpha_ = lagFactor(dtS);
  }
  rate_ += (target_ - rate_) * alpha_;
}

}  // namespace sim
