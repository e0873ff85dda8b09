#pragma once
/// @file
/// Vehicle geometry and mass from a URDF file, parsed with urdfdom (the
/// simulator's reader). The model is converted to a UrdfTree and described
/// by DescribeUrdfVehicle (furrow/config/urdf_description.h, which also
/// states the conventions), the same math the deployed controller's
/// ReadUrdfVehicle uses, so both give identical numbers.

#include <string>

#include "furrow/config/urdf_description.h"

namespace furrow {

/// Loads a URDF file. Throws InputError naming the file (and the joint or
/// link at fault) if it cannot be read or parsed or lacks what is needed.
/// A file parsed before is not parsed again while its size and
/// modification time are unchanged (a study runs one vehicle thousands of
/// times); thread-safe.
UrdfVehicle LoadUrdfVehicle(const std::string& path);

}  // namespace furrow
