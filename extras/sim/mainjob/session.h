// A scripted session with a sketch running on the virtual robot: the world, the board, a list of
// steps (wait for a line, send a command, move the robot, record its true path...) worked off
// between the sketch's loop() calls, like an operator at the Serial Monitor with a tape measure.
// Host-only (C++17).
#ifndef ENCODERLESS_SIM_MAINJOB_SESSION_H
#define ENCODERLESS_SIM_MAINJOB_SESSION_H

#include <stdint.h>

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "robot_board.h"
#include "robot_config.h"
#include "world.h"

namespace mainjob {

/// One ground-truth sample: time (s), position (cm), heading (deg, continuous).
struct PathPoint {
  double t, x, y, headingDeg;
};
using Path = std::vector<PathPoint>;

class Session {
 public:
  /// A step returns true once it is done; it is called again after every loop() until then.
  using Step = std::function<bool(Session&)>;

  Session(const sim::RobotConfig& cfg, uint32_t seed);

  sim::World& world() { return world_; }
  sim::RobotBoard& board() { return board_; }
  double nowS() const { return double(world_.nowUs()) * 1e-6; }

  void add(Step s) { steps_.push_back(std::move(s)); }
  /// Runs the linked sketch until every step is done, the sketch stops or maxS simulated seconds.
  /// Returns false on a time-out (then why() says where it was).
  bool run(double maxS);
  const std::string& why() const { return why_; }

  // --- building blocks ---
  /// Wait until the sketch prints `text` (after what earlier waits consumed); the line that holds
  /// it is kept in lastLine().
  Step waitFor(const std::string& text, double timeoutS = 600);
  /// Wait for the first of several texts; `which` gets its index.
  Step waitForAny(const std::vector<std::string>& texts, int* which, double timeoutS = 600);
  /// Type a line into the sketch's Serial.
  Step send(const std::string& line);
  /// Do something to the world or the session at once.
  Step act(std::function<void(Session&)> f);
  /// Let simulated time pass.
  Step pause(double seconds);

  /// Teleport the robot (its gyro does not see it) to (x, y), keeping its heading.
  void placeAt(double xCm, double yCm);
  /// A wall straight ahead of the IR sensor at `cm` (the other walls stay).
  void wallAhead(double cm);

  /// Start recording the true path into the named path; stop with stopRecording().
  void startRecording(const std::string& name);
  void stopRecording() { recording_ = nullptr; }
  const Path& path(const std::string& name) const;
  const std::map<std::string, Path>& paths() const { return paths_; }

  const std::string& lastLine() const { return lastLine_; }
  /// Everything the sketch printed.
  const std::string& output() const { return board_.serialOutput(); }

 private:
  void afterLoop();
  sim::World world_;
  sim::RobotBoard board_;
  std::deque<Step> steps_;
  std::map<std::string, Path> paths_;
  Path* recording_ = nullptr;
  uint64_t nextSampleUs_ = 0;
  size_t seen_ = 0;
  std::string lastLine_, why_;
  bool stepStarted_ = false;
  double stepStartS_ = 0;
  friend struct Access;
};

}  // namespace mainjob

#endif  // ENCODERLESS_SIM_MAINJOB_SESSION_H
