#include "furrow/config/urdf_arms.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "furrow/control/arm_ik.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

[[noreturn]] void Fail(const std::string& file, int line, const std::string& field,
                       const std::string& what) {
  throw InputError(SourceLocation{file, line, 0}, field, what);
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.6g", v);
  return b;
}

Eigen::Isometry3d Iso(const UrdfPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.xyz_m[0], p.xyz_m[1], p.xyz_m[2]));
  t.rotate(Eigen::Quaterniond(p.quaternion_xyzw[3], p.quaternion_xyzw[0],
                              p.quaternion_xyzw[1], p.quaternion_xyzw[2]));
  return t;
}

bool Movable(UrdfJointType t) {
  return t == UrdfJointType::kPrismatic || t == UrdfJointType::kRevolute ||
         t == UrdfJointType::kContinuous;
}

const char* TypeName(UrdfJointType t) {
  switch (t) {
    case UrdfJointType::kPrismatic: return "prismatic";
    case UrdfJointType::kRevolute: return "revolute";
    case UrdfJointType::kContinuous: return "continuous";
    case UrdfJointType::kFixed: return "fixed";
    case UrdfJointType::kFloating: return "floating";
    case UrdfJointType::kPlanar: return "planar";
    default: return "unknown";
  }
}

ArmJoint ToArmJoint(const UrdfJoint& j, const Eigen::Isometry3d& origin,
                    const std::string& file) {
  const std::string field = "joint '" + j.name + "'";
  if (j.type == UrdfJointType::kContinuous) {
    Fail(file, j.line, field,
         "arm joint '" + j.name + "' is continuous (no position limits); expected a "
         "prismatic or revolute joint with <limit lower upper velocity effort>");
  }
  if (!j.has_limit) {
    Fail(file, j.line, field,
         "arm joint '" + j.name + "' has no <limit>; expected lower < upper, velocity > 0 "
         "and effort > 0");
  }
  const UrdfJointLimit& l = j.limit;
  if (!(l.lower < l.upper)) {
    Fail(file, j.line, field,
         "arm joint '" + j.name + "' has limits lower " + Num(l.lower) + ", upper " +
             Num(l.upper) + "; expected lower < upper");
  }
  if (!(l.velocity > 0.0)) {
    Fail(file, j.line, field,
         "arm joint '" + j.name + "' has velocity limit " + Num(l.velocity) +
             "; expected > 0");
  }
  if (!(l.effort > 0.0)) {
    Fail(file, j.line, field,
         "arm joint '" + j.name + "' has effort limit " + Num(l.effort) + "; expected > 0");
  }
  ArmJoint a;
  a.name = j.name;
  a.type = j.type == UrdfJointType::kPrismatic ? ArmJointType::kPrismatic
                                               : ArmJointType::kRevolute;
  a.origin = origin;
  a.axis = Eigen::Vector3d(j.axis[0], j.axis[1], j.axis[2]);
  if (!(a.axis.norm() > 0.0)) {
    Fail(file, j.line, field, "arm joint '" + j.name + "' has a zero axis");
  }
  a.axis.normalize();
  a.lower = l.lower;
  a.upper = l.upper;
  a.max_velocity = l.velocity;
  a.effort = l.effort;
  return a;
}

// A URDF collision as a shape in the frame `frame` (box or cylinder), or
// false for another geometry.
bool ToShape(const UrdfShape& c, const Eigen::Isometry3d& frame, ArmLinkShape* s) {
  s->pose = frame * Iso(c.origin);
  if (c.geometry.type == UrdfGeometryType::kBox) {
    s->box = true;
    s->size = Eigen::Vector3d(c.geometry.size_m[0], c.geometry.size_m[1], c.geometry.size_m[2]);
    return true;
  }
  if (c.geometry.type == UrdfGeometryType::kCylinder) {
    s->box = false;
    s->size = Eigen::Vector3d(c.geometry.radius_m, c.geometry.radius_m, c.geometry.length_m);
    return true;
  }
  return false;
}

}  // namespace

std::vector<ArmLinkShape> DescribeUrdfBodyShapes(const UrdfTree& tree) {
  std::map<std::string, const UrdfLink*> links;
  for (const UrdfLink& l : tree.links) links[l.name] = &l;
  std::map<std::string, std::vector<const UrdfJoint*>> children;
  std::map<std::string, bool> has_parent;
  for (const UrdfJoint& j : tree.joints) {
    children[j.parent].push_back(&j);
    has_parent[j.child] = true;
  }
  std::vector<ArmLinkShape> out;
  // Depth first from each root (a valid URDF has one), every joint at 0;
  // prismatic and revolute joints start an arm (or a steering joint):
  // below a prismatic joint nothing is body; below a revolute one only the
  // wheels (links under a continuous joint or a steering joint) are body.
  struct Item {
    std::string link;
    Eigen::Isometry3d frame;
  };
  std::vector<Item> stack;
  for (const auto& [name, l] : links) {
    if (!has_parent.count(name)) stack.push_back({name, Eigen::Isometry3d::Identity()});
  }
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (const auto lk = links.find(it.link); lk != links.end()) {
      for (const UrdfShape& c : lk->second->collisions) {
        ArmLinkShape s;
        s.link = it.link;
        s.arm_link = 0;
        if (ToShape(c, it.frame, &s)) out.push_back(s);
      }
    }
    if (const auto ch = children.find(it.link); ch != children.end()) {
      for (const UrdfJoint* j : ch->second) {
        if (j->type == UrdfJointType::kPrismatic) continue;
        if (j->type == UrdfJointType::kRevolute) {
          // An arm's revolute joint has an outlet below it; a steering
          // joint does not.
          bool arm = false;
          std::vector<std::string> below{j->child};
          while (!below.empty() && !arm) {
            const std::string b = below.back();
            below.pop_back();
            if (b.rfind("outlet", 0) == 0) arm = true;
            if (const auto c2 = children.find(b); c2 != children.end()) {
              for (const UrdfJoint* k : c2->second) below.push_back(k->child);
            }
          }
          if (arm) continue;
        }
        stack.push_back({j->child, it.frame * Iso(j->origin)});
      }
    }
  }
  return out;
}

std::vector<ArmChain> DescribeUrdfArms(const UrdfTree& tree, const std::string& file) {
  std::map<std::string, const UrdfLink*> links;
  for (const UrdfLink& l : tree.links) links[l.name] = &l;
  std::map<std::string, const UrdfJoint*> parent_joint;  // by child link
  for (const UrdfJoint& j : tree.joints) parent_joint[j.child] = &j;

  std::vector<ArmChain> arms;
  for (const auto& [name, outlet] : links) {
    if (name.rfind("outlet", 0) != 0) continue;
    // The path from the root down to the outlet.
    std::vector<const UrdfJoint*> path;
    for (std::string cur = name; parent_joint.count(cur) > 0;) {
      const UrdfJoint* j = parent_joint.at(cur);
      path.insert(path.begin(), j);
      cur = j->parent;
      if (path.size() > tree.joints.size()) break;  // a cycle: ParseUrdfXml refuses it
    }
    std::vector<std::size_t> movable;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (Movable(path[i]->type)) movable.push_back(i);
      if (path[i]->type == UrdfJointType::kFloating || path[i]->type == UrdfJointType::kPlanar) {
        Fail(file, path[i]->line, "joint '" + path[i]->name + "'",
             "arm joint '" + path[i]->name + "' is " + TypeName(path[i]->type) +
                 "; expected fixed, prismatic or revolute joints on the way to '" + name + "'");
      }
    }
    if (movable.size() != 2) {
      std::string found;
      for (std::size_t i : movable) {
        found += (found.empty() ? "" : ", ") + std::string("'") + path[i]->name + "' (" +
                 TypeName(path[i]->type) + ")";
      }
      Fail(file, outlet->line, "link '" + name + "'",
           "outlet link '" + name + "' is reached through " + std::to_string(movable.size()) +
               " movable joint" + (movable.size() == 1 ? "" : "s") +
               (found.empty() ? "" : ": " + found) +
               "; expected a chain of exactly two prismatic or two revolute joints from "
               "the body");
    }
    ArmChain arm;
    arm.name = name;
    // Origins: fixed joints folded into the next movable joint or the outlet.
    Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
    int arm_link = 0;  // 0: body; 1, 2: after joint 1, 2
    std::map<std::string, std::pair<int, Eigen::Isometry3d>> link_frames;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const UrdfJoint& j = *path[i];
      acc = acc * Iso(j.origin);
      if (Movable(j.type)) {
        arm.joints[static_cast<std::size_t>(arm_link)] = ToArmJoint(j, acc, file);
        acc = Eigen::Isometry3d::Identity();
        ++arm_link;
      }
      if (arm_link > 0) link_frames[j.child] = {arm_link, acc};
    }
    arm.outlet = acc;
    // Collision shapes of every link below joint 1.
    for (std::size_t i = movable[0]; i < path.size(); ++i) {
      const std::string& child = path[i]->child;
      const UrdfLink& l = *links.at(child);
      const auto& [which, frame] = link_frames.at(child);
      if (l.collisions.empty()) {
        Fail(file, l.line, "link '" + child + "'",
             "arm link '" + child + "' has no <collision>; expected a box or a cylinder "
             "for the collision checks");
      }
      for (const UrdfShape& c : l.collisions) {
        ArmLinkShape s;
        s.link = child;
        s.arm_link = which;
        if (!ToShape(c, frame, &s)) {
          Fail(file, l.line, "link '" + child + "'",
               "arm link '" + child + "' has a collision that is not a box or a cylinder; "
               "expected <box> or <cylinder>");
        }
        arm.shapes.push_back(s);
      }
    }
    const std::string why = ArmIkSupport(arm);
    if (!why.empty()) {
      Fail(file, path[movable[0]]->line, "joint '" + path[movable[0]]->name + "'",
           "the arm of outlet '" + name + "': " + why);
    }
    arms.push_back(std::move(arm));
  }
  return arms;
}

}  // namespace furrow
