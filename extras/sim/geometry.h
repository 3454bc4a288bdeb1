// Plane geometry for the simulated world: points, wall segments, ray casting and distances.
// Units are cm and radians; angles are counter-clockwise positive (x forward at heading 0, y left).
#ifndef ENCODERLESS_SIM_GEOMETRY_H
#define ENCODERLESS_SIM_GEOMETRY_H

#include <cmath>
#include <vector>

namespace sim {

constexpr double kPi = 3.14159265358979323846;
inline double degToRad(double d) { return d * kPi / 180.0; }
inline double radToDeg(double r) { return r * 180.0 / kPi; }
/// r wrapped to (-pi, pi].
inline double wrapPi(double r) {
  double w = std::fmod(r, 2 * kPi);
  if (w > kPi) w -= 2 * kPi;
  if (w <= -kPi) w += 2 * kPi;
  return w;
}

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

/// A wall: a line segment from a to b (cm).
struct Segment {
  Vec2 a, b;
};

/// Where a ray first meets a set of segments.
struct RayHit {
  bool hit = false;
  double distanceCm = 0;   // along the ray from its origin
  double incidenceRad = 0; // angle between the ray and the wall's normal, 0..pi/2
  int segment = -1;        // index of the wall that was hit
};

/// Casts a ray from `origin` in direction `angleRad`, up to maxCm. Segments seen edge-on are
/// ignored; a ray starting exactly on a wall sees that wall at distance 0.
inline RayHit castRay(Vec2 origin, double angleRad, const std::vector<Segment>& walls, double maxCm) {
  RayHit best;
  const Vec2 d{std::cos(angleRad), std::sin(angleRad)};
  double bestT = maxCm;
  for (size_t i = 0; i < walls.size(); ++i) {
    const Vec2 e = walls[i].b - walls[i].a;
    const double den = cross(d, e);
    if (std::fabs(den) < 1e-12) continue;  // parallel
    const Vec2 w = walls[i].a - origin;
    const double t = cross(w, e) / den;      // along the ray
    const double u = cross(w, d) / den;      // along the segment, 0..1
    if (t < 0 || u < 0 || u > 1 || t > bestT) continue;
    bestT = t;
    best.hit = true;
    best.distanceCm = t;
    best.segment = int(i);
    const double len = norm(e);
    // |sin| of the angle between ray and wall = |cos| of the angle to the normal.
    const double c = std::fabs(den) / len;
    best.incidenceRad = std::acos(c > 1 ? 1 : c);
  }
  return best;
}

/// Distance from point p to segment s (cm).
inline double distanceToSegment(Vec2 p, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double l2 = dot(e, e);
  double t = l2 > 0 ? dot(p - s.a, e) / l2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return norm(p - (s.a + t * e));
}

}  // namespace sim

#endif  // ENCODERLESS_SIM_GEOMETRY_H
