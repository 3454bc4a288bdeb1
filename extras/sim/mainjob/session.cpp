#include "session.h"

#include <math.h>

#include "arduino_sim.h"

void setup();
void loop();

namespace mainjob {

namespace {
const uint64_t kSampleUs = 20000;  // true path sampled at 50 Hz
}

Session::Session(const sim::RobotConfig& cfg, uint32_t seed) : world_(cfg, seed), board_(world_) {}

bool Session::run(double maxS) {
  arduino_sim::RunOptions o;
  o.seconds = maxS;
  o.afterLoop = [this]() { afterLoop(); };
  o.stopWhen = [this]() { return steps_.empty(); };
  const arduino_sim::RunResult r = arduino_sim::run(board_, setup, loop, o);
  if (!steps_.empty()) {
    why_ = r.halted ? "sketch halted: " + r.reason : "time limit in a step (" + r.reason + ")";
    return false;
  }
  return true;
}

void Session::afterLoop() {
  const uint64_t now = world_.nowUs();
  if (recording_ && now >= nextSampleUs_) {
    const sim::Pose& p = world_.pose();
    recording_->push_back({nowS(), p.xCm, p.yCm, p.headingRad * 180.0 / M_PI});
    nextSampleUs_ = now + kSampleUs;
  }
  while (!steps_.empty()) {
    if (!stepStarted_) {
      stepStarted_ = true;
      stepStartS_ = nowS();
    }
    if (!steps_.front()(*this)) return;
    steps_.pop_front();
    stepStarted_ = false;
  }
}

Session::Step Session::waitFor(const std::string& text, double timeoutS) {
  return waitForAny({text}, nullptr, timeoutS);
}

Session::Step Session::waitForAny(const std::vector<std::string>& texts, int* which, double timeoutS) {
  return [texts, which, timeoutS](Session& s) {
    const std::string& out = s.board_.serialOutput();
    size_t best = std::string::npos;
    int bestI = -1;
    for (size_t i = 0; i < texts.size(); ++i) {
      const size_t at = out.find(texts[i], s.seen_);
      if (at != std::string::npos && at < best) best = at, bestI = int(i);
    }
    if (bestI < 0) {
      if (s.nowS() - s.stepStartS_ > timeoutS) {
        s.why_ = "no '" + texts[0] + "' within " + std::to_string(int(timeoutS)) + " s";
        arduino_sim::requestStop(s.why_);
      }
      return false;
    }
    const size_t eol = out.find('\n', best);
    if (eol == std::string::npos) return false;  // wait for the whole line
    const size_t bol = out.rfind('\n', best);
    s.lastLine_ = out.substr(bol == std::string::npos ? 0 : bol + 1, eol - (bol == std::string::npos ? 0 : bol + 1));
    s.seen_ = eol + 1;
    if (which) *which = bestI;
    return true;
  };
}

Session::Step Session::send(const std::string& line) {
  return [line](Session& s) {
    s.board_.addSerialInput(line + "\n");
    return true;
  };
}

Session::Step Session::act(std::function<void(Session&)> f) {
  return [f](Session& s) {
    f(s);
    return true;
  };
}

Session::Step Session::pause(double seconds) {
  return [seconds](Session& s) { return s.nowS() - s.stepStartS_ >= seconds; };
}

void Session::placeAt(double xCm, double yCm) {
  sim::Pose p = world_.pose();
  p.xCm = xCm;
  p.yCm = yCm;
  world_.setPose(p);
}

void Session::wallAhead(double cm) {
  const sim::Pose p = world_.pose();
  const sim::RobotConfig& cfg = world_.robot();
  const double c = cos(p.headingRad), s = sin(p.headingRad);
  const double sx = p.xCm + c * cfg.ir.mountXCm - s * cfg.ir.mountYCm;
  const double sy = p.yCm + s * cfg.ir.mountXCm + c * cfg.ir.mountYCm;
  const double wx = sx + c * cm, wy = sy + s * cm;
  world_.addWall({wx - s * 200, wy + c * 200}, {wx + s * 200, wy - c * 200});
}

void Session::startRecording(const std::string& name) {
  recording_ = &paths_[name];
  recording_->clear();
  nextSampleUs_ = 0;
}

const Path& Session::path(const std::string& name) const {
  static const Path empty;
  auto it = paths_.find(name);
  return it == paths_.end() ? empty : it->second;
}

}  // namespace mainjob
