// libFuzzer harness of the URDF readers: the input is a vehicle's URDF
// file, read by the simulator's reader (LoadUrdfVehicle, urdfdom) and by
// the controller's own (ReadUrdfVehicle, no urdfdom). Each returns or
// throws InputError.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "furrow/config/urdf_description.h"
#include "furrow/io/urdf_vehicle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const auto path = furrow::fuzz::ConfigCopy() / "vehicles" / "fuzz_input.urdf";
  furrow::fuzz::WriteInput(path, data, size);
  furrow::fuzz::ExpectOnlyInputErrors("LoadUrdfVehicle", [&] {
    (void)furrow::LoadUrdfVehicle(path.string());
  });
  furrow::fuzz::ExpectOnlyInputErrors("ReadUrdfVehicle", [&] {
    (void)furrow::ReadUrdfVehicle(path.string());
  });
  return 0;
}
