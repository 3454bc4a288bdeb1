// The motor maps, the mixer, both auto-tuners and the heading PID in the virtual GNBot: gyro
// calibrated at rest, servo maps fitted from a simulated pivot sweep (one wheel turning, the other
// stopped, yaw rate from the library's MPU6050 driver on the world's I2C bus), the thesis's gain
// search and the relay tuner, then a 90 deg step with the PID tuned by each. Figures go to stdout
// (extras/tools/tune-report prints them) and, as CSV and SVG, to EL_OUT_DIR.
#include <doctest/doctest.h>
#include <math.h>
#include <stdio.h>

#include <string>
#include <vector>

#include "encoderless/control/control.h"
#include "encoderless/imu/mpu6050.h"
#include "encoderless/motor/motor.h"
#include "svg_plot.h"
#include "world.h"

using namespace encoderless;

namespace {

const uint32_t kControlUs = 10000;  // 100 Hz control loop

// The ServoOutput seam onto a servo of the simulated world.
struct SimServo {
  sim::World* world;
  sim::Side side;
  bool on;
  void writeMicroseconds(uint16_t us) {
    world->servoWrite(side, us);
    on = true;
  }
  void stop() {
    world->servoStop(side);
    on = false;
  }
  bool active() const { return on; }
};

// A virtual robot from extras/sim/robots (gnbot: the default GNBot, built from the real data).
sim::RobotConfig robotFile(const std::string& name) {
  return sim::loadRobotFile(std::string(EL_SIM_DIR) + "/robots/" + name + ".robot");
}

struct Rig {
  sim::World world;
  SimServo left, right;
  Mixer<SimServo, SimServo> mixer;
  Mpu6050<fakes::FakeI2cBus> imu;

  explicit Rig(const sim::RobotConfig& cfg, uint32_t seed = 3)
      : world(cfg, seed),
        left{&world, sim::Side::Left, false},
        right{&world, sim::Side::Right, false},
        mixer(left, right),
        imu(world.i2c()) {}

  uint32_t now() const { return uint32_t(world.nowUs()); }
  float yawDeg() const { return imu.yawDeg(); }
  double truthDeg() const { return world.pose().headingRad * 57.29577951308232; }
  void tick() {
    world.advanceBy(kControlUs);
    imu.update(now());
  }
  void wait(double s) {
    for (int i = 0; i < int(s * 1e6 / kControlUs + 0.5); ++i) tick();
  }
  // Wake the gyro and measure its bias at rest (calibration step A).
  void startImu() {
    REQUIRE(int(imu.begin(now())) == int(Status::Ok));
    wait(0.2);
    imu.calibrateAtRest(now());
    for (int i = 0; i < 3000 && imu.isCalibrating(); ++i) tick();
    REQUIRE(int(imu.calibrationStatus()) == int(Status::Ok));
  }
};

struct SweepData {
  std::vector<uint16_t> pulse;
  std::vector<float> rate;
};

// Thesis's response-curve experiment: one servo swept, the other stopped; rate from the gyro.
SweepData sweep(Rig& rig, sim::Side side) {
  SweepData d;
  SimServo& s = side == sim::Side::Left ? rig.left : rig.right;
  rig.left.stop();
  rig.right.stop();
  for (uint16_t p = 1000; p <= 2000; p = uint16_t(p + 10)) {
    s.writeMicroseconds(p);
    rig.wait(0.2);  // frames, servo lag
    const float y0 = rig.yawDeg();
    rig.wait(0.3);
    d.pulse.push_back(p);
    d.rate.push_back(degToRad(angleDiffDeg(rig.yawDeg(), y0) / 0.3f));
  }
  s.stop();
  rig.wait(0.3);
  return d;
}

// Steady yaw rate of the world's servo alone at a pulse (ground truth), rad/s.
double trueRateAt(const sim::RobotConfig& cfg, sim::Side side, uint16_t pulse) {
  sim::World w(cfg, 9);
  w.setImuEnabled(false);
  w.servoWrite(side, pulse);
  w.advanceTo(1500000);
  return w.yawRateRadS();
}

template <class Tuner>
TuningResult runTuner(Rig& rig, Tuner& tuner, std::vector<double>* t, std::vector<double>* yaw) {
  const double t0 = rig.world.nowUs() * 1e-6;
  const float yaw0 = rig.yawDeg();
  for (int i = 0; i < 10000 && !tuner.isDone(); ++i) {
    const float cmd = tuner.update(rig.now(), rig.yawDeg());
    rig.mixer.drive(0.0f, cmd);
    if (t) {
      t->push_back(rig.world.nowUs() * 1e-6 - t0);
      yaw->push_back(rig.yawDeg() - yaw0);
    }
    rig.tick();
  }
  rig.mixer.stop();
  rig.wait(0.5);
  return tuner.result(TuningRule::TyreusLuybenPid);
}

struct Step {
  std::vector<double> t, target, yaw, truth, cmd;
  double overshootPct = 0, settleS = 0, finalErrDeg = 0;
};

// A step of stepDeg (from rest) with the tuned PID; metrics on the ground-truth heading.
Step stepResponse(Rig& rig, const PidGains& g, double stepDeg = 90.0, double durationS = 3.0) {
  Step st;
  Pid pid(g, rig.mixer.maxYawRateDps());
  pid.setIntegralLimit(0.25f * rig.mixer.maxYawRateDps());
  const double truth0 = rig.truthDeg();
  const float target = rig.yawDeg() + float(stepDeg);
  bool saturated = false;
  double peak = -1e9, lastOutside = 0;
  const int n = int(durationS * 1e6 / kControlUs);
  for (int i = 0; i < n; ++i) {
    const float out = pid.updateHeading(target, rig.yawDeg(), kControlUs * 1e-6f, saturated);
    const MixResult m = rig.mixer.drive(0.0f, out);
    saturated = m.yawSaturated;
    rig.tick();
    const double ts = (i + 1) * kControlUs * 1e-6;
    const double moved = rig.truthDeg() - truth0;
    st.t.push_back(ts);
    st.target.push_back(stepDeg);
    st.truth.push_back(moved);
    st.yaw.push_back(angleDiffDeg(rig.yawDeg(), target) + stepDeg);
    st.cmd.push_back(out);
    peak = fmax(peak, moved);
    if (fabs(moved - stepDeg) > 2.0) lastOutside = ts;
  }
  rig.mixer.stop();
  rig.wait(0.5);
  st.overshootPct = fmax(0.0, peak - stepDeg) / stepDeg * 100.0;
  st.settleS = lastOutside;
  st.finalErrDeg = st.truth.back() - stepDeg;
  return st;
}

// Servo maps from a simulated sweep of each motor; optionally plotted and checked against the
// world's own servo curves.
struct Fitted {
  ServoMap maps[2];
  SweepFitResult fit[2];
  SweepData data[2];
};
const sim::Side kSides[2] = {sim::Side::Left, sim::Side::Right};
const char* const kMotor[2] = {"left", "right"};

Fitted fitMaps(Rig& rig) {
  Fitted f;
  for (int m = 0; m < 2; ++m) {
    f.data[m] = sweep(rig, kSides[m]);
    f.fit[m] = fitSweep(f.data[m].pulse.data(), f.data[m].rate.data(), uint16_t(f.data[m].pulse.size()));
    CAPTURE(kMotor[m]);
    REQUIRE(int(f.fit[m].status) == int(Status::Ok));
    f.maps[m] = f.fit[m].map;
  }
  rig.mixer.setMaps(f.maps[0], f.maps[1]);
  return f;
}

struct Tuned {
  TuningResult search, relay;
  std::vector<double> searchT, searchYaw, relayT, relayYaw;
};

// Both tuners, one after the other, on the robot as it stands; Tyreus-Luyben gains.
Tuned tuneBoth(Rig& rig) {
  Tuned t;
  const float maxRate = rig.mixer.maxYawRateDps();
  UltimateGainSearchConfig sc;
  sc.maxRateDps = maxRate;
  UltimateGainSearch search(sc);
  REQUIRE(int(search.begin(rig.now(), rig.yawDeg())) == int(Status::Busy));
  t.search = runTuner(rig, search, &t.searchT, &t.searchYaw);
  RelayAutotunerConfig rc;
  rc.relayRateDps = 0.5f * maxRate;  // with the default 0.5 deg band: full rate at 1 deg
  RelayAutotuner relay(rc);
  REQUIRE(int(relay.begin(rig.now(), rig.yawDeg())) == int(Status::Busy));
  t.relay = runTuner(rig, relay, &t.relayT, &t.relayYaw);
  return t;
}

std::string outDir() {
#ifdef EL_OUT_DIR
  return EL_OUT_DIR;
#else
  return "build/out";
#endif
}

}  // namespace

TEST_CASE("virtual GNBot: sweep-fitted maps, both tuners, tuned 90 deg steps") {
  const sim::RobotConfig cfg = robotFile("gnbot");
  Rig rig(cfg);
  rig.startImu();

  // --- servo maps from a simulated sweep ---
  const Fitted f = fitMaps(rig);
  sim::SvgPlot sweepPlot("Simulated pivot sweep and fitted servo maps", "pulse (us)", "yaw rate (rad/s)");
  for (int m = 0; m < 2; ++m) {
    const SweepFitResult& r = f.fit[m];
    CAPTURE(kMotor[m]);
    for (uint16_t p : {uint16_t(1300), uint16_t(1650)}) {
      const double truth = trueRateAt(cfg, kSides[m], p);
      const float fit = r.map.rateAt(p);
      printf("sweep %-5s: dead band %u-%u us, rate at %u us: fit %.3f, world %.3f rad/s (%+.1f %%)\n", kMotor[m],
             r.deadBandLowUs, r.deadBandHighUs, p, fit, truth, 100.0 * (fit / truth - 1.0));
      CHECK(fabs(fit / truth - 1.0) < 0.05);
    }
    std::vector<double> x, y, fx, fy;
    for (size_t i = 0; i < f.data[m].pulse.size(); ++i) {
      x.push_back(f.data[m].pulse[i]);
      y.push_back(f.data[m].rate[i]);
    }
    for (int p = 1000; p <= 2000; p += 2) {
      fx.push_back(p);
      fy.push_back(r.map.rateAt(float(p)));
    }
    sim::PlotStyle dots;
    dots.line = false;
    dots.markers = true;
    sweepPlot.addPoints(std::string(kMotor[m]) + " measured", x, y, dots);
    sweepPlot.addSeries(std::string(kMotor[m]) + " map", fx, fy);
  }
  CHECK(sweepPlot.write(outDir() + "/control_sweep_maps.svg"));
  const float maxRate = rig.mixer.maxYawRateDps();
  printf("mixer: max yaw rate %.1f deg/s\n", maxRate);
  REQUIRE(maxRate > 60.0f);

  // --- the two tuners ---
  const Tuned t = tuneBoth(rig);
  const TuningResult &rs = t.search, &rr = t.relay;
  printf("search: %s, Ku %.2f 1/s, Tu %.3f s, %u trials, %.2f s\n", toString(rs.status), rs.ultimateGain,
         rs.ultimatePeriodS, rs.trials, rs.durationS);
  printf("relay : %s, Ku %.2f 1/s, Tu %.3f s, %u cycles, amplitude %.2f deg, %.2f s\n", toString(rr.status),
         rr.ultimateGain, rr.ultimatePeriodS, rr.trials, rr.amplitudeDeg, rr.durationS);
  REQUIRE(int(rs.status) == int(Status::Ok));
  REQUIRE(int(rr.status) == int(Status::Ok));
  const double kuRatio = rr.ultimateGain / rs.ultimateGain, tuRatio = rr.ultimatePeriodS / rs.ultimatePeriodS;
  printf("relay / search: Ku %.2f, Tu %.2f, duration %.2f\n", kuRatio, tuRatio, rr.durationS / rs.durationS);
  CHECK(fabs(kuRatio - 1.0) < 0.25);
  CHECK(fabs(tuRatio - 1.0) < 0.25);
  CHECK(rr.durationS < rs.durationS / 3.0f);

  // --- steps with the PID tuned by each ---
  const TuningResult* results[2] = {&rs, &rr};
  const char* tuner[2] = {"search", "relay"};
  Step steps[2];
  for (int k = 0; k < 2; ++k) {
    const PidGains& g = results[k]->gains;
    steps[k] = stepResponse(rig, g);
    printf("step 90 deg, %s-tuned %s (Kp %.2f, Ki %.2f, Kd %.3f): overshoot %.1f %%, settled within 2 deg after "
           "%.2f s, final error %+.2f deg\n",
           tuner[k], toString(results[k]->rule), g.kp, g.ki, g.kd, steps[k].overshootPct, steps[k].settleS,
           steps[k].finalErrDeg);
    CAPTURE(tuner[k]);
    CHECK(steps[k].overshootPct < 10.0);
    CHECK(steps[k].settleS <= 1.5);
    // a small step, where the PID works in its linear range rather than at the rate limit
    const Step small = stepResponse(rig, g, 10.0, 2.0);
    printf("step 10 deg, %s-tuned: overshoot %.1f %%, settled within 2 deg after %.2f s, final error %+.2f deg\n",
           tuner[k], small.overshootPct, small.settleS, small.finalErrDeg);
    CHECK(small.overshootPct < 25.0);
    CHECK(small.settleS <= 1.0);
  }

  // --- figures ---
  const std::string csvPath = outDir() + "/control_step_response.csv";
  FILE* csv = fopen(csvPath.c_str(), "w");
  REQUIRE(csv != nullptr);
  fprintf(csv, "# 90 deg yaw step in the virtual GNBot; heading change from ground truth and from the gyro, deg\n");
  fprintf(csv, "t_s,target_deg,search_truth_deg,search_gyro_deg,search_cmd_dps,relay_truth_deg,relay_gyro_deg,"
               "relay_cmd_dps\n");
  for (size_t i = 0; i < steps[0].t.size() && i < steps[1].t.size(); ++i)
    fprintf(csv, "%.3f,%.1f,%.3f,%.3f,%.2f,%.3f,%.3f,%.2f\n", steps[0].t[i], steps[0].target[i], steps[0].truth[i],
            steps[0].yaw[i], steps[0].cmd[i], steps[1].truth[i], steps[1].yaw[i], steps[1].cmd[i]);
  fclose(csv);
  sim::SvgPlot plot("90 deg yaw step, PID tuned by each auto-tuner (virtual GNBot)", "time (s)", "heading (deg)");
  plot.addSeries("target", steps[0].t, steps[0].target);
  plot.addSeries("gain search", steps[0].t, steps[0].truth);
  plot.addSeries("relay", steps[1].t, steps[1].truth);
  plot.addHLine(92.0, "+-2 deg");
  plot.addHLine(88.0);
  CHECK(plot.write(outDir() + "/control_step_response.svg"));
  sim::SvgPlot tplot("Auto-tuning runs (virtual GNBot)", "time (s)", "heading from start (deg)");
  tplot.addSeries("gain search", t.searchT, t.searchYaw);
  tplot.addSeries("relay", t.relayT, t.relayYaw);
  CHECK(tplot.write(outDir() + "/control_tuning_runs.svg"));
  printf("figures: %s, %s/control_step_response.svg, control_tuning_runs.svg, control_sweep_maps.svg\n",
         csvPath.c_str(), outDir().c_str());
}

TEST_CASE("the tuners agree on the other virtual robots too") {
  for (const char* name : {"equal_wheels", "bigger_left_wheel", "bigger_right_wheel", "foam"}) {
    CAPTURE(name);
    Rig rig(robotFile(name));
    rig.startImu();
    fitMaps(rig);
    const Tuned t = tuneBoth(rig);
    REQUIRE(int(t.search.status) == int(Status::Ok));
    REQUIRE(int(t.relay.status) == int(Status::Ok));
    const Step st = stepResponse(rig, t.relay.gains);
    printf("%-18s: search Ku %.1f Tu %.3f (%.1f s), relay Ku %.1f Tu %.3f (%.1f s); relay-tuned 90 deg step: "
           "overshoot %.1f %%, settled %.2f s\n",
           name, t.search.ultimateGain, t.search.ultimatePeriodS, t.search.durationS, t.relay.ultimateGain,
           t.relay.ultimatePeriodS, t.relay.durationS, st.overshootPct, st.settleS);
    CHECK(fabs(t.relay.ultimateGain / t.search.ultimateGain - 1.0) < 0.25);
    CHECK(fabs(t.relay.ultimatePeriodS / t.search.ultimatePeriodS - 1.0) < 0.25);
    CHECK(st.overshootPct < 10.0);
    CHECK(st.settleS <= 1.5);
  }
}
