#pragma once
/// @file
/// A feeding arm: a chain of two joints from the vehicle body to the
/// fodder outlet, as a URDF describes it, and its forward kinematics.
///
///   body --joint 1--> link 1 --joint 2--> link 2 --(fixed)--> outlet
///
/// Each joint's frame is its `origin` in the parent's frame (the body for
/// joint 1, link 1 for joint 2) at zero position; the joint then moves the
/// child along (prismatic) or about (revolute) its unit `axis`, given in
/// the joint frame. The child link's frame is the joint frame after that
/// motion:
///   T_child = T_parent * origin * Motion(axis, q),
///   Motion = translation(axis * q)      (prismatic, q in m)
///          = rotation(q, axis)           (revolute, q in rad).
/// Frames follow ISO 8855 on the body: x forward, y left, z up, origin at
/// the body frame of the vehicle's URDF (the root link).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace furrow {

/// The kind of an arm joint.
enum class ArmJointType {
  kPrismatic,  ///< Slides along its axis; position in m.
  kRevolute,   ///< Turns about its axis; position in rad.
};

/// One joint of an arm, with its limits (position, speed, acceleration,
/// effort) in the joint's unit (m or rad).
struct ArmJoint {
  std::string name;                                    ///< URDF joint name.
  ArmJointType type = ArmJointType::kPrismatic;        ///< Kind.
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< In the parent.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();     ///< Unit, joint frame.
  double lower = 0.0;             ///< Lowest position.
  double upper = 0.0;             ///< Highest position.
  double max_velocity = 0.0;      ///< Speed limit (> 0), per second.
  double max_acceleration = 0.0;  ///< Acceleration limit (> 0), per s^2.
  double effort = 0.0;            ///< Force (N) or torque (N m) limit.

  /// The child's frame relative to the parent's at position q.
  Eigen::Isometry3d Transform(double q) const {
    Eigen::Isometry3d t = origin;
    if (type == ArmJointType::kPrismatic) {
      t.translate(axis * q);
    } else {
      t.rotate(Eigen::AngleAxisd(q, axis));
    }
    return t;
  }
  /// True when lower <= q <= upper.
  bool Within(double q) const { return q >= lower && q <= upper; }
  /// Exact equality of every member.
  friend bool operator==(const ArmJoint& a, const ArmJoint& b) {
    return a.name == b.name && a.type == b.type && a.origin.matrix() == b.origin.matrix() &&
           a.axis == b.axis && a.lower == b.lower && a.upper == b.upper &&
           a.max_velocity == b.max_velocity && a.max_acceleration == b.max_acceleration &&
           a.effort == b.effort;
  }
};

/// Joint positions of a two-joint arm (joint 1, joint 2).
using ArmPositions = Eigen::Vector2d;

/// A collision shape carried by an arm link: a box (edges along its frame's
/// x, y, z) or a cylinder (radius, radius, length along its frame's z),
/// centred on `pose`, given in the frame of arm link 1 or 2.
struct ArmLinkShape {
  std::string link;      ///< The URDF link it was read from.
  int arm_link = 1;      ///< 1: moves with joint 1's child; 2: with joint 2's.
  bool box = true;       ///< Box, else cylinder.
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  ///< See above.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< In the arm link.
  /// Exact equality of every member.
  friend bool operator==(const ArmLinkShape& a, const ArmLinkShape& b) {
    return a.link == b.link && a.arm_link == b.arm_link && a.box == b.box &&
           a.size == b.size && a.pose.matrix() == b.pose.matrix();
  }
};

/// A two-joint arm and the outlet's frame on its last link.
struct ArmChain {
  std::string name;              ///< Outlet link name (or the arm's name).
  std::array<ArmJoint, 2> joints;  ///< Joint 1 (on the body), joint 2.
  Eigen::Isometry3d outlet = Eigen::Isometry3d::Identity();  ///< In link 2.
  std::vector<ArmLinkShape> shapes;  ///< Collision shapes of links 1 and 2.

  /// The frame of link k (1 or 2) in the body frame at positions q.
  Eigen::Isometry3d LinkPose(int k, const ArmPositions& q) const {
    Eigen::Isometry3d t = joints[0].Transform(q[0]);
    if (k >= 2) t = t * joints[1].Transform(q[1]);
    return t;
  }
  /// The outlet's frame in the body frame at positions q.
  Eigen::Isometry3d OutletPose(const ArmPositions& q) const {
    return LinkPose(2, q) * outlet;
  }
  /// The outlet's position in the body frame at positions q (forward
  /// kinematics).
  Eigen::Vector3d Outlet(const ArmPositions& q) const {
    return OutletPose(q).translation();
  }
  /// The pose of shape `i` in the body frame at positions q.
  Eigen::Isometry3d ShapePose(std::size_t i, const ArmPositions& q) const {
    return LinkPose(shapes[i].arm_link, q) * shapes[i].pose;
  }
  /// True when both positions are within their joints' limits.
  bool Within(const ArmPositions& q) const {
    return joints[0].Within(q[0]) && joints[1].Within(q[1]);
  }
  /// Exact equality of every member.
  friend bool operator==(const ArmChain& a, const ArmChain& b) {
    return a.name == b.name && a.joints == b.joints &&
           a.outlet.matrix() == b.outlet.matrix() && a.shapes == b.shapes;
  }
};

/// Where a vehicle carries its arms: the URDF root frame's origin in the
/// plant's reference frame (x forward of the reference point, z above the
/// ground), the root frame's axes parallel to the body's.
struct ArmMount {
  double x_m = 0.0;  ///< Root origin ahead of the reference point.
  double z_m = 0.0;  ///< Root origin above the ground.
  friend bool operator==(const ArmMount&, const ArmMount&) = default;
};

}  // namespace furrow
