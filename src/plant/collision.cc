// Collision checking with FCL (fcl 0.7, double precision, libccd GJK).

#include "furrow/plant/collision.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fcl/fcl.h>

#include "furrow/core/error.h"

namespace furrow {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

void CheckSize(const CollisionShape& s) {
  const bool ok = s.size.allFinite() && s.size.minCoeff() > 0.0;
  if (!ok) {
    throw ArgumentError("collision shape '" + s.name + "': sizes must be finite and > 0");
  }
}

Geometry MakeGeometry(const CollisionShape& s) {
  CheckSize(s);
  if (s.kind == CollisionShape::Kind::kBox) {
    return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
  }
  return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.z());
}

fcl::Transform3d ToFcl(const Eigen::Isometry3d& p) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = p.linear();
  t.translation() = p.translation();
  return t;
}

// The radius of a sphere about the shape's centre that holds it.
double BoundingRadius(const CollisionShape& s) {
  if (s.kind == CollisionShape::Kind::kBox) return 0.5 * s.size.norm();
  return std::hypot(s.size.x(), 0.5 * s.size.z());
}

// A lower bound of the distance between two shapes: their bounding
// spheres' (negative when those overlap).
double SphereGap(const CollisionShape& a, const CollisionShape& b) {
  return (a.pose.translation() - b.pose.translation()).norm() - BoundingRadius(a) -
         BoundingRadius(b);
}

// Distance from point p to the segment a-b.
double SegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

CollisionShape CollisionShape::Box(std::string name, const Eigen::Vector3d& edges,
                                   const Eigen::Isometry3d& pose) {
  CollisionShape s;
  s.name = std::move(name);
  s.kind = Kind::kBox;
  s.size = edges;
  s.pose = pose;
  return s;
}

CollisionShape CollisionShape::Cylinder(std::string name, double radius, double length,
                                        const Eigen::Isometry3d& pose) {
  CollisionShape s;
  s.name = std::move(name);
  s.kind = Kind::kCylinder;
  s.size = Eigen::Vector3d(radius, radius, length);
  s.pose = pose;
  return s;
}

double CollisionCheck::max_depth_m() const {
  double d = 0.0;
  for (const CollisionContact& c : contacts) d = std::max(d, c.depth_m);
  return d;
}

struct CollisionWorld::Impl {
  std::vector<fcl::CollisionObjectd> objects;
};

CollisionWorld::CollisionWorld(std::vector<CollisionShape> objects)
    : objects_(std::move(objects)), impl_(std::make_unique<Impl>()) {
  impl_->objects.reserve(objects_.size());
  for (const CollisionShape& s : objects_) {
    impl_->objects.emplace_back(MakeGeometry(s), ToFcl(s.pose));
    impl_->objects.back().computeAABB();
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

CollisionCheck CollisionWorld::Check(const std::vector<CollisionShape>& robot) const {
  CollisionCheck out;
  fcl::CollisionRequestd creq(1, true);  // one contact per pair, with its depth
  fcl::DistanceRequestd dreq;
  // Pairs nearest first by their bounding spheres; a pair whose spheres are
  // apart by more than the clearance found so far can neither touch nor
  // lower it, so FCL is asked only about the others: the result is the
  // same as over every pair.
  std::vector<std::pair<double, std::size_t>> order(impl_->objects.size());
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const fcl::CollisionObjectd r(MakeGeometry(robot[i]), ToFcl(robot[i].pose));
    for (std::size_t k = 0; k < objects_.size(); ++k) {
      order[k] = {SphereGap(robot[i], objects_[k]), k};
    }
    std::sort(order.begin(), order.end());
    for (const auto& [gap, k] : order) {
      if (gap > 0.0 && gap >= out.clearance_m) break;
      fcl::CollisionResultd cres;
      fcl::collide(&r, &impl_->objects[k], creq, cres);
      if (cres.isCollision()) {
        double depth = 0.0;
        for (std::size_t c = 0; c < cres.numContacts(); ++c) {
          depth = std::max(depth, cres.getContact(c).penetration_depth);
        }
        out.contacts.push_back({i, k, depth});
        continue;
      }
      fcl::DistanceResultd dres;
      fcl::distance(&r, &impl_->objects[k], dreq, dres);
      if (dres.min_distance < out.clearance_m) {
        out.clearance_m = dres.min_distance;
        out.clearance_robot = i;
        out.clearance_object = k;
      }
    }
  }
  return out;
}

// The pose a fraction t of the way from a to b: translation interpolated
// linearly, rotation by spherical interpolation.
Eigen::Isometry3d Between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate((1.0 - t) * a.translation() + t * b.translation());
  p.rotate(Eigen::Quaterniond(a.linear()).slerp(t, Eigen::Quaterniond(b.linear())));
  return p;
}

CollisionSweep CollisionWorld::Sweep(const std::vector<CollisionShape>& from,
                                     const std::vector<CollisionShape>& to,
                                     int steps) const {
  if (from.size() != to.size()) {
    throw ArgumentError("collision sweep: the two instants have different shapes");
  }
  if (steps < 2) throw ArgumentError("collision sweep: steps must be >= 2");
  // Each shape is examined at `steps` evenly spaced instants of its motion
  // (discrete checks, the same as Check's), and the first contact is
  // narrowed down by bisection between the last clear instant and the
  // first touching one. (FCL's own continuous collision gave different
  // answers for the same poses from one process to the next, so it is not
  // used.)
  CollisionSweep out;
  fcl::CollisionRequestd creq;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Geometry g = MakeGeometry(from[i]);
    const double ri = BoundingRadius(from[i]);
    for (std::size_t k = 0; k < impl_->objects.size(); ++k) {
      // The shape's centre moves along a segment and the shape stays within
      // its bounding sphere: an object whose sphere stays clear of that
      // swept sphere cannot be touched.
      if (SegmentDistance(objects_[k].pose.translation(), from[i].pose.translation(),
                          to[i].pose.translation()) > ri + BoundingRadius(objects_[k])) {
        continue;
      }
      const fcl::CollisionObjectd& o = impl_->objects[k];
      auto touches = [&](double t) {
        const fcl::CollisionObjectd r(g, ToFcl(Between(from[i].pose, to[i].pose, t)));
        fcl::CollisionResultd res;
        fcl::collide(&r, &o, creq, res);
        return res.isCollision();
      };
      for (int j = 0; j < steps; ++j) {
        const double t = static_cast<double>(j) / (steps - 1);
        if (out.contact && t >= out.time_fraction) break;
        if (!touches(t)) continue;
        double lo = j > 0 ? static_cast<double>(j - 1) / (steps - 1) : 0.0, hi = t;
        for (int it = 0; it < 20 && j > 0; ++it) {
          const double mid = 0.5 * (lo + hi);
          (touches(mid) ? hi : lo) = mid;
        }
        out.contact = true;
        out.time_fraction = hi;
        out.robot = i;
        out.object = k;
        break;
      }
    }
  }
  return out;
}

std::vector<CollisionShape> WorldObstacles(const World& w) {
  std::vector<CollisionShape> out;
  const auto yawed = [](const Vec2& centre, double z, double yaw) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(Eigen::Vector3d(centre.x(), centre.y(), z));
    t.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    return t;
  };
  for (const Cage& c : w.cages) {
    // Row frame: s along the row, d to the left of the wall line; the cages
    // lie between their front line and their back (Cage::back_d_m).
    const double s_mid = 0.5 * (c.start_m + c.end_m);
    const Vec2 centre = RowPoint(w, s_mid, 0.5 * (c.front_d_m + c.back_d_m()));
    out.push_back(CollisionShape::Box("cage " + std::to_string(c.id),
                                      {c.end_m - c.start_m, c.depth_m, c.height_m},
                                      yawed(centre, 0.5 * c.height_m, w.row_angle_rad)));
  }
  for (std::size_t i = 0; i < w.walls.size(); ++i) {
    const Wall& wall = w.walls[i];
    const Vec2 centre = 0.5 * (wall.a + wall.b);
    out.push_back(CollisionShape::Box("wall " + std::to_string(i),
                                      {(wall.b - wall.a).norm(), wall.thickness_m, wall.height_m},
                                      yawed(centre, 0.5 * wall.height_m, wall.angle_rad())));
  }
  for (const Landmark& l : w.landmarks) {
    out.push_back(CollisionShape::Cylinder(
        "pole " + std::to_string(l.id), l.radius_m, l.height_m,
        yawed(l.position, 0.5 * l.height_m, 0.0)));
  }
  return out;
}

RobotShapes::RobotShapes(std::vector<ArmLinkShape> body, std::vector<ArmChain> arms,
                         ArmMount mount)
    : body_(std::move(body)), arms_(std::move(arms)), mount_(mount) {}

std::size_t RobotShapes::size() const {
  std::size_t n = body_.size();
  for (const ArmChain& a : arms_) n += a.shapes.size();
  return n;
}

void RobotShapes::Place(const Pose2& pose, const std::array<double, 4>& arm_q,
                        std::vector<CollisionShape>* out) const {
  out->resize(size());
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.translate(Eigen::Vector3d(pose.x_m, pose.y_m, 0.0));
  root.rotate(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()));
  root.translate(Eigen::Vector3d(mount_.x_m, 0.0, mount_.z_m));
  std::size_t n = 0;
  auto put = [&](const ArmLinkShape& s, const Eigen::Isometry3d& p) {
    CollisionShape& c = (*out)[n++];
    c.name = s.link;
    c.kind = s.box ? CollisionShape::Kind::kBox : CollisionShape::Kind::kCylinder;
    c.size = s.size;
    c.pose = p;
  };
  for (const ArmLinkShape& s : body_) put(s, root * s.pose);
  for (std::size_t a = 0; a < arms_.size(); ++a) {
    const ArmPositions q(arm_q[2 * a], arm_q[2 * a + 1]);
    for (std::size_t i = 0; i < arms_[a].shapes.size(); ++i) {
      put(arms_[a].shapes[i], root * arms_[a].ShapePose(i, q));
    }
  }
}

}  // namespace furrow
