// The robot files' "(derived)" numbers still agree with what `fidelity --derive` computes from the
// real data (so nobody tunes a robot file by hand to make a fidelity row pass).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "fidelity/derive.h"
#include "robot_config.h"

using namespace sim;

namespace {
std::string robots() { return std::string(EL_SIM_DIR) + "/robots"; }
std::string data() { return std::string(EL_DATA_DIR) + "/gnbot"; }
}  // namespace

// Robot files hold the derived numbers rounded for reading.
#define CHECK_CLOSE(file, derived, tol) CHECK(std::fabs((file) - (derived)) <= (tol))

TEST_CASE("gnbot, foam, wheel and IR robots match the derivation from the data") {
  const Derivation d = deriveFromData(data(), robots());
  REQUIRE_MESSAGE(d.ok, d.why);
  const RobotConfig g = loadRobotFile(robots() + "/gnbot.robot");
  CHECK_CLOSE(g.separationCm, d.separationCm, 0.006);
  CHECK_CLOSE(g.left.unitsSeparationCm, d.separationCm, 0.006);
  CHECK_CLOSE(g.surface.forwardFactor, d.tableForwardFactor, 0.0006);
  CHECK_CLOSE(g.surface.backwardFactor, d.tableBackwardFactor, 0.0006);
  CHECK_CLOSE(g.left.lagMs, d.lagMs, 0.51);
  const IrDerivation& r2 = d.ir[1];
  CHECK_CLOSE(g.ir.kVcm, r2.kVcm, 0.006);
  CHECK_CLOSE(g.ir.cV, r2.cV, 0.0006);
  CHECK_CLOSE(g.ir.noiseV, r2.noiseV, 0.0006);

  const RobotConfig f = loadRobotFile(robots() + "/foam.robot");
  CHECK_CLOSE(f.surface.forwardFactor, d.foamForwardFactor, 0.0006);
  CHECK_CLOSE(f.surface.backwardFactor, d.foamBackwardFactor, 0.0006);

  const RobotConfig bl = loadRobotFile(robots() + "/bigger_left_wheel.robot");
  const RobotConfig br = loadRobotFile(robots() + "/bigger_right_wheel.robot");
  CHECK_CLOSE(bl.leftWheelRadiusCm, g.leftWheelRadiusCm * d.biggerWheelRatio, 0.002);
  CHECK_CLOSE(br.rightWheelRadiusCm, g.rightWheelRadiusCm * d.biggerWheelRatio, 0.002);

  const RobotConfig e = loadRobotFile(robots() + "/equal_wheels.robot");
  CHECK_FALSE(e.left.useTable);
  CHECK_CLOSE(e.left.deadLowUs, d.deadLowUs, 0.5);
  CHECK_CLOSE(e.right.deadHighUs, d.deadHighUs, 0.5);
  CHECK_CLOSE(e.left.slopeLow, d.slopeLow, 0.000006);
  CHECK_CLOSE(e.left.slopeHigh, d.slopeHigh, 0.000006);
  CHECK_CLOSE(e.left.satLow, d.satLow, 0.0006);
  CHECK_CLOSE(e.left.satHigh, d.satHigh, 0.0006);

  const char* names[] = {"ir_robot1", "ir_robot2", "ir_sensor_a"};
  for (int i = 0; i < 3; ++i) {
    CAPTURE(names[i]);
    const RobotConfig r = loadRobotFile(robots() + "/" + names[i] + ".robot");
    CHECK_CLOSE(r.ir.kVcm, d.ir[i].kVcm, 0.006);
    CHECK_CLOSE(r.ir.cV, d.ir[i].cV, 0.0006);
    CHECK_CLOSE(r.ir.peakV, d.ir[i].peakV, 0.006);
    CHECK_CLOSE(r.ir.contactV, d.ir[i].contactV, 0.006);
    CHECK_CLOSE(r.ir.noiseV, d.ir[i].noiseV, 0.0006);
  }
}

TEST_CASE("the derivation reads physically sensible numbers from the data") {
  const Derivation d = deriveFromData(data(), robots());
  REQUIRE(d.ok);
  CHECK(d.separationCm > 8.0);   // "about 9 cm"
  CHECK(d.separationCm < 10.5);
  CHECK(d.biggerWheelRatio > 1.05);
  CHECK(d.deadLowUs > 1420);
  CHECK(d.deadHighUs < 1520);
  CHECK(d.lagMs > 5);
  CHECK(d.lagMs < 100);
  CHECK(d.foamForwardFactor < d.tableForwardFactor);  // foam is slower
  CHECK(d.unitMaps.ok);
}
