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
/// The text is also read by ParseUrdfXml, whose strict numbers catch what
/// urdfdom would misread (a decimal comma, a word, NaN): such a value is an
/// error at its line, as is any error urdfdom logs, even if it goes on.
/// The tree's links and joints carry their lines from that reading, for
/// DescribeUrdfVehicle's range checks.
/// A file parsed before is not parsed again while its size and
/// modification time are unchanged (a study runs one vehicle thousands of
/// times); thread-safe.
UrdfVehicle LoadUrdfVehicle(const std::string& path);

}  // namespace furrow
