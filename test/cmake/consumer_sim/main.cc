// Links furrow::sim, furrow::io and furrow::sil from an installed Furrow:
// runs the scenario given as argv[1] for two seconds in process, with the
// software-in-the-loop contract stream logged to an LCM log beside it, and
// checks that the run ends well and the log holds its messages.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "furrow/deploy/software_in_the_loop.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/lcm/event_log.h"
#include "furrow/sim/scenario_runner.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: sim_consumer SCENARIO LOG\n");
    return 2;
  }
  furrow::Scenario sc = furrow::LoadScenario(argv[1]).scenario;
  sc.sim.duration_ns = furrow::FromSeconds(2.0);
  long events = 0;
  furrow::ScenarioResult r;
  {
    furrow::LcmLogWriter log(argv[2]);
    std::unique_ptr<furrow::MissionTask> mission = furrow::MakeInProcessMission(sc);
    std::vector<furrow::ExtraObserver> extra;
    extra.push_back({"contract_stream", sc.mission.control_period_ns,
                     std::make_unique<furrow::ContractStreamObserver>(nullptr, &log,
                                                                      mission.get())});
    r = furrow::RunScenario(sc, std::move(extra), mission.get());
    log.Close();
    events = static_cast<long>(log.events_written());
  }
  const bool ok = r.run.ok() && !r.trace.empty() && events > 0;
  std::printf("%zu trace rows, %.3f m driven, %ld logged messages: %s\n", r.trace.size(),
              r.distance_m, events, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
