// The imu component: MPU6050 register map, polled driver (raw-gyro and DMP modes), yaw integration,
// bias calibration at rest and the zero-velocity update.
#ifndef ENCODERLESS_IMU_IMU_H
#define ENCODERLESS_IMU_IMU_H

#include "dmp_image.h"
#include "dmp_packet.h"
#include "mpu6050.h"
#include "mpu6050_registers.h"
#include "rate_block.h"
#include "rest_calibration.h"
#include "sample_clock.h"
#include "yaw_integrator.h"
#include "zero_rate_update.h"

#endif  // ENCODERLESS_IMU_IMU_H
