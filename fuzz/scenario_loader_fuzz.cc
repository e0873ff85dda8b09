// libFuzzer harness of the scenario readers: the input is the text of a
// scenario file in config/scenarios/ (of a private copy, so ../vehicles/
// and data/ references resolve), read by the simulator's loader
// (LoadScenario) and by the controller process's (LoadMissionConfig).
// Either returns or throws InputError.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "furrow/config/mission_loader.h"
#include "furrow/io/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const auto path = furrow::fuzz::ConfigCopy() / "scenarios" / "fuzz_input.yaml";
  furrow::fuzz::WriteInput(path, data, size);
  furrow::fuzz::ExpectOnlyInputErrors("LoadScenario", [&] {
    (void)furrow::LoadScenario(path.string());
  });
  furrow::fuzz::ExpectOnlyInputErrors("LoadMissionConfig", [&] {
    (void)furrow::LoadMissionConfig(path.string());
  });
  return 0;
}
