// libFuzzer harness of the event-log reader: the input is an LCM event log
// (as written by `furrow run --lcm-log`). LcmLogReader reads it to the end
// or to the damage, the catalog describes every record, and ReplayLog
// feeds it through an in-process bridge into a controller node configured
// by lego_tractor.yaml, as `furrow replay` does. None of it may throw for
// any bytes (the reader stops at damage; undecodable records are counted).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "fuzz_support.h"
#include "furrow/config/mission_loader.h"
#include "furrow/deploy/replay.h"
#include "furrow/lcm/event_log.h"
#include "furrow/lcm/message_catalog.h"

namespace {

const furrow::MissionConfig& Mission() {
  static const furrow::LoadedMission loaded = furrow::LoadMissionConfig(
      (furrow::fuzz::ConfigCopy() / "scenarios" / "lego_tractor.yaml").string());
  return loaded.mission;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const furrow::MissionConfig& mission = Mission();
  const auto path = furrow::fuzz::ConfigCopy() / "fuzz_input.lcmlog";
  furrow::fuzz::WriteInput(path, data, size);
  try {
    furrow::LcmLogReader reader(path.string());
    furrow::LogRecord record;
    while (reader.Next(&record)) {
      (void)furrow::DescribeMessage(record.data.data(),
                                    static_cast<int>(record.data.size()));
    }
    const furrow::ReplayReport report = furrow::ReplayLog(path.string(), mission);
    (void)report.BriefReport();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow fuzz: reading the log threw: %s\n", e.what());
    std::abort();
  }
  return 0;
}
