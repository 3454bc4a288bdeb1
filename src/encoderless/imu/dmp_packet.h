// DMP FIFO packets: the Q30 quaternion at the start of both MotionApps layouts, and yaw, pitch and
// roll from it. The DMP quaternion is the body-to-world rotation with Z up, so a counter-clockwise
// turn seen from above is a positive yaw here (i2cdevlib's dmpGetYawPitchRoll reports it negated).
#ifndef ENCODERLESS_IMU_DMP_PACKET_H
#define ENCODERLESS_IMU_DMP_PACKET_H

#include <math.h>
#include <stdint.h>

#include "../core/angle.h"

namespace encoderless {

struct Quaternion {
  float w = 1.0f, x = 0.0f, y = 0.0f, z = 0.0f;
};

/// Big-endian int32 at p.
inline int32_t readBe32(const uint8_t* p) {
  return int32_t(uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]));
}

/// Reads the quaternion (int32 Q30 w, x, y, z at bytes 0..15 of a MotionApps 2.0 or 6.12 packet)
/// and normalises it. Returns false (q untouched) when its norm is far from 1, which is what a
/// misaligned packet looks like.
inline bool parseDmpQuaternion(const uint8_t* packet, Quaternion& q) {
  const float k = 1.0f / 1073741824.0f;
  const float w = float(readBe32(packet)) * k, x = float(readBe32(packet + 4)) * k;
  const float y = float(readBe32(packet + 8)) * k, z = float(readBe32(packet + 12)) * k;
  const float n2 = w * w + x * x + y * y + z * z;
  if (!(n2 > 0.81f && n2 < 1.21f)) return false;
  const float inv = 1.0f / sqrtf(n2);
  q.w = w * inv;
  q.x = x * inv;
  q.y = y * inv;
  q.z = z * inv;
  return true;
}

/// Yaw (rotation about world Z, CCW positive seen from above), degrees in (-180, 180].
inline float quaternionYawDeg(const Quaternion& q) {
  return radToDeg(atan2f(2.0f * (q.w * q.z + q.x * q.y), 1.0f - 2.0f * (q.y * q.y + q.z * q.z)));
}
/// Pitch (rotation about body Y, right-hand rule), degrees in [-90, 90].
inline float quaternionPitchDeg(const Quaternion& q) {
  float s = 2.0f * (q.w * q.y - q.z * q.x);
  if (s > 1.0f) s = 1.0f;
  if (s < -1.0f) s = -1.0f;
  return radToDeg(asinf(s));
}
/// Roll (rotation about body X, right-hand rule), degrees in (-180, 180].
inline float quaternionRollDeg(const Quaternion& q) {
  return radToDeg(atan2f(2.0f * (q.w * q.x + q.y * q.z), 1.0f - 2.0f * (q.x * q.x + q.y * q.y)));
}

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_DMP_PACKET_H
