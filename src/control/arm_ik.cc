#include "furrow/control/arm_ik.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "furrow/core/error.h"

namespace furrow {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kParallelTol = 1e-9;

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.6g", v);
  return b;
}

double Wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

double Angle(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

Eigen::Vector2d Yz(const Eigen::Vector3d& p) { return {p.y(), p.z()}; }

// The body-frame direction of each joint's axis at zero position.
Eigen::Vector3d BodyAxis(const ArmChain& c, int k) {
  Eigen::Matrix3d r = c.joints[0].origin.linear();
  if (k == 1) r = r * c.joints[1].origin.linear();
  return r * c.joints[static_cast<std::size_t>(k)].axis.normalized();
}

// The (y, z) matrix of a prismatic chain's axes.
Eigen::Matrix2d PrismaticMatrix(const ArmChain& c) {
  Eigen::Matrix2d m;
  m.col(0) = Yz(BodyAxis(c, 0));
  m.col(1) = Yz(BodyAxis(c, 1));
  return m;
}

// A revolute position within the joint's limits: q, or q -/+ 2 pi.
std::optional<double> WithinRevolute(const ArmJoint& j, double q) {
  for (double c : {q, q - 2 * kPi, q + 2 * kPi}) {
    if (j.Within(c)) return c;
  }
  return std::nullopt;
}

std::string JointProblem(const ArmJoint& j, double q) {
  const bool rev = j.type == ArmJointType::kRevolute;
  const char* unit = rev ? " rad" : " m";
  return "joint '" + j.name + "' would need " + Num(q) + unit + "; its limits are [" +
         Num(j.lower) + ", " + Num(j.upper) + "]" + unit;
}

struct Planar {
  Eigen::Vector2d shoulder, r1, r2;
  double s1 = 1.0, s2 = 1.0;  // axis directions along body x
};

Planar PlanarOf(const ArmChain& c) {
  const ArmPositions zero = ArmPositions::Zero();
  const Eigen::Vector3d j1 = c.joints[0].origin.translation();
  const Eigen::Vector3d j2 = (c.joints[0].origin * c.joints[1].origin).translation();
  const Eigen::Vector3d out = c.Outlet(zero);
  Planar p;
  p.shoulder = Yz(j1);
  p.r1 = Yz(j2 - j1);
  p.r2 = Yz(out - j2);
  p.s1 = BodyAxis(c, 0).x() > 0 ? 1.0 : -1.0;
  p.s2 = BodyAxis(c, 1).x() > 0 ? 1.0 : -1.0;
  return p;
}

Eigen::Vector2d Rot(double a, const Eigen::Vector2d& v) {
  return {std::cos(a) * v.x() - std::sin(a) * v.y(),
          std::sin(a) * v.x() + std::cos(a) * v.y()};
}

}  // namespace

std::string ArmIkSupport(const ArmChain& c) {
  const ArmJointType t0 = c.joints[0].type, t1 = c.joints[1].type;
  if (t0 != t1) {
    return "joints '" + c.joints[0].name + "' and '" + c.joints[1].name +
           "' are of different kinds; expected two prismatic or two revolute joints";
  }
  for (const ArmJoint& j : c.joints) {
    if (!(j.axis.norm() > 0.0)) return "joint '" + j.name + "' has a zero axis";
  }
  if (t0 == ArmJointType::kPrismatic) {
    const Eigen::Matrix2d m = PrismaticMatrix(c);
    const double scale = m.col(0).norm() * m.col(1).norm();
    if (!(std::fabs(m.determinant()) > 1e-6 * scale) || !(scale > 0.0)) {
      return "the axes of joints '" + c.joints[0].name + "' and '" + c.joints[1].name +
             "' do not span the lateral-vertical (y-z) plane of the body; expected one "
             "that moves the outlet sideways and one that moves it up and down";
    }
    return "";
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d a = BodyAxis(c, k);
    if (!(std::fabs(std::fabs(a.x()) - 1.0) < kParallelTol)) {
      return "the axis of revolute joint '" + c.joints[static_cast<std::size_t>(k)].name +
             "' is not along the body's x (forward); expected both axes along x, so "
             "that the arm moves in the lateral-vertical plane";
    }
  }
  const Planar p = PlanarOf(c);
  if (!(p.r1.norm() > 1e-6) || !(p.r2.norm() > 1e-6)) {
    return "a link of the arm has no length in the lateral-vertical plane (joint 1 to "
           "joint 2: " + Num(p.r1.norm()) + " m, joint 2 to outlet: " +
           Num(p.r2.norm()) + " m)";
  }
  return "";
}

ArmIkSolution SolveArmIk(const ArmChain& c, const Eigen::Vector2d& target,
                         ArmElbow elbow) {
  const std::string support = ArmIkSupport(c);
  if (!support.empty()) throw ArgumentError("arm inverse kinematics: " + support);
  ArmIkSolution s;
  if (c.joints[0].type == ArmJointType::kPrismatic) {
    const Eigen::Vector2d p0 = Yz(c.Outlet(ArmPositions::Zero()));
    s.q = PrismaticMatrix(c).partialPivLu().solve(target - p0);
    s.outlet = c.Outlet(s.q);
    for (std::size_t k = 0; k < 2; ++k) {
      if (!c.joints[k].Within(s.q[static_cast<Eigen::Index>(k)])) {
        s.problem = "cannot put the outlet at y " + Num(target.x()) + " m, z " +
                    Num(target.y()) + " m: " +
                    JointProblem(c.joints[k], s.q[static_cast<Eigen::Index>(k)]);
        return s;
      }
    }
    s.reachable = true;
    return s;
  }

  const Planar p = PlanarOf(c);
  const double l1 = p.r1.norm(), l2 = p.r2.norm();
  const Eigen::Vector2d d = target - p.shoulder;
  s.reach_needed_m = d.norm();
  s.reach_min_m = std::fabs(l1 - l2);
  s.reach_max_m = l1 + l2;
  const double cg = (d.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (cg > 1.0 + 1e-12 || cg < -1.0 - 1e-12) {
    s.problem = "cannot put the outlet at y " + Num(target.x()) + " m, z " +
                Num(target.y()) + " m: it is " + Num(s.reach_needed_m) +
                " m from the shoulder (joint '" + c.joints[0].name +
                "'); the arm reaches from " + Num(s.reach_min_m) + " to " +
                Num(s.reach_max_m) + " m";
    return s;
  }
  const double gamma = std::acos(std::fmax(-1.0, std::fmin(1.0, cg)));
  const double gamma0 = Angle(p.r2) - Angle(p.r1);
  struct Candidate {
    ArmPositions q;
    double elbow_z;
  };
  Candidate cand[2];
  for (int i = 0; i < 2; ++i) {
    const double g = i == 0 ? gamma : -gamma;
    const double rel = Wrap(g - gamma0);  // s2 * q2
    const Eigen::Vector2d v = p.r1 + Rot(rel, p.r2);
    const double abs1 = Wrap(Angle(d) - Angle(v));  // s1 * q1
    cand[i].q = ArmPositions(p.s1 * abs1, p.s2 * rel);
    cand[i].elbow_z = (p.shoulder + Rot(abs1, p.r1)).y();
  }
  const bool first_up = cand[0].elbow_z >= cand[1].elbow_z;
  const Candidate& pick = (elbow == ArmElbow::kUp) == first_up ? cand[0] : cand[1];
  s.q = pick.q;
  for (std::size_t k = 0; k < 2; ++k) {
    const auto e = static_cast<Eigen::Index>(k);
    const std::optional<double> q = WithinRevolute(c.joints[k], s.q[e]);
    if (!q) {
      s.outlet = c.Outlet(s.q);
      s.problem = "cannot put the outlet at y " + Num(target.x()) + " m, z " +
                  Num(target.y()) + " m with the elbow " +
                  (elbow == ArmElbow::kUp ? "up" : "down") + ": " +
                  JointProblem(c.joints[k], s.q[e]);
      return s;
    }
    s.q[e] = *q;
  }
  s.outlet = c.Outlet(s.q);
  s.reachable = true;
  return s;
}

}  // namespace furrow
