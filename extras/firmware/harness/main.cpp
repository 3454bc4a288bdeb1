// el-firmware-harness: command line of the firmware-in-the-loop harness. extras/firmware/run builds
// the sketch and calls this; see extras/firmware/README.md for the options.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "avr_harness.h"
#include "test_board.h"
#ifdef EL_HAVE_ROBOT_BOARD
#include "robot_board_factory.h"
#include "robot_config.h"
#endif

namespace {

void usage() {
  fputs(
      "usage: el-firmware-harness --elf FILE [options]\n"
      "  --board mega|uno        MCU to simulate (default mega), 16 MHz\n"
      "  --seconds N             simulated-time limit (default 10)\n"
      "  --until TEXT            stop after a UART line containing TEXT; exit 3 if it never comes\n"
      "  --eeprom FILE           EEPROM image loaded before and saved after the run\n"
      "  --servo-pins L,R        pins whose pulses drive the servos (default 7,6)\n"
      "  --servo-timeout-frames F  servoStop when no pulse rose for F frame periods (default 1.1)\n"
      "  --servo-min-us U        shorter pulses are runts: counted, not sent (default 500)\n"
      "  --input-pins P,...      digital inputs driven from the board (e.g. the button)\n"
      "  --profile-pins P,...    pins whose high intervals are timed in cycles\n"
      "  --profile-symbol NAME   a function timed from entry to return in cycles (repeatable)\n"
      "  --step-symbol NAME      splits the --profile-pins intervals into those in which this function\n"
      "                          ran (step_*) and the others (poll_*)\n"
      "  --step-pin P            the same split by the sketch: a pulse on P after an interval marks it\n"
      "  --send TEXT             bytes typed into UART0 (one per ms) from --send-at S\n"
      "  --prefix TEXT           printed before each UART line\n"
      "  --quiet                 do not print UART lines\n"
      "  --stats FILE            write key=value results\n"
      "  --pulses-csv FILE       write every servo pulse (time_s,pin,width_us)\n"
      "  --profile-csv FILE      every profiled interval: source,start_s,cycles,twi_cycles,\n"
      "                          twi_unsimulated_cycles,stepped\n"
      "  --tick-us N             world/input tick period (default 250)\n"
      "  --pc-profile N          print the N functions that took most cycles (inside the\n"
      "                          --profile-pins intervals if any, else the whole run)\n"
      "  --robot FILE [--seed N] the virtual robot (default: extras/sim/robots/gnbot.robot); its\n"
      "                          servo and button pins are the defaults of --servo-pins/--input-pins\n"
      "     --button-held S      the robot's button is held down for the first S seconds\n"
      "     --button             ...held down all the time\n"
      "     --wall-cm D          a wall across the robot's path, D cm in front of the IR sensor\n"
      "     --arena-cm W         a W x W cm arena of walls centred on the start position\n"
      "                          (both as in extras/sim/arduino/run_sketch)\n"
      "     --wall X1,Y1,X2,Y2   a wall segment, cm (repeatable); --arena XMIN,YMIN,XMAX,YMAX\n"
      "     --truth-csv FILE     ground-truth pose every 10 ms\n"
      "  --test-board            a simple board instead: register device at 0x68, scripted ADC\n"
      "     --adc-start N --adc-step N --input-low-until S\n",
      stderr);
}

std::vector<uint8_t> parsePins(const std::string& s) {
  std::vector<uint8_t> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) v.push_back(uint8_t(atoi(item.c_str())));
  return v;
}

std::vector<double> parseNumbers(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(atof(item.c_str()));
  if (v.size() != 4) {
    fprintf(stderr, "expected four numbers separated by commas: %s\n", s.c_str());
    exit(1);
  }
  return v;
}

uint64_t percentile(std::vector<uint64_t> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t i = size_t(q * double(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

void writeProfileOne(std::ostream& f, const std::string& k, const firmware::ProfileStats& s);

// Intervals with stepped == want, as their own ProfileStats.
firmware::ProfileStats subset(const firmware::ProfileStats& s, uint8_t want) {
  firmware::ProfileStats o;
  for (size_t i = 0; i < s.highCycles.size(); ++i)
    if (i < s.stepped.size() && s.stepped[i] == want) {
      o.highCycles.push_back(s.highCycles[i]);
      o.twiCycles.push_back(s.twiCycles[i]);
      o.twiMissingCycles.push_back(s.twiMissingCycles[i]);
      o.riseCycles.push_back(s.riseCycles[i]);
      o.stepped.push_back(want);
    }
  return o;
}

void writeProfile(std::ostream& f, const std::string& k, const firmware::ProfileStats& s, bool split) {
  writeProfileOne(f, k, s);
  if (!split) return;
  writeProfileOne(f, k + "step_", subset(s, 1));
  writeProfileOne(f, k + "poll_", subset(s, 0));
  // Share of the CPU the intervals took over the span they cover.
  if (s.riseCycles.size() > 1) {
    uint64_t sum = 0;
    for (uint64_t c : s.highCycles) sum += c;
    f << k << "cpu_share=" << double(sum) / double(s.riseCycles.back() + s.highCycles.back() - s.riseCycles.front()) << "\n";
  }
}

void writeProfileOne(std::ostream& f, const std::string& k, const firmware::ProfileStats& s) {
  std::vector<uint64_t> compute(s.highCycles.size());
  for (size_t i = 0; i < compute.size(); ++i) compute[i] = s.highCycles[i] - s.twiCycles[i];
  double rateHz = 0;
  if (s.riseCycles.size() > 1)
    rateHz = double(s.riseCycles.size() - 1) * 16e6 / double(s.riseCycles.back() - s.riseCycles.front());
  f << k << "count=" << s.highCycles.size() << "\n"
    << k << "median_cycles=" << percentile(s.highCycles, 0.5) << "\n"
    << k << "max_cycles=" << percentile(s.highCycles, 1.0) << "\n"
    << k << "twi_median_cycles=" << percentile(s.twiCycles, 0.5) << "\n"
    << k << "p90_cycles=" << percentile(s.highCycles, 0.9) << "\n"
    << k << "twi_max_cycles=" << percentile(s.twiCycles, 1.0) << "\n"
    << k << "compute_median_cycles=" << percentile(compute, 0.5) << "\n"
    << k << "compute_max_cycles=" << percentile(compute, 1.0) << "\n"
    << k << "twi_missing_median_cycles=" << percentile(s.twiMissingCycles, 0.5) << "\n"
    << k << "twi_missing_max_cycles=" << percentile(s.twiMissingCycles, 1.0) << "\n"
    << k << "rate_hz=" << rateHz << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  firmware::HarnessOptions opt;
  std::string statsFile, robotFile;
  bool testBoard = false;
  uint32_t seed = 1;
  uint16_t adcStart = 512, adcStep = 0;
  double inputLowUntilS = 0, buttonHeldS = 0;
  bool servoPinsGiven = false, inputPinsGiven = false;
  std::vector<std::vector<double>> walls, arenas;
  std::string truthCsv;
  int pcTop = 0;
  std::string profileCsv;
  double wallCm = -1, arenaCm = -1;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        fprintf(stderr, "missing value after %s\n", a.c_str());
        exit(1);
      }
      return argv[++i];
    };
    if (a == "--elf") opt.elf = next();
    else if (a == "--board") {
      if (!firmware::parseBoard(next(), &opt.board)) {
        fprintf(stderr, "unknown board (mega|uno)\n");
        return 1;
      }
    } else if (a == "--seconds") opt.seconds = atof(next().c_str());
    else if (a == "--until") opt.until = next();
    else if (a == "--eeprom") opt.eepromFile = next();
    else if (a == "--servo-pins") opt.servoPins = parsePins(next()), servoPinsGiven = true;
    else if (a == "--input-pins") opt.inputPins = parsePins(next()), inputPinsGiven = true;
    else if (a == "--servo-timeout-frames") opt.servoTimeoutFrames = atof(next().c_str());
    else if (a == "--servo-min-us") opt.servoMinUs = atof(next().c_str());
    else if (a == "--button-held") buttonHeldS = atof(next().c_str());
    else if (a == "--button") buttonHeldS = 1e12;
    else if (a == "--wall-cm") wallCm = atof(next().c_str());
    else if (a == "--arena-cm") arenaCm = atof(next().c_str());
    else if (a == "--wall") walls.push_back(parseNumbers(next()));
    else if (a == "--arena") arenas.push_back(parseNumbers(next()));
    else if (a == "--truth-csv") truthCsv = next();
    else if (a == "--profile-pins") opt.profilePins = parsePins(next());
    else if (a == "--profile-symbol") opt.profileSymbols.push_back(next());
    else if (a == "--step-symbol") opt.stepSymbol = next();
    else if (a == "--step-pin") opt.stepPin = atoi(next().c_str());
    else if (a == "--send") opt.sendText = next();
    else if (a == "--send-at") opt.sendAtS = atof(next().c_str());
    else if (a == "--prefix") opt.uartPrefix = next();
    else if (a == "--quiet") opt.echoUart = false;
    else if (a == "--stats") statsFile = next();
    else if (a == "--pulses-csv") opt.pulsesCsv = next();
    else if (a == "--profile-csv") profileCsv = next();
    else if (a == "--tick-us") opt.tickUs = uint32_t(atoi(next().c_str()));
    else if (a == "--pc-profile") opt.pcProfile = true, pcTop = atoi(next().c_str());
    else if (a == "--robot") robotFile = next();
    else if (a == "--seed") seed = uint32_t(atoi(next().c_str()));
    else if (a == "--test-board") testBoard = true;
    else if (a == "--adc-start") adcStart = uint16_t(atoi(next().c_str()));
    else if (a == "--adc-step") adcStep = uint16_t(atoi(next().c_str()));
    else if (a == "--input-low-until") inputLowUntilS = atof(next().c_str());
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      fprintf(stderr, "unknown option %s\n", a.c_str());
      usage();
      return 1;
    }
  }
  if (opt.elf.empty()) {
    usage();
    return 1;
  }

  std::unique_ptr<sim::Board> board;
  firmware::TestBoard* tb = nullptr;
  sim::Board* boardRef = nullptr;
#ifdef EL_HAVE_ROBOT_BOARD
  std::unique_ptr<firmware::RobotSetup> robot;
#endif
  if (testBoard) {
    tb = new firmware::TestBoard;
    tb->adcStart = adcStart;
    tb->adcStep = adcStep;
    tb->inputLowUntilUs = uint64_t(inputLowUntilS * 1e6);
    board.reset(tb);
    boardRef = tb;
  } else {
#ifdef EL_HAVE_ROBOT_BOARD
    std::string err;
    if (robotFile.empty()) robotFile = EL_SIM_DIR "/robots/gnbot.robot";
    robot.reset(new firmware::RobotSetup);
    if (!firmware::makeRobot(robotFile, seed, robot.get(), &err)) {
      fprintf(stderr, "harness: %s\n", err.c_str());
      return 1;
    }
    const sim::RobotPins& pins = robot->world->robot().pins;
    if (!servoPinsGiven) opt.servoPins = {pins.leftServo, pins.rightServo};
    if (!inputPinsGiven) opt.inputPins = {pins.button};
    {
      // The same scenes as the native runner (extras/sim/arduino/run_robot_main.cpp).
      sim::World& world = *robot->world;
      const sim::RobotConfig& cfg = world.robot();
      const sim::Pose p = world.pose();
      const double c = cos(p.headingRad), sn = sin(p.headingRad);
      if (wallCm > 0) {
        const double sx = p.xCm + c * cfg.ir.mountXCm - sn * cfg.ir.mountYCm;
        const double sy = p.yCm + sn * cfg.ir.mountXCm + c * cfg.ir.mountYCm;
        const double wx = sx + c * wallCm, wy = sy + sn * wallCm;
        world.addWall({wx - sn * 200, wy + c * 200}, {wx + sn * 200, wy - c * 200});
      }
      if (arenaCm > 0) world.addArena(p.xCm - arenaCm / 2, p.yCm - arenaCm / 2, p.xCm + arenaCm / 2, p.yCm + arenaCm / 2);
    }
    for (const auto& w : walls) robot->world->addWall({w[0], w[1]}, {w[2], w[3]});
    for (const auto& a : arenas) robot->world->addArena(a[0], a[1], a[2], a[3]);
    if (!truthCsv.empty()) robot->world->record(&robot->truth, 10000);
    if (buttonHeldS > 0) {
      sim::RobotBoard* rb = robot->board.get();
      rb->setButtonPressed(true);
      const uint64_t releaseUs = uint64_t(buttonHeldS * 1e6);
      opt.onTick = [rb, releaseUs](uint64_t nowUs) {
        if (nowUs >= releaseUs) rb->setButtonPressed(false);
      };
    }
    boardRef = robot->board.get();
#else
    (void)seed, (void)buttonHeldS, (void)servoPinsGiven, (void)inputPinsGiven, (void)wallCm, (void)arenaCm;
    fprintf(stderr, "harness: built without the virtual robot (extras/sim); use --test-board\n");
    return 1;
#endif
  }

  firmware::AvrHarness h(*boardRef, opt);
  if (!h.load()) return 1;
  firmware::RunResult r = h.run();

  fprintf(stderr, "harness: %s, %.3f s simulated in %.2f s wall, %.2f s CPU (%.1f simulated MHz, %.1f per CPU s), end: %s\n",
          firmware::boardName(opt.board), r.simulatedS, r.wallS, r.cpuS, r.simulatedMHz(), r.simulatedMHzCpu(),
          r.endName());
  fprintf(stderr, "harness: adc %u conversions; twi %u starts (%u nack), %u writes, %u reads, %u stops\n",
          r.adcConversions, r.twiStarts, r.twiNacks, r.twiWrites, r.twiReads, r.twiStops);
  if (r.stackRoomBytes)
    fprintf(stderr, "harness: stack peak %u of %u bytes above the static data%s\n", r.stackPeakBytes, r.stackRoomBytes,
            r.stackPeakBytes >= r.stackRoomBytes ? " (REACHED THE STATIC DATA)" : "");
  for (const auto& p : r.pulses) {
    const auto& s = p.second;
    if (s.count)
      fprintf(stderr, "harness: servo pin %u: %u pulses, %.2f..%.2f us (last %.2f), period %.1f us, %u stops, %u runts\n",
              p.first, s.count, s.minUs, s.maxUs, s.lastUs, s.lastPeriodUs, s.stops, s.runts);
    else
      fprintf(stderr, "harness: servo pin %u: no pulses\n", p.first);
  }
  for (const auto& p : r.profiles) {
    const auto& s = p.second;
    fprintf(stderr, "harness: profile pin %u: %zu intervals, median %llu cycles, max %llu cycles\n", p.first,
            s.highCycles.size(), (unsigned long long)percentile(s.highCycles, 0.5),
            (unsigned long long)percentile(s.highCycles, 1.0));
  }
  for (const auto& p : r.symbolProfiles) {
    const auto& s = p.second;
    fprintf(stderr, "harness: %s: %zu calls, median %llu cycles (TWI %llu), max %llu cycles\n", p.first.c_str(),
            s.highCycles.size(), (unsigned long long)percentile(s.highCycles, 0.5),
            (unsigned long long)percentile(s.twiCycles, 0.5), (unsigned long long)percentile(s.highCycles, 1.0));
  }

  if (!profileCsv.empty()) {
    FILE* f = fopen(profileCsv.c_str(), "w");
    if (f) {
      fprintf(f, "source,start_s,cycles,twi_cycles,twi_unsimulated_cycles,stepped\n");
      auto dump = [f](const std::string& src, const firmware::ProfileStats& s) {
        for (size_t i = 0; i < s.highCycles.size(); ++i)
          fprintf(f, "%s,%.7f,%llu,%llu,%llu,%d\n", src.c_str(), s.riseCycles[i] / 16e6, (unsigned long long)s.highCycles[i],
                  (unsigned long long)s.twiCycles[i], (unsigned long long)s.twiMissingCycles[i],
                  i < s.stepped.size() ? s.stepped[i] : 0);
      };
      for (const auto& p : r.profiles) dump("pin" + std::to_string(p.first), p.second);
      for (const auto& p : r.symbolProfiles) dump(p.first, p.second);
      fclose(f);
    }
  }
  auto printProfile = [pcTop](const char* what, const std::vector<std::pair<std::string, uint64_t>>& prof,
                              uint64_t total) {
    fprintf(stderr, "harness: cycles by function, %s (%llu cycles):\n", what, (unsigned long long)total);
    for (int i = 0; i < pcTop && i < int(prof.size()); ++i)
      fprintf(stderr, "  %5.1f %%  %12llu  %s\n", 100.0 * prof[i].second / double(total ? total : 1),
              (unsigned long long)prof[i].second, prof[i].first.c_str());
  };
  if (opt.pcProfile) {
    printProfile(opt.profilePins.empty() ? "whole run" : "inside the profiled intervals", r.pcProfile, r.pcProfileCycles);
    if (opt.stepPin >= 0) printProfile("step intervals only", r.pcProfileSteps, r.pcProfileStepCycles);
  }
#ifdef EL_HAVE_ROBOT_BOARD
  if (robot) {
    const sim::Pose& p = robot->world->pose();
    fprintf(stderr, "harness: truth: x %.2f cm, y %.2f cm, heading %.2f deg, path %.1f cm\n", p.xCm, p.yCm,
            p.headingRad * 180.0 / 3.14159265358979323846, robot->world->pathLengthCm());
    if (!truthCsv.empty() && !robot->truth.writeCsv(truthCsv))
      fprintf(stderr, "harness: cannot write %s\n", truthCsv.c_str());
  }
#endif
  if (!statsFile.empty()) {
    std::ofstream f(statsFile);
    f << "board=" << firmware::boardName(opt.board) << "\n"
      << "end=" << r.endName() << "\n"
      << "cycles=" << r.cycles << "\n"
      << "simulated_s=" << r.simulatedS << "\n"
      << "wall_s=" << r.wallS << "\n"
      << "simulated_mhz=" << r.simulatedMHz() << "\n"
      << "cpu_s=" << r.cpuS << "\n"
      << "simulated_mhz_cpu=" << r.simulatedMHzCpu() << "\n"
      << "uart_lines=" << r.uartLines << "\n"
      << "adc_conversions=" << r.adcConversions << "\n"
      << "twi_starts=" << r.twiStarts << "\n"
      << "twi_nacks=" << r.twiNacks << "\n"
      << "twi_writes=" << r.twiWrites << "\n"
      << "twi_reads=" << r.twiReads << "\n"
      << "twi_stops=" << r.twiStops << "\n"
      << "twi_busy_cycles=" << r.twiBusyCycles << "\n"
      << "twi_missing_cycles=" << r.twiMissingCycles << "\n"
      << "simavr_errors=" << r.simavrErrors << "\n"
      << "stack_peak_bytes=" << r.stackPeakBytes << "\n"
      << "stack_room_bytes=" << r.stackRoomBytes << "\n";
    f.precision(10);
    for (const auto& p : r.pulses) {
      const auto& s = p.second;
      std::string k = "servo" + std::to_string(p.first) + "_";
      f << k << "count=" << s.count << "\n"
        << k << "min_us=" << s.minUs << "\n"
        << k << "max_us=" << s.maxUs << "\n"
        << k << "mean_us=" << (s.count ? s.sumUs / s.count : 0) << "\n"
        << k << "last_us=" << s.lastUs << "\n"
        << k << "period_us=" << s.lastPeriodUs << "\n"
        << k << "stops=" << s.stops << "\n"
        << k << "runts=" << s.runts << "\n";
      f << k << "widths=";
      bool first = true;
      for (const auto& w : s.widthsUs) {
        f << (first ? "" : " ") << w.first << ":" << w.second;
        first = false;
      }
      f << "\n";
    }
    for (const auto& p : r.profiles)
      writeProfile(f, "profile" + std::to_string(p.first) + "_", p.second,
                   !opt.stepSymbol.empty() || opt.stepPin >= 0);
    for (const auto& p : r.symbolProfiles) writeProfile(f, "symbol_" + p.first + "_", p.second, false);
#ifdef EL_HAVE_ROBOT_BOARD
    if (robot) {
      const sim::Pose& p = robot->world->pose();
      f << "truth_x_cm=" << p.xCm << "\n"
        << "truth_y_cm=" << p.yCm << "\n"
        << "truth_heading_deg=" << p.headingRad * 180.0 / 3.14159265358979323846 << "\n"
        << "truth_path_cm=" << robot->world->pathLengthCm() << "\n";
    }
#endif
    if (tb) {
      f << "test_mpu_pwr_mgmt_1=" << int(tb->mpu.regs[0x6B]) << "\n"
        << "test_mpu_writes=" << tb->mpu.writes << "\n";
      for (const auto& p : tb->lastPulseUs) f << "test_servo" << int(p.first) << "_last_us=" << p.second << "\n";
    }
  }

  if (r.end == firmware::RunResult::End::Crashed) return 2;
  if (!opt.until.empty() && r.end != firmware::RunResult::End::Marker) return 3;
  return 0;
}
