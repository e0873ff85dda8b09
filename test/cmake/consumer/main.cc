// Links furrow::control from an installed Furrow and runs one control step.
#include <cmath>
#include <cstdio>

#include "furrow/control/heading_error_tracker.h"

int main() {
  furrow::HeadingErrorTrackerParams p;
  furrow::HeadingErrorTracker tracker(
      p, {furrow::Vec2(0, 0), furrow::Vec2(5, 0), furrow::Vec2(5, 5)});
  furrow::Monitored m;
  m.pose.valid = true;
  m.pose.x_m = 1.0;
  m.pose.y_m = -0.2;
  furrow::Controlled c;
  tracker.Step(m, &c);
  // Target (5, 0) from (1, -0.2) heading 0: steer left, positive.
  const bool ok = c.steer_cmd_rad > 0.0 && c.speed_cmd_mps == p.cruise_speed_mps;
  std::printf("steer %.6f rad, speed %.3f m/s: %s\n", c.steer_cmd_rad,
              c.speed_cmd_mps, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
