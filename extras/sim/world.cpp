#include "world.h"

#include <algorithm>
#include <cmath>

#include "recorder.h"

namespace sim {
namespace {

uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

World::World(const RobotConfig& robot, uint32_t seed) : cfg_(robot), stepUs_(robot.stepUs ? robot.stepUs : 1000) {
  const uint64_t s = seed ? seed : cfg_.seed;
  servo_[0] = ServoModel(cfg_.left, cfg_.leftWheelRadiusCm, cfg_.separationCm);
  servo_[1] = ServoModel(cfg_.right, cfg_.rightWheelRadiusCm, cfg_.separationCm);
  ir_ = SharpIrModel(cfg_.ir, splitmix(s * 3 + 1));
  rng_.seed(splitmix(s * 3 + 2));
  if (cfg_.gyroEnabled) {
    Mpu6050Params g = cfg_.gyro;
    g.seed = uint32_t(splitmix(s * 3 + 3));
    imu_.reset(new Mpu6050Model(g));
    bus_.attach(g.address, imu_.get());
    imuOn_ = true;
  }
  pose_.xCm = cfg_.startXCm;
  pose_.yCm = cfg_.startYCm;
  pose_.headingRad = degToRad(cfg_.startHeadingDeg);
  const double dt = stepUs_ * 1e-6;
  if (cfg_.surface.slip > 0) {
    slipA_ = std::exp(-dt * kSlipSteps / cfg_.surface.slipTimeS);
    slipB_ = cfg_.surface.slip * std::sqrt(1 - slipA_ * slipA_);
    slip_[0] = cfg_.surface.slip * norm_(rng_);
    slip_[1] = cfg_.surface.slip * norm_(rng_);
  }
}

void World::addWall(Vec2 a, Vec2 b) {
  walls_.push_back(Segment{a, b});
  clearanceCm_ = -1;
}

void World::addArena(double x0, double y0, double x1, double y1) {
  addWall({x0, y0}, {x1, y0});
  addWall({x1, y0}, {x1, y1});
  addWall({x1, y1}, {x0, y1});
  addWall({x0, y1}, {x0, y0});
}

void World::record(TruthRecorder* r, uint32_t periodUs) {
  rec_ = r;
  recPeriodUs_ = periodUs ? periodUs : 1;
  nextRecUs_ = physUs_ + recPeriodUs_;
  if (rec_) rec_->add(TruthSample{physUs_ * 1e-6, pose_.xCm, pose_.yCm, pose_.headingRad, ground_[0], ground_[1]});
}

RayHit World::irBeam() const {
  const double c = std::cos(pose_.headingRad), s = std::sin(pose_.headingRad);
  const Vec2 o{pose_.xCm + c * cfg_.ir.mountXCm - s * cfg_.ir.mountYCm,
               pose_.yCm + s * cfg_.ir.mountXCm + c * cfg_.ir.mountYCm};
  return castRay(o, pose_.headingRad + degToRad(cfg_.ir.mountAngleDeg), walls_, cfg_.ir.maxRangeCm);
}

double World::irIdealVolts() const {
  const RayHit h = irBeam();
  return ir_.beamVolts(h.distanceCm, h.incidenceRad, h.hit);
}

bool World::bodyHitsWall(double x, double y) const {
  const double r = cfg_.bodyRadiusCm;
  for (const Segment& w : walls_)
    if (distanceToSegment({x, y}, w) < r) return true;
  return false;
}

void World::stepPhysics(double dt) {
  // The step covers [physUs_, physUs_ + step): frames starting in it act over it.
  servo_[0].advance(physUs_, dt);
  servo_[1].advance(physUs_, dt);
  physUs_ += stepUs_;
  const SurfaceParams& sf = cfg_.surface;
  double g[2] = {servo_[0].wheelRadS() * cfg_.leftWheelRadiusCm * sf.speedFactor,
                 servo_[1].wheelRadS() * cfg_.rightWheelRadiusCm * sf.speedFactor};
  if (sf.slip > 0) {
    if (--slipCountdown_ <= 0) {
      slipCountdown_ = kSlipSteps;
      for (int i = 0; i < 2; ++i) slip_[i] = slipA_ * slip_[i] + slipB_ * norm_(rng_);
    }
    g[0] *= 1 + slip_[0];
    g[1] *= 1 + slip_[1];
  }
  double v = 0.5 * (g[0] + g[1]);
  double w = (g[1] - g[0]) / cfg_.separationCm;
  v *= v >= 0 ? sf.forwardFactor : sf.backwardFactor;

  if (cfg_.casterFlipDeg > 0) {
    const int dir = v > 0.2 ? 1 : (v < -0.2 ? -1 : lastDir_);
    if (lastDir_ != 0 && dir != lastDir_) {
      flipLeftRad_ = degToRad(cfg_.casterFlipDeg) * (norm_(rng_) >= 0 ? 1 : -1);
      flipRateRadS_ = flipLeftRad_ / 0.1;  // the swivel settles in about 0.1 s
    }
    lastDir_ = dir;
    if (flipLeftRad_ != 0) {
      double d = flipRateRadS_ * dt;
      if (std::fabs(d) >= std::fabs(flipLeftRad_)) d = flipLeftRad_;
      flipLeftRad_ -= d;
      w += d / dt;
    }
  }

  // Exact pose update for constant v and w over the step (an arc).
  const double h = 0.5 * w * dt;
  const double sinc = std::fabs(h) < 1e-6 ? 1 - h * h / 6 : std::sin(h) / h;
  const double mid = pose_.headingRad + h;
  const double nx = pose_.xCm + v * dt * sinc * std::cos(mid);
  const double ny = pose_.yCm + v * dt * sinc * std::sin(mid);
  touching_ = false;
  const double stepCm = std::fabs(v * dt * sinc);
  if (clearanceCm_ >= 0) clearanceCm_ -= stepCm;
  if (!walls_.empty() && cfg_.bodyRadiusCm > 0 && clearanceCm_ < 0) {
    // Distance from the body to the nearest wall; no test is needed until the robot has travelled it.
    double dMin = 1e30;
    for (const Segment& s : walls_) dMin = std::min(dMin, distanceToSegment({nx, ny}, s));
    clearanceCm_ = dMin - cfg_.bodyRadiusCm - 2 * stepCm;
  }
  if (clearanceCm_ < 0 && !walls_.empty() && cfg_.bodyRadiusCm > 0 && bodyHitsWall(nx, ny)) {
    // Blocked unless the move takes the body out of the wall it overlaps.
    double dOld = 1e30, dNew = 1e30;
    for (const Segment& s : walls_) {
      dOld = std::min(dOld, distanceToSegment({pose_.xCm, pose_.yCm}, s));
      dNew = std::min(dNew, distanceToSegment({nx, ny}, s));
    }
    touching_ = true;
    if (dNew < dOld) {
      ++blocked_;
      v = 0;
    }
  }
  if (v != 0) {
    path_ += std::fabs(v) * dt;
    pose_.xCm = nx;
    pose_.yCm = ny;
  }
  pose_.headingRad += w * dt;
  v_ = v;
  omega_ = w;
  ground_[0] = g[0];
  ground_[1] = g[1];

  if (ir_.due(physUs_)) {
    const RayHit hit = irBeam();
    ir_.measure(physUs_, hit.distanceCm, hit.incidenceRad, hit.hit);
  }
  if (imuOn_) {
    imu_->setTrueRatesDps(0, 0, radToDeg(w));
    imu_->advanceUs(stepUs_);
  }
  if (rec_ && physUs_ >= nextRecUs_) {
    rec_->add(TruthSample{physUs_ * 1e-6, pose_.xCm, pose_.yCm, pose_.headingRad, g[0], g[1]});
    nextRecUs_ += recPeriodUs_;
  }
}

void World::step() {
  stepPhysics(stepUs_ * 1e-6);
  if (nowUs_ < physUs_) nowUs_ = physUs_;
}

void World::advanceTo(uint64_t simUs) {
  const double dt = stepUs_ * 1e-6;
  while (physUs_ + stepUs_ <= simUs) stepPhysics(dt);
  if (simUs > nowUs_) nowUs_ = simUs;
}

}  // namespace sim
