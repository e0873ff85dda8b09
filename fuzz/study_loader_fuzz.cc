// libFuzzer harness of the study loader: the input is the text of a study
// file in config/studies/ (of a private copy, so its ../scenarios/ base
// scenario resolves). LoadStudy returns or throws InputError.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "furrow/io/study_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const auto path = furrow::fuzz::ConfigCopy() / "studies" / "fuzz_input.yaml";
  furrow::fuzz::WriteInput(path, data, size);
  furrow::fuzz::ExpectOnlyInputErrors("LoadStudy", [&] {
    (void)furrow::LoadStudy(path.string());
  });
  return 0;
}
