// The original open-loop controller's wall-bounce (extras/sim/sketches/OpenLoopWallBounce) in the
// 4 m x 4 m arena, for the comparison figure: writes DIR/wallbounce_openloop.csv.
#include <stdio.h>

#include "jobs.h"
#include "session.h"

namespace mainjob {

int openLoopJob(const JobOptions& o) {
  const sim::RobotConfig cfg = sim::loadRobotFile(o.robotFile);
  Session s(cfg, o.seed);
  s.board().setEchoSerial(o.echo);
  s.world().addArena(-200, -200, 200, 200);
  s.placeAt(0, 0);
  s.add(s.act([](Session& ss) { ss.startRecording("wallbounce"); }));
  s.add(s.pause(o.wallBounceS));
  s.add(s.act([](Session& ss) { ss.stopRecording(); }));
  s.run(o.wallBounceS + 5);
  const Path& p = s.path("wallbounce");
  FILE* f = fopen((o.outDir + "/wallbounce_openloop.csv").c_str(), "w");
  if (!f) return 1;
  fprintf(f, "t_s,x_cm,y_cm,heading_deg\n");
  for (const PathPoint& q : p) fprintf(f, "%.3f,%.3f,%.3f,%.3f\n", q.t, q.x, q.y, q.headingDeg);
  fclose(f);
  fprintf(stderr, "[open loop] %zu samples, %.0f s\n", p.size(), p.empty() ? 0.0 : p.back().t - p.front().t);
  return 0;
}

}  // namespace mainjob
