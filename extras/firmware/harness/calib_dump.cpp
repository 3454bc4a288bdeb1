// el-calib-dump EEPROM_FILE: prints the calibration stored in an EEPROM image (as saved by the
// firmware harness's --eeprom or the native runner's --eeprom) as key=value lines, read through the
// library's own CalibrationStore. Exit 0 if a record loaded, 1 otherwise (with the load status).
#include <stdio.h>

#include <fstream>
#include <iterator>
#include <vector>

#include "encoderless/calib/calibration_store.h"
#include "fakes/fake_eeprom.h"

using namespace encoderless;

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: el-calib-dump EEPROM_FILE\n");
    return 64;
  }
  std::ifstream f(argv[1], std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.empty()) {
    fprintf(stderr, "el-calib-dump: cannot read %s\n", argv[1]);
    return 1;
  }
  fakes::FakeEeprom ee(uint16_t(bytes.size() > 65535 ? 65535 : bytes.size()));
  for (uint16_t i = 0; i < ee.size(); ++i) ee.write(i, bytes[i]);
  CalibrationStore<fakes::FakeEeprom> store(ee);
  CalibrationRecord r;
  const Status s = store.load(r);
  printf("status=%s\n", toString(s));
  if (s != Status::Ok) return 1;
  printf("gyro_bias_dps=%.6g\ngyro_scale=%.6g\n", r.gyroBiasDps, r.gyroScale);
  const char* motor[2] = {"left", "right"};
  const char* dir[2] = {"forward", "backward"};
  for (int m = 0; m < 2; ++m)
    for (int d = 0; d < 2; ++d) {
      const ServoSideCalib& c = r.servo[m][d];
      printf("%s_%s_stop_us=%u\n%s_%s_dead_zone_us=%u\n%s_%s_dead_zone_rate_rad_s=%.6g\n", motor[m], dir[d],
             c.stopPulseUs, motor[m], dir[d], c.deadZonePulseUs, motor[m], dir[d], c.deadZoneRateRadS);
      printf("%s_%s_top_us=%u\n%s_%s_top_rate_rad_s=%.6g\n%s_%s_yaw_sign=%d\n", motor[m], dir[d], c.topPulseUs,
             motor[m], dir[d], c.topRateRadS, motor[m], dir[d], c.yawSign);
    }
  printf("pid_kp=%.6g\npid_ki=%.6g\npid_kd=%.6g\npid_ku=%.6g\npid_tu_s=%.6g\npid_rule=%u\n", r.pidKp, r.pidKi,
         r.pidKd, r.pidKu, r.pidTuS, r.pidRule);
  for (int d = 0; d < 2; ++d)
    for (int i = 0; i < r.speedPointCount[d] && i < kSpeedPointsMax; ++i)
      printf("speed_%s_%d_command_rad_s=%.6g\nspeed_%s_%d_cm_s=%.6g\n", dir[d], i, r.speed[d][i].commandRadS, dir[d],
             i, r.speed[d][i].speedCmS);
  printf("ir_k_v_cm=%.6g\nir_c_v=%.6g\ncalibration_duration_s=%.6g\nsteps_done=0x%02x\n", r.irKVoltCm, r.irCVolt,
         r.calibrationDurationS, r.stepsDone);
  return 0;
}
