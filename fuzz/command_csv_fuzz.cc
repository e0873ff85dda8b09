// libFuzzer harness of the command CSV reader: the input is the text of a
// scenario's `commands:` file. It is split into records (ParseCsvRecords,
// which never throws), read as a table with the command columns
// (LoadCsvTable), and read by the scenario loader through a scenario that
// names it (the playback reader: the columns a vehicle accepts, times,
// zero-order hold). Each returns or throws InputError.

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "furrow/io/csv_table.h"
#include "furrow/io/scenario_loader.h"

namespace {

// lego_open_loop.yaml with its commands file replaced by the input.
const std::filesystem::path& Scenario() {
  static const std::filesystem::path path = [] {
    const auto dir = furrow::fuzz::ConfigCopy() / "scenarios";
    std::ifstream in(dir / "lego_open_loop.yaml");
    std::string text((std::istreambuf_iterator<char>(in)),
                     std::istreambuf_iterator<char>());
    const std::string from = "data/lego_commands.csv";
    const auto at = text.find(from);
    if (at == std::string::npos) {
      std::fprintf(stderr, "furrow fuzz: lego_open_loop.yaml names no %s\n",
                   from.c_str());
      std::abort();
    }
    text.replace(at, from.size(), "data/fuzz_input.csv");
    const auto p = dir / "fuzz_commands_scenario.yaml";
    std::ofstream(p) << text;
    return p;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  (void)furrow::ParseCsvRecords(
      std::string_view(reinterpret_cast<const char*>(data), size));
  const auto scenario = Scenario();
  const auto csv = scenario.parent_path() / "data" / "fuzz_input.csv";
  furrow::fuzz::WriteInput(csv, data, size);
  furrow::fuzz::ExpectOnlyInputErrors("LoadCsvTable", [&] {
    (void)furrow::LoadCsvTable(
        csv.string(), {},
        {"speed", "steer", "left_speed", "right_speed", "dispense_rate"});
  });
  furrow::fuzz::ExpectOnlyInputErrors("LoadScenario (commands)", [&] {
    (void)furrow::LoadScenario(scenario.string());
  });
  return 0;
}
