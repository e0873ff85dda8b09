// Collision checking with FCL (fcl 0.7, double precision, libccd GJK).

#include "furrow/plant/collision.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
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

using Aabb = CollisionAabb;

// The axis-aligned box holding a shape (world frame).
Aabb AabbOf(const CollisionShape& s) {
  const Eigen::Matrix3d& r = s.pose.linear();
  Eigen::Vector3d e;
  if (s.kind == CollisionShape::Kind::kBox) {
    e = r.cwiseAbs() * (0.5 * s.size);
  } else {
    // A cylinder of radius a and half length l about its z axis: along
    // world axis j, l |r_j2| + a sqrt(1 - r_j2^2).
    const double a = s.size.x(), l = 0.5 * s.size.z();
    for (int j = 0; j < 3; ++j) {
      const double c = std::fabs(r(j, 2));
      e[j] = l * c + a * std::sqrt(std::max(0.0, 1.0 - c * c));
    }
  }
  const Eigen::Vector3d c = s.pose.translation();
  return {c - e, c + e};
}

// The distance between two axis-aligned boxes (0 when they overlap): a
// lower bound of the distance between the shapes they hold.
double AabbGap(const Aabb& a, const Aabb& b) {
  const Eigen::Vector3d d = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(0.0);
  return d.norm();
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
    object_boxes_.push_back(AabbOf(s));
    impl_->objects.emplace_back(MakeGeometry(s), ToFcl(s.pose));
    impl_->objects.back().computeAABB();
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

CollisionCheck CollisionWorld::Check(const std::vector<CollisionShape>& robot,
                                     std::size_t first_arm) const {
  CollisionCheck out;
  fcl::CollisionRequestd creq(1, true);  // one contact per pair, with its depth
  fcl::DistanceRequestd dreq;
  // Every pair, nearest first by their axis-aligned bounding boxes (a lower
  // bound of their distance). Boxes apart mean shapes apart, so only pairs
  // whose boxes overlap are tested for contact, and a pair whose boxes are
  // further apart than the clearance found so far (and, for an arm shape,
  // than the arms' clearance) cannot lower it: FCL is asked only about the
  // others, and the answer is the one over every pair.
  std::vector<Aabb> boxes(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i) {
    CheckSize(robot[i]);
    boxes[i] = AabbOf(robot[i]);
  }
  // FCL objects are made for the robot shapes a pair actually tests.
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> shapes(robot.size());
  auto shape = [&](std::size_t i) -> const fcl::CollisionObjectd& {
    if (!shapes[i]) {
      shapes[i] = std::make_unique<fcl::CollisionObjectd>(MakeGeometry(robot[i]),
                                                          ToFcl(robot[i].pose));
    }
    return *shapes[i];
  };
  struct Pair {
    double gap;
    std::size_t robot, object;
    bool operator<(const Pair& o) const {
      return gap != o.gap ? gap < o.gap : robot != o.robot ? robot < o.robot : object < o.object;
    }
    bool operator>(const Pair& o) const { return o < *this; }
  };
  std::vector<Pair> pairs;
  pairs.reserve(robot.size() * objects_.size());
  for (std::size_t i = 0; i < robot.size(); ++i) {
    for (std::size_t k = 0; k < objects_.size(); ++k) {
      pairs.push_back({AabbGap(boxes[i], object_boxes_[k]), i, k});
    }
  }
  // Visited in ascending (gap, robot, object) order, a strict total order,
  // through a min-heap: the loop usually stops after a few pairs, so the
  // rest are never sorted.
  const bool has_arm = first_arm < robot.size();
  std::make_heap(pairs.begin(), pairs.end(), std::greater<>());
  auto end = pairs.end();
  while (end != pairs.begin()) {
    std::pop_heap(pairs.begin(), end, std::greater<>());
    --end;
    const Pair p = *end;
    const bool arm = p.robot >= first_arm;
    if (p.gap > 0.0 && p.gap >= out.clearance_m && (!arm || p.gap >= out.arm_clearance_m)) {
      // Every later pair is at least as far: none can lower the clearance,
      // nor the arms' (when there are arm shapes at all).
      if (p.gap >= out.clearance_m && (!has_arm || p.gap >= out.arm_clearance_m)) break;
      continue;
    }
    const fcl::CollisionObjectd& r = shape(p.robot);
    if (p.gap <= 0.0) {
      fcl::CollisionResultd cres;
      fcl::collide(&r, &impl_->objects[p.object], creq, cres);
      if (cres.isCollision()) {
        double depth = 0.0;
        for (std::size_t c = 0; c < cres.numContacts(); ++c) {
          depth = std::max(depth, cres.getContact(c).penetration_depth);
        }
        out.contacts.push_back({p.robot, p.object, depth});
        continue;
      }
    }
    fcl::DistanceResultd dres;
    fcl::distance(&r, &impl_->objects[p.object], dreq, dres);
    if (dres.min_distance < out.clearance_m) {
      out.clearance_m = dres.min_distance;
      out.clearance_robot = p.robot;
      out.clearance_object = p.object;
    }
    if (arm && dres.min_distance < out.arm_clearance_m) out.arm_clearance_m = dres.min_distance;
  }
  // Contacts in (robot, object) order, whatever the visiting order.
  std::sort(out.contacts.begin(), out.contacts.end(),
            [](const CollisionContact& a, const CollisionContact& b) {
              return a.robot != b.robot ? a.robot < b.robot : a.object < b.object;
            });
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
  // The pairs that can touch: the motion stays within the two ends'
  // bounding boxes grown by what the turn can add (the angle times the
  // shape's half diagonal); an object whose box is apart from that cannot
  // be touched.
  struct Candidate {
    std::size_t robot, object;
  };
  std::vector<Candidate> candidates;
  std::vector<Geometry> geometry(from.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    geometry[i] = MakeGeometry(from[i]);
    const Aabb a = AabbOf(from[i]), b = AabbOf(to[i]);
    const double turn =
        Eigen::AngleAxisd(from[i].pose.linear().transpose() * to[i].pose.linear()).angle();
    const double grow = std::fabs(turn) * 0.5 * from[i].size.norm();
    const Aabb swept{a.lo.cwiseMin(b.lo).array() - grow, a.hi.cwiseMax(b.hi).array() + grow};
    for (std::size_t k = 0; k < impl_->objects.size(); ++k) {
      if (AabbGap(swept, object_boxes_[k]) <= 0.0) candidates.push_back({i, k});
    }
  }
  auto placed = [&](std::size_t i, double t) {
    return fcl::CollisionObjectd(geometry[i], ToFcl(Between(from[i].pose, to[i].pose, t)));
  };
  for (const Candidate& c : candidates) {
    const fcl::CollisionObjectd& o = impl_->objects[c.object];
    auto touches = [&](double t) {
      const fcl::CollisionObjectd r = placed(c.robot, t);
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
      out.robot = c.robot;
      out.object = c.object;
      break;
    }
  }
  // With a contact, the deepest penetration at the checked instants (a
  // shape that passes through an object is deepest in between, where no
  // instant of the run looks).
  if (out.contact) {
    const fcl::CollisionRequestd dreq(1, true);
    for (const Candidate& c : candidates) {
      for (int j = 0; j < steps; ++j) {
        const fcl::CollisionObjectd r = placed(c.robot, static_cast<double>(j) / (steps - 1));
        fcl::CollisionResultd res;
        fcl::collide(&r, &impl_->objects[c.object], dreq, res);
        for (std::size_t n = 0; n < res.numContacts(); ++n) {
          out.max_depth_m = std::max(out.max_depth_m, res.getContact(n).penetration_depth);
        }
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
