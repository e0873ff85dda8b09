#pragma once
/// @file
/// Closed-form inverse kinematics of the two-joint feeding arms
/// (furrow/core/arm_chain.h): the joint positions that put the outlet at a
/// lateral position y and a height z in the body frame. The outlet's x (along
/// the vehicle) is the arm's, given by the forward kinematics: the vehicle's
/// own position along the row places the outlet along it.
///
/// Two kinds of chain have a closed form:
///   - prismatic-prismatic: the outlet moves as p(q) = p(0) + d1 q1 + d2 q2,
///     with d1, d2 the joint axes in the body frame; (y, z) of the target
///     give two linear equations in q1, q2 (solvable when the axes' (y, z)
///     parts are independent);
///   - revolute-revolute with both axes along the body's x: a planar
///     two-link arm in the y-z plane, shoulder at joint 1, links
///     l1 = |joint 2 - joint 1| and l2 = |outlet - joint 2| (their y-z
///     parts). With d the target relative to the shoulder,
///       cos(gamma) = (|d|^2 - l1^2 - l2^2) / (2 l1 l2),
///     gamma the angle from link 1 to link 2; the two signs of gamma are
///     the two elbows, told apart by where joint 2 ends up: above (kUp) or
///     below (kDown) the other solution's joint 2. |d| must lie in
///     [|l1 - l2|, l1 + l2].
/// Every solution is checked against the joint limits (a revolute position
/// is also tried 2 pi either way); one outside them is reported, never
/// clamped.

#include <string>

#include <Eigen/Core>

#include "furrow/core/arm_chain.h"

namespace furrow {

/// Which of the two revolute-revolute solutions to take.
enum class ArmElbow {
  kUp,    ///< Joint 2 at the higher of the two possible places.
  kDown,  ///< Joint 2 at the lower one.
};

/// An inverse-kinematics answer.
struct ArmIkSolution {
  bool reachable = false;   ///< True when q puts the outlet at the target.
  ArmPositions q = ArmPositions::Zero();  ///< The joint positions.
  Eigen::Vector3d outlet = Eigen::Vector3d::Zero();  ///< FK of q (body frame).
  /// Why the target cannot be reached (empty when reachable): the reach
  /// needed and the reach available, or the joint and its limits.
  std::string problem;
  double reach_needed_m = 0.0;  ///< Revolute: |target - shoulder| (y-z).
  double reach_min_m = 0.0;     ///< Revolute: |l1 - l2|.
  double reach_max_m = 0.0;     ///< Revolute: l1 + l2.
};

/// "" when `chain` is one of the two kinds with a closed form, else what it
/// is not (mixed joint types, axes that do not span y-z, revolute axes not
/// along the body's x, a link of zero length in y-z).
std::string ArmIkSupport(const ArmChain& chain);

/// The joint positions that put the outlet at (y, z) = `target_yz` in the
/// body frame, with the given elbow (ignored by prismatic chains). Throws
/// ArgumentError when ArmIkSupport(chain) is not "".
ArmIkSolution SolveArmIk(const ArmChain& chain, const Eigen::Vector2d& target_yz,
                         ArmElbow elbow = ArmElbow::kUp);

}  // namespace furrow
