// libFuzzer harness of the GeoJSON field reader: the input is the file a
// coverage route's `field` names (a Polygon, a Feature or a
// FeatureCollection, WGS84 or a named CRS), read with the default options.
// It returns the field in a local ENU frame or throws InputError.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "furrow/config/geojson_field.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const auto path = furrow::fuzz::ConfigCopy() / "fields" / "fuzz_input.geojson";
  furrow::fuzz::WriteInput(path, data, size);
  furrow::fuzz::ExpectOnlyInputErrors("ReadGeoJsonField", [&] {
    (void)furrow::ReadGeoJsonField(path.string(), {});
  });
  return 0;
}
