// Links furrow::deploy from an installed Furrow: a lockstep ControllerNode
// on an in-process LCM (memq://) answers one control tick.
#include <cstdio>
#include <vector>

#include "furrow/deploy/controller_node.h"

int main() {
  furrow::LcmBridge bridge("memq://");
  furrow::MissionConfig mission;
  mission.kind = furrow::ControllerKind::kHeadingError;
  mission.waypoints = {furrow::Vec2(0, 0), furrow::Vec2(5, 0),
                       furrow::Vec2(5, 5)};
  furrow::ControllerNodeOptions options;
  options.lockstep = true;
  options.watchdog_max_age_s = 0.0;
  furrow::ControllerNode node(&bridge, nullptr, mission, options);
  std::vector<furrow_lcm::command_t> commands;
  bridge.Subscribe<furrow_lcm::command_t>(
      "FURROW_COMMAND",
      [&](const furrow_lcm::command_t& c) { commands.push_back(c); });

  furrow::PoseMeasurement pose;
  pose.valid = true;
  pose.x_m = 1.0;
  pose.y_m = -0.2;
  bridge.Publish("FURROW_POSE", furrow::ToMessage(pose, 0));
  bridge.Publish("FURROW_TICK", furrow::MakeControlTick(0, 0));
  bridge.HandlePending();
  // Target (5, 0) from (1, -0.2) heading 0: steer left, at the cruise speed.
  const bool ok = commands.size() == 1 && commands[0].tick == 0 &&
                  commands[0].steer_cmd_rad > 0.0 &&
                  commands[0].speed_cmd_mps ==
                      mission.tracker.cruise_speed_mps;
  std::printf("%zu command(s); steer %.6f rad, speed %.3f m/s: %s\n",
              commands.size(), commands.empty() ? 0.0 : commands[0].steer_cmd_rad,
              commands.empty() ? 0.0 : commands[0].speed_cmd_mps,
              ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
