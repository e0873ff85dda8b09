#pragma once
/// @file
/// Collision checking of the vehicle's body and arm links against the
/// world's objects (cages, walls, door poles) in 3-D, with FCL.
///
/// Shapes are boxes (full edge lengths along their frame's x, y, z, centred
/// on the frame) and cylinders (radius, length along the frame's z, centred
/// on the frame). The world's objects are fixed; the robot's shapes are
/// given in the world frame at each check. A check reports, over every pair
/// (robot shape, world object):
///   - the pairs in contact and, for each, the penetration depth (FCL's
///     contact depth, >= 0);
///   - the clearance: the least distance between a robot shape and any
///     object it does not touch (infinite with no objects).
/// A sweep checks the motion of the robot's shapes between two instants,
/// each moving linearly (translation and rotation interpolated) from its
/// first pose to its second: it finds the first time of contact even when
/// a shape passes through an object and is clear at both ends.

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "furrow/core/arm_chain.h"
#include "furrow/core/geometry.h"
#include "furrow/world/world.h"

namespace furrow {

/// A box or a cylinder in a named frame.
struct CollisionShape {
  enum class Kind { kBox, kCylinder };
  std::string name;    ///< Link or object name, for reports.
  Kind kind = Kind::kBox;
  /// Box: edge lengths (x, y, z), all > 0. Cylinder: (radius, radius,
  /// length), radius and length > 0.
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< In the world.

  /// A box of edges (x, y, z) centred at `pose`.
  static CollisionShape Box(std::string name, const Eigen::Vector3d& edges,
                            const Eigen::Isometry3d& pose);
  /// A cylinder (axis along the frame's z) centred at `pose`.
  static CollisionShape Cylinder(std::string name, double radius, double length,
                                 const Eigen::Isometry3d& pose);
};

/// One contact between a robot shape and a world object.
struct CollisionContact {
  std::size_t robot = 0;     ///< Index into the robot's shapes.
  std::size_t object = 0;    ///< Index into the world's objects.
  double depth_m = 0.0;      ///< Penetration depth.
};

/// An axis-aligned box in the world frame (the checks' broad phase).
struct CollisionAabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  ///< Least corner.
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();  ///< Greatest corner.
};

/// The result of a check at one instant.
struct CollisionCheck {
  std::vector<CollisionContact> contacts;  ///< Every pair in contact.
  /// Least distance from a robot shape to an object it does not touch.
  double clearance_m = std::numeric_limits<double>::infinity();
  std::size_t clearance_robot = 0;   ///< The robot shape of clearance_m.
  std::size_t clearance_object = 0;  ///< The object of clearance_m.
  /// The least clearance of the shapes from Check's first_arm on (infinite
  /// when there are none).
  double arm_clearance_m = std::numeric_limits<double>::infinity();
  /// The largest penetration depth among the contacts (0 without any).
  double max_depth_m() const;
};

/// The result of a sweep between two instants.
struct CollisionSweep {
  bool contact = false;      ///< Some shape touches some object on the way.
  double time_fraction = 1.0;  ///< First contact, in [0, 1] of the motion.
  std::size_t robot = 0;     ///< The shape of the first contact.
  std::size_t object = 0;    ///< The object of the first contact.
  /// With a contact: the deepest penetration (m) of any shape into any
  /// object at the `steps` instants checked.
  double max_depth_m = 0.0;
};

/// The world's fixed objects, ready for checks. Throws ArgumentError for a
/// shape with a size that is not finite and > 0.
class CollisionWorld {
 public:
  explicit CollisionWorld(std::vector<CollisionShape> objects);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// The objects, as given.
  const std::vector<CollisionShape>& objects() const { return objects_; }

  /// Contacts and clearance of `robot` (shapes in the world frame), and
  /// the clearance of its shapes from index `first_arm` on (the arm links).
  /// Contacts are in (robot, object) order.
  CollisionCheck Check(const std::vector<CollisionShape>& robot,
                       std::size_t first_arm = static_cast<std::size_t>(-1)) const;

  /// The first contact while each shape moves from its pose in `from` to
  /// its pose in `to` (same shapes, same order; translation linear,
  /// rotation slerp). `steps` is how many evenly spaced instants of the
  /// motion are checked per pair (>= 2), the first contact then narrowed by
  /// bisection: choose it so that no shape moves more than half the
  /// thinnest object's thickness between two of them.
  CollisionSweep Sweep(const std::vector<CollisionShape>& from,
                       const std::vector<CollisionShape>& to, int steps) const;

 private:
  struct Impl;
  std::vector<CollisionShape> objects_;
  std::vector<CollisionAabb> object_boxes_;
  std::unique_ptr<Impl> impl_;
};

/// The world's solid objects in 3-D: each cage a box (along the row from
/// its start to its end, from the wall line cage.depth_m away from the
/// lane, from the floor to cage.height_m), each wall a box along its line
/// (wall.thickness_m wide, wall.height_m tall) and each landmark a door
/// pole (a cylinder of landmark.radius_m, landmark.height_m tall). Names:
/// "cage <id>", "wall <index>", "pole <id>".
std::vector<CollisionShape> WorldObstacles(const World& world);

/// The vehicle's collision shapes in the world: its body's (from the URDF,
/// ArmLinkShape with arm_link 0, in the URDF root frame) and its arms'
/// links at given joint positions, for the vehicle's reference point at a
/// pose on level ground. The URDF root sits at `mount` in the reference
/// frame (furrow/core/arm_chain.h). Body roll is not applied (the body
/// shapes stay level). Names: the URDF link's.
class RobotShapes {
 public:
  RobotShapes(std::vector<ArmLinkShape> body, std::vector<ArmChain> arms, ArmMount mount);
  /// Writes the shapes (body first, then arm A's, then arm B's) for the
  /// reference point at `pose` and joint positions arm_q (arm A q1, q2,
  /// arm B q1, q2) into *out, resized to size().
  void Place(const Pose2& pose, const std::array<double, 4>& arm_q,
             std::vector<CollisionShape>* out) const;
  /// The number of shapes.
  std::size_t size() const;
  /// True for shapes of an arm link (index >= the body's count).
  bool IsArm(std::size_t i) const { return i >= body_.size(); }

 private:
  std::vector<ArmLinkShape> body_;
  std::vector<ArmChain> arms_;
  ArmMount mount_;
};

}  // namespace furrow
