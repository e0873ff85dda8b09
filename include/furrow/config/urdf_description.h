#pragma once
/// @file
/// Vehicle geometry and mass from a URDF, without urdfdom: the plain-data
/// kinematic tree (UrdfTree), our own reader for the URDF subset of XML
/// (ParseUrdfXml) and the math that turns a tree into the facts Furrow uses
/// (DescribeUrdfVehicle). The simulator (LoadUrdfVehicle, furrow::io) parses
/// with urdfdom, converts its model to a UrdfTree and calls the same
/// DescribeUrdfVehicle, so the deployed controller (ReadUrdfVehicle) and the
/// simulator get bit-identical numbers from the same file.
///
/// Conventions read from the kinematic tree (no joint names are required):
/// - steering joints: revolute joints whose axis is vertical (|z| > 0.9 in
///   the root frame); their limits give the steer angle limit
///   (min(|lower|, |upper|)) and, if > 0, the steer rate limit (velocity);
/// - wheel joints: continuous or revolute joints whose axis is lateral
///   (|y| > 0.9 in the root frame); a wheel below a steering joint is a front
///   wheel, any other a rear wheel;
/// - wheelbase = mean x of the front wheel joints - mean x of the rear ones;
///   track = max - min y of the rear wheel joints;
/// - rear wheel radius = radius of the rear wheel link's collision (else
///   visual) cylinder or sphere;
/// - mass = sum of every link's inertial mass; the CG is the mass-weighted
///   mean of the links' inertial origins; the yaw and roll inertias are
///   about that CG: sum of R I_i R^T + m_i (|d_i|^2 E - d_i d_i^T) (parallel
///   axis), d_i from the CG to link i's inertial origin;
/// - a vehicle without steering joints (differential drive) has all its
///   wheels as "rear" wheels and a wheelbase of 0.

#include <array>
#include <string>
#include <vector>

#include "furrow/core/arm_chain.h"

namespace furrow {

/// One wheel joint found in the URDF.
struct UrdfWheel {
  std::string joint;                       ///< The wheel joint's name.
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  ///< Joint origin, root frame.
  double radius_m = 0.0;                   ///< 0 if the link has no
                                           ///< cylinder or sphere.
  bool steered = false;                    ///< Below a steering joint.
};

/// What Furrow takes from a vehicle's URDF.
struct UrdfVehicle {
  std::string name;                 ///< The robot's name attribute.
  double wheelbase_m = 0.0;         ///< Rear axle to front axle, > 0.
  double track_m = 0.0;             ///< Rear track width (0 for one wheel).
  double rear_wheel_radius_m = 0.0; ///< Unloaded rear wheel radius, > 0.
  double mass_kg = 0.0;             ///< Total mass, > 0.
  double steer_max_rad = 0.0;       ///< From the steering joint limits.
  double steer_rate_max_radps = 0.0;///< 0 if the URDF gives none.
  int num_steer_joints = 0;         ///< Revolute joints with a vertical axis.
  int num_front_wheels = 0;         ///< Wheel joints below a steering joint.
  int num_rear_wheels = 0;          ///< Every other wheel joint.
  double front_track_m = 0.0;        ///< Front track (0 if one wheel).
  double front_wheel_radius_m = 0.0; ///< Front wheel radius (0 if none).
  double rear_axle_x_m = 0.0;        ///< Mean x of the rear wheel joints.
  double cg_x_m = 0.0, cg_y_m = 0.0, cg_z_m = 0.0;  ///< Combined CG.
  double yaw_inertia_kg_m2 = 0.0;    ///< I_zz about the CG.
  double roll_inertia_kg_m2 = 0.0;   ///< I_xx about the CG.
  std::vector<UrdfWheel> wheels;     ///< Every wheel joint, in visit order.
  /// Feeding arms, one per outlet link (furrow/config/urdf_arms.h,
  /// DescribeUrdfArms); none without an outlet link.
  std::vector<ArmChain> arms;
  /// The body's collision shapes in the root frame (DescribeUrdfBodyShapes).
  std::vector<ArmLinkShape> body_shapes;
};

/// The ground's z in the URDF root frame: the mean over the rear (not
/// steered) wheels of their joint z less their radius (0 without any).
inline double UrdfGroundZ(const UrdfVehicle& u) {
  double z = 0.0;
  int n = 0;
  for (const auto& w : u.wheels) {
    if (!w.steered) {
      z += w.z_m - w.radius_m;
      ++n;
    }
  }
  return n > 0 ? z / n : 0.0;
}

/// A URDF <origin>: the pose of a child frame in its parent's frame,
/// p_parent = R(quaternion) p_child + xyz.
struct UrdfPose {
  std::array<double, 3> xyz_m{0.0, 0.0, 0.0};  ///< Translation.
  /// Roll, pitch, yaw (fixed axes x, y, z) as written in the file. From a
  /// urdfdom model (which keeps only the quaternion) they are recovered
  /// from the quaternion and are for information only.
  std::array<double, 3> rpy_rad{0.0, 0.0, 0.0};
  /// The rotation as a unit quaternion (x, y, z, w): the one the math uses.
  /// ParseUrdfXml sets it with UrdfQuaternionFromRpy, as urdfdom does.
  std::array<double, 4> quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
};

/// The unit quaternion (x, y, z, w) of roll, pitch, yaw (rotation about the
/// fixed x, then y, then z axis): with phi, theta, psi the half angles,
/// x = s_phi c_theta c_psi - c_phi s_theta s_psi,
/// y = c_phi s_theta c_psi + s_phi c_theta s_psi,
/// z = c_phi c_theta s_psi - s_phi s_theta c_psi,
/// w = c_phi c_theta c_psi + s_phi s_theta s_psi, then divided by its norm.
/// The same operations in the same order as urdfdom's
/// Rotation::setFromRPY, so both give the identical doubles.
std::array<double, 4> UrdfQuaternionFromRpy(double roll_rad, double pitch_rad,
                                            double yaw_rad);

/// The shape kinds of a URDF <geometry>.
enum class UrdfGeometryType {
  kNone,      ///< No geometry.
  kSphere,    ///< <sphere radius>.
  kBox,       ///< <box size>.
  kCylinder,  ///< <cylinder radius length>, axis along z.
  kMesh,      ///< <mesh filename scale>.
};

/// A URDF <geometry>: one shape; only the fields of its type are set.
struct UrdfGeometry {
  UrdfGeometryType type = UrdfGeometryType::kNone;  ///< Which shape.
  double radius_m = 0.0;  ///< Sphere or cylinder radius.
  double length_m = 0.0;  ///< Cylinder length.
  std::array<double, 3> size_m{0.0, 0.0, 0.0};  ///< Box edge lengths.
  std::string mesh_filename;                    ///< Mesh file (as written).
  std::array<double, 3> mesh_scale{1.0, 1.0, 1.0};  ///< Mesh scale factors.
};

/// A URDF <collision> or <visual>: a shape placed in its link's frame.
struct UrdfShape {
  std::string name;       ///< Its name attribute (may be empty).
  UrdfPose origin;        ///< Shape frame in the link frame.
  UrdfGeometry geometry;  ///< The shape.
};

/// A URDF <inertial>: a link's mass and inertia about its centre of mass.
struct UrdfInertial {
  UrdfPose origin;       ///< Centre of mass and inertia axes, link frame.
  double mass_kg = 0.0;  ///< Mass.
  double ixx_kg_m2 = 0.0, ixy_kg_m2 = 0.0, ixz_kg_m2 = 0.0;  ///< Inertia
  double iyy_kg_m2 = 0.0, iyz_kg_m2 = 0.0, izz_kg_m2 = 0.0;  ///< tensor.
};

/// A URDF <link>.
struct UrdfLink {
  std::string name;               ///< Unique link name.
  bool has_inertial = false;      ///< False: the link weighs nothing.
  UrdfInertial inertial;          ///< Valid if has_inertial.
  std::vector<UrdfShape> collisions;  ///< Every <collision>, file order.
  std::vector<UrdfShape> visuals;     ///< Every <visual>, file order.
  int line = 0;                   ///< Line of <link> in the file, 0 if
                                  ///< unknown.
};

/// The URDF joint types.
enum class UrdfJointType {
  kUnknown,     ///< Not set.
  kRevolute,    ///< Rotation about the axis, with limits.
  kContinuous,  ///< Unlimited rotation about the axis.
  kPrismatic,   ///< Translation along the axis, with limits.
  kFixed,       ///< Rigid.
  kFloating,    ///< Six degrees of freedom.
  kPlanar,      ///< Motion in the plane normal to the axis.
};

/// A URDF <limit>. Angles in rad (revolute) or lengths in m (prismatic).
struct UrdfJointLimit {
  double lower = 0.0;     ///< Lower position limit (0 if not given).
  double upper = 0.0;     ///< Upper position limit (0 if not given).
  double velocity = 0.0;  ///< Speed limit, rad/s or m/s.
  double effort = 0.0;    ///< Effort limit, N m or N.
};

/// A URDF <joint>: the child link's frame in the parent link's frame at
/// zero joint position is `origin`.
struct UrdfJoint {
  std::string name;    ///< Unique joint name.
  UrdfJointType type = UrdfJointType::kUnknown;  ///< Joint type.
  std::string parent;  ///< Parent link name.
  std::string child;   ///< Child link name.
  UrdfPose origin;     ///< Joint frame in the parent link frame.
  /// Joint axis in the joint frame: (1, 0, 0) when <axis> is absent, and
  /// (0, 0, 0) for fixed and floating joints (as urdfdom leaves it).
  std::array<double, 3> axis{1.0, 0.0, 0.0};
  bool has_limit = false;  ///< A <limit> element is present.
  UrdfJointLimit limit;    ///< Valid if has_limit.
  int line = 0;            ///< Line of <joint> in the file, 0 if unknown.
};

/// A URDF robot as plain data: what the simulator's urdfdom model and our
/// own reader both produce. Order of links and joints does not matter to
/// DescribeUrdfVehicle (it visits each link's child joints in joint-name
/// order, as urdfdom does).
struct UrdfTree {
  std::string name;               ///< The robot's name attribute.
  std::vector<UrdfLink> links;    ///< Every link.
  std::vector<UrdfJoint> joints;  ///< Every joint.
};

/// The vehicle facts of a kinematic tree (see the file comment for the
/// conventions). Frames are composed at zero joint positions from the root
/// link (the one link that is no joint's child), depth first, each link's
/// child joints in name order. Throws InputError naming `file` and the
/// line of the link or joint (UrdfLink::line, UrdfJoint::line; none if 0)
/// for a number out of range: a non-finite origin or axis; a link mass
/// that is negative or not finite; an inertia tensor that is not finite,
/// not positive definite (semi-definite for a zero mass) or breaks the
/// triangle inequalities (I_xx + I_yy >= I_zz and cyclic); a sphere or
/// cylinder radius, cylinder length or box edge that is not > 0; joint
/// limits with lower > upper, a velocity < 0 or a non-finite value. Throws
/// InputError naming `file` (no line) if the tree lacks what is needed: no
/// unsteered wheel, steering joints without a wheel below them or without
/// <limit>, a wheelbase <= 0, a rear wheel without a cylinder or sphere, a
/// total mass <= 0, or a steer limit <= 0.
UrdfVehicle DescribeUrdfVehicle(const UrdfTree& tree, const std::string& file);

/// Reads URDF XML text into a UrdfTree, without urdfdom. Understands the
/// XML declaration and processing instructions, comments, elements,
/// attributes in single or double quotes, the entity references &lt; &gt;
/// &amp; &quot; &apos; and &#N; &#xN;, and self-closing tags; text is
/// ignored; DOCTYPE and CDATA are rejected. Of the URDF it reads what
/// urdfdom reads for the tree: the robot name (and version, which must be
/// 1.0), links (first <inertial> with its first <origin>, <mass> and
/// <inertia>; every <collision> and <visual> with the first child of their
/// <geometry>) and joints (name, type, parent, child, first <origin>,
/// <axis>, <limit>); other elements are skipped. Numbers are read strictly:
/// the whole attribute (spaces around it aside) must be one finite decimal
/// number, or three for a vector, converted exactly like urdfdom (correctly
/// rounded). Throws InputError with `file` and the line (and column) of the
/// fault: malformed XML, a missing or malformed attribute (naming the
/// element and attribute), duplicate link or joint names, a joint naming an
/// unknown link, or not exactly one root link.
UrdfTree ParseUrdfXml(const std::string& xml_text, const std::string& file);

/// How deep the elements of a URDF file may nest. A robot nests four or
/// five levels (robot, link, collision, geometry, box); the bound keeps a
/// broken or hostile file from exhausting the stack of a recursive XML
/// reader (ours, or urdfdom's TinyXML).
inline constexpr int kMaxUrdfXmlDepth = 64;

/// Throws InputError at the start tag (file, line, column) that nests
/// elements deeper than kMaxUrdfXmlDepth; does nothing otherwise. A scan of
/// the tags only, for use before any recursive reader sees the text.
void CheckUrdfXmlDepth(const std::string& xml_text, const std::string& file);

/// Reads a URDF file: ParseUrdfXml then DescribeUrdfVehicle. Throws
/// InputError naming `path` if the file cannot be read ("cannot open the
/// URDF file for reading") or either step fails.
UrdfVehicle ReadUrdfVehicle(const std::string& path);

}  // namespace furrow
