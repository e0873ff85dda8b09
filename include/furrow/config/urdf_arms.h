#pragma once
/// @file
/// Feeding arms from a vehicle's URDF (furrow/core/arm_chain.h).
///
/// An arm ends at an outlet link: a link whose name starts with "outlet"
/// (for example `outlet`, or `outlet_left` and `outlet_right` on a
/// double-sided feeder). Its arm is the path of joints from the root link
/// (the body) down to it, which must hold exactly two prismatic or two
/// revolute joints (any number of fixed joints are folded into the
/// origins):
///   - every movable joint has a <limit> with lower < upper, velocity > 0
///     and effort > 0 (position, speed and force or torque);
///   - every link below joint 1 on the path has at least one <collision>,
///     each a box or a cylinder (the shapes the collision checker knows);
///   - the chain has a closed-form inverse kinematics (ArmIkSupport).
/// Acceleration limits are not part of URDF: they come with the vehicle's
/// other settings, and max_acceleration is left 0 here.

#include <string>
#include <vector>

#include "furrow/config/urdf_description.h"
#include "furrow/core/arm_chain.h"

namespace furrow {

/// The arms of `tree`, one per outlet link, in outlet-name order (none if
/// it has no outlet link). Throws InputError at `file` and the line of the
/// joint or link at fault (the outlet link's when the chain is wrong),
/// naming it and what is expected.
std::vector<ArmChain> DescribeUrdfArms(const UrdfTree& tree, const std::string& file);

/// The collision shapes (boxes and cylinders; other geometries are left
/// out) of the vehicle's body: every link reached from the root without
/// passing a prismatic joint or a revolute joint with an outlet link below
/// it (an arm), every joint at position 0, in the root frame (arm_link 0).
/// The wheels and the steered wheels are body.
std::vector<ArmLinkShape> DescribeUrdfBodyShapes(const UrdfTree& tree);

}  // namespace furrow
