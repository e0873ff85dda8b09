#include "furrow/config/urdf_description.h"

#include "furrow/config/urdf_arms.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "furrow/core/error.h"
#include "furrow/core/utf8.h"

namespace furrow {

// ===========================================================================
// The math: UrdfTree -> UrdfVehicle.

std::array<double, 4> UrdfQuaternionFromRpy(double roll_rad, double pitch_rad,
                                            double yaw_rad) {
  // Operation for operation as urdf::Rotation::setFromRPY and normalize().
  const double phi = roll_rad / 2.0;
  const double the = pitch_rad / 2.0;
  const double psi = yaw_rad / 2.0;
  double x = std::sin(phi) * std::cos(the) * std::cos(psi) -
             std::cos(phi) * std::sin(the) * std::sin(psi);
  double y = std::cos(phi) * std::sin(the) * std::cos(psi) +
             std::sin(phi) * std::cos(the) * std::sin(psi);
  double z = std::cos(phi) * std::cos(the) * std::sin(psi) -
             std::sin(phi) * std::sin(the) * std::cos(psi);
  double w = std::cos(phi) * std::cos(the) * std::cos(psi) +
             std::sin(phi) * std::sin(the) * std::sin(psi);
  const double s = std::sqrt(x * x + y * y + z * z + w * w);
  if (s == 0.0) return {0.0, 0.0, 0.0, 1.0};
  x /= s;
  y /= s;
  z /= s;
  w /= s;
  return {x, y, z, w};
}

namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw InputError(SourceLocation{path, 0, 0}, "", what);
}

Eigen::Isometry3d ToIso(const UrdfPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.xyz_m[0], p.xyz_m[1], p.xyz_m[2]));
  t.rotate(Eigen::Quaterniond(p.quaternion_xyzw[3], p.quaternion_xyzw[0],
                              p.quaternion_xyzw[1], p.quaternion_xyzw[2]));
  return t;
}

double GeometryRadius(const UrdfGeometry& g) {
  if (g.type == UrdfGeometryType::kCylinder ||
      g.type == UrdfGeometryType::kSphere) {
    return g.radius_m;
  }
  return 0.0;
}

// The radius of a link's first collision shape, else of its first visual
// one (urdfdom's Link::collision and Link::visual are the first of each).
double LinkRadius(const UrdfLink* link) {
  if (link == nullptr) return 0.0;
  double r = 0.0;
  if (!link->collisions.empty()) r = GeometryRadius(link->collisions.front().geometry);
  if (r <= 0.0 && !link->visuals.empty()) {
    r = GeometryRadius(link->visuals.front().geometry);
  }
  return r;
}

// An error at a link's or joint's line (0 if the tree does not carry it).
[[noreturn]] void FailAt(const std::string& path, int line,
                         const std::string& what) {
  throw InputError(SourceLocation{path, line, 0}, "", what);
}

// A number as %g would print it ("nan", "-0.3", "1e+300").
std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

bool Finite(const std::array<double, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

// Throws unless every number of the pose is finite.
void CheckPose(const UrdfPose& p, const std::string& path, int line,
               const std::string& owner) {
  const auto& q = p.quaternion_xyzw;
  if (!Finite(p.xyz_m) || !Finite(p.rpy_rad) ||
      !(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) &&
        std::isfinite(q[3]))) {
    FailAt(path, line,
           owner + ": origin xyz (" + Num(p.xyz_m[0]) + " " + Num(p.xyz_m[1]) +
               " " + Num(p.xyz_m[2]) + ") rpy (" + Num(p.rpy_rad[0]) + " " +
               Num(p.rpy_rad[1]) + " " + Num(p.rpy_rad[2]) +
               ") is not finite");
  }
  // A vehicle's parts lie within metres of each other; a kilometre is far
  // beyond any, and keeps the sums of the mass properties meaningful.
  constexpr double kMaxOffsetM = 1000.0;
  for (double x : p.xyz_m) {
    if (std::fabs(x) > kMaxOffsetM) {
      FailAt(path, line,
             owner + ": origin xyz (" + Num(p.xyz_m[0]) + " " + Num(p.xyz_m[1]) + " " +
                 Num(p.xyz_m[2]) + ") m; expected offsets within +/- 1000 m (check the units)");
    }
  }
}

// Throws unless the shape's dimensions are finite and > 0: a sphere's or
// cylinder's radius, a cylinder's length, a box's edges.
void CheckShape(const UrdfShape& s, const std::string& path, int line,
                const std::string& owner) {
  CheckPose(s.origin, path, line, owner);
  const UrdfGeometry& g = s.geometry;
  auto positive = [&](const char* what, double x) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      FailAt(path, line,
             owner + ": " + what + " " + Num(x) + " m; expected > 0");
    }
  };
  switch (g.type) {
    case UrdfGeometryType::kSphere:
      positive("sphere radius", g.radius_m);
      break;
    case UrdfGeometryType::kCylinder:
      positive("cylinder radius", g.radius_m);
      positive("cylinder length", g.length_m);
      break;
    case UrdfGeometryType::kBox:
      for (double x : g.size_m) positive("box size", x);
      break;
    case UrdfGeometryType::kMesh:
    case UrdfGeometryType::kNone:
      break;
  }
}

// Throws unless the link's inertial is physical: a finite origin; a finite
// mass >= 0 (0: a massless frame, whose inertia must then be zero); a finite
// inertia tensor that is positive definite for a mass > 0, whose diagonal
// satisfies the triangle inequalities I_xx + I_yy >= I_zz (and cyclic),
// which hold in any axes since I_xx + I_yy - I_zz = 2 sum m z^2 >= 0.
void CheckInertial(const UrdfLink& link, const std::string& path) {
  const UrdfInertial& i = link.inertial;
  const std::string owner = "link '" + link.name + "'";
  CheckPose(i.origin, path, link.line, owner + " <inertial>");
  if (!(i.mass_kg >= 0.0) || !std::isfinite(i.mass_kg)) {
    FailAt(path, link.line,
           owner + ": mass " + std::to_string(i.mass_kg) +
               " is invalid; expected >= 0");
  }
  const double e[6] = {i.ixx_kg_m2, i.ixy_kg_m2, i.ixz_kg_m2,
                       i.iyy_kg_m2, i.iyz_kg_m2, i.izz_kg_m2};
  const std::string tensor =
      "inertia (ixx " + Num(e[0]) + ", ixy " + Num(e[1]) + ", ixz " +
      Num(e[2]) + ", iyy " + Num(e[3]) + ", iyz " + Num(e[4]) + ", izz " +
      Num(e[5]) + ")";
  for (double x : e) {
    if (!std::isfinite(x)) FailAt(path, link.line, owner + ": " + tensor + " is not finite");
  }
  // A massless frame has no inertia: mass 0 beside a non-zero tensor is a
  // mass left out or mistyped, and would silently lighten the vehicle.
  if (i.mass_kg == 0.0 && std::any_of(std::begin(e), std::end(e), [](double x) { return x != 0.0; })) {
    FailAt(path, link.line,
           owner + ": mass 0 with " + tensor +
               "; expected a mass > 0 (a massless frame has a zero inertia)");
  }
  Eigen::Matrix3d I;
  I << e[0], e[1], e[2], e[1], e[3], e[4], e[2], e[4], e[5];
  const Eigen::Vector3d eig =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly)
          .eigenvalues();
  const double scale = std::max({std::fabs(eig[0]), std::fabs(eig[2]), 1e-300});
  const double tol = 1e-12 * scale;  // rounding of the eigen solver
  if (i.mass_kg > 0.0 ? !(eig[0] > tol) : !(eig[0] >= -tol)) {
    FailAt(path, link.line,
           owner + ": " + tensor + " is not positive " +
               (i.mass_kg > 0.0 ? "definite" : "semi-definite") +
               " (smallest eigenvalue " + Num(eig[0]) + ") for mass " +
               Num(i.mass_kg) + " kg");
  }
  const double d[3] = {e[0], e[3], e[5]};
  const char* names[3] = {"ixx", "iyy", "izz"};
  for (int k = 0; k < 3; ++k) {
    const double a = d[(k + 1) % 3], b = d[(k + 2) % 3], c = d[k];
    if (a + b < c - 1e-12 * (a + b + c)) {
      FailAt(path, link.line,
             owner + ": " + tensor + " breaks the triangle inequality " +
                 names[(k + 1) % 3] + " + " + names[(k + 2) % 3] +
                 " >= " + names[k]);
    }
  }
}

// Throws unless the joint's numbers are: a finite origin and axis and, for
// a <limit>, finite lower <= upper, a finite velocity >= 0 and a finite
// effort.
void CheckJoint(const UrdfJoint& j, const std::string& path) {
  const std::string owner = "joint '" + j.name + "'";
  CheckPose(j.origin, path, j.line, owner);
  if (!Finite(j.axis)) {
    FailAt(path, j.line, owner + ": axis (" + Num(j.axis[0]) + " " +
                             Num(j.axis[1]) + " " + Num(j.axis[2]) +
                             ") is not finite");
  }
  if (!j.has_limit) return;
  const UrdfJointLimit& l = j.limit;
  if (!std::isfinite(l.lower) || !std::isfinite(l.upper) ||
      !(l.lower <= l.upper)) {
    FailAt(path, j.line,
           owner + ": limit lower " + Num(l.lower) + ", upper " +
               Num(l.upper) + "; expected finite with lower <= upper");
  }
  if (!(l.velocity >= 0.0) || !std::isfinite(l.velocity)) {
    FailAt(path, j.line,
           owner + ": limit velocity " + Num(l.velocity) +
               "; expected finite and >= 0");
  }
  if (!std::isfinite(l.effort)) {
    FailAt(path, j.line,
           owner + ": limit effort " + Num(l.effort) + " is not finite");
  }
}

}  // namespace

UrdfVehicle DescribeUrdfVehicle(const UrdfTree& tree, const std::string& path) {
  // The tree as urdfdom builds it: links by name, each link's child joints
  // in joint-name order (urdfdom walks its name-sorted joint map).
  std::map<std::string, const UrdfLink*> links;
  for (const UrdfLink& l : tree.links) links.emplace(l.name, &l);
  std::map<std::string, const UrdfJoint*> joints_by_name;
  for (const UrdfJoint& j : tree.joints) joints_by_name.emplace(j.name, &j);
  std::map<std::string, std::vector<const UrdfJoint*>> child_joints;
  std::set<std::string> has_parent;
  for (const auto& [name, j] : joints_by_name) {
    if (links.count(j->parent) == 0 || links.count(j->child) == 0) {
      Fail(path, "joint '" + name + "' connects unknown links '" + j->parent +
                     "' and '" + j->child + "'");
    }
    child_joints[j->parent].push_back(j);
    has_parent.insert(j->child);
  }
  const UrdfLink* root = nullptr;
  for (const auto& [name, l] : links) {
    if (has_parent.count(name) != 0) continue;
    if (root != nullptr) {
      Fail(path, "two root links found: '" + root->name + "' and '" + name +
                     "'");
    }
    root = l;
  }
  if (root == nullptr) Fail(path, "the URDF has no root link");
  // The numbers of every link and joint, in name order.
  for (const auto& [name, l] : links) {
    if (l->has_inertial) CheckInertial(*l, path);
    for (const UrdfShape& c : l->collisions) {
      CheckShape(c, path, l->line, "link '" + name + "' <collision>");
    }
    for (const UrdfShape& vis : l->visuals) {
      CheckShape(vis, path, l->line, "link '" + name + "' <visual>");
    }
  }
  for (const auto& [name, j] : joints_by_name) CheckJoint(*j, path);

  UrdfVehicle v;
  v.name = tree.name;
  // Root-frame transform of every link, at zero joint positions.
  std::map<std::string, Eigen::Isometry3d> link_tf;
  std::map<std::string, bool> below_steer;  // link is downstream of a steer joint
  std::vector<const UrdfLink*> stack{root};
  link_tf[root->name] = Eigen::Isometry3d::Identity();
  below_steer[root->name] = false;

  std::vector<double> front_x, front_y, rear_x, rear_y;
  std::vector<std::string> rear_links, front_links;
  // Mass properties: per link mass, CG (root frame) and inertia (root axes).
  struct LinkMass {
    double m;
    Eigen::Vector3d c;
    Eigen::Matrix3d I;
  };
  std::vector<LinkMass> masses;
  double steer_max = -1.0, steer_rate = -1.0;

  while (!stack.empty()) {
    const UrdfLink* link = stack.back();
    stack.pop_back();
    if (link->has_inertial) {
      const UrdfInertial& inertial = link->inertial;
      v.mass_kg += inertial.mass_kg;
      const Eigen::Isometry3d it = link_tf[link->name] * ToIso(inertial.origin);
      Eigen::Matrix3d I;
      I << inertial.ixx_kg_m2, inertial.ixy_kg_m2, inertial.ixz_kg_m2,
          inertial.ixy_kg_m2, inertial.iyy_kg_m2, inertial.iyz_kg_m2,
          inertial.ixz_kg_m2, inertial.iyz_kg_m2, inertial.izz_kg_m2;
      masses.push_back(
          {inertial.mass_kg, it.translation(),
           it.linear() * I * it.linear().transpose()});
    }
    const Eigen::Isometry3d parent_tf = link_tf[link->name];
    const auto children = child_joints.find(link->name);
    if (children == child_joints.end()) continue;
    for (const UrdfJoint* j : children->second) {
      const Eigen::Isometry3d jt = parent_tf * ToIso(j->origin);
      const Eigen::Vector3d axis =
          jt.linear() * Eigen::Vector3d(j->axis[0], j->axis[1], j->axis[2]);
      bool steer = false;
      if (j->type == UrdfJointType::kRevolute && std::fabs(axis.z()) > 0.9) {
        steer = true;
        ++v.num_steer_joints;
        if (!j->has_limit) {
          Fail(path, "steering joint '" + j->name + "' has no <limit>");
        }
        const double lim =
            std::min(std::fabs(j->limit.lower), std::fabs(j->limit.upper));
        steer_max = steer_max < 0 ? lim : std::min(steer_max, lim);
        if (j->limit.velocity > 0.0) {
          steer_rate = steer_rate < 0 ? j->limit.velocity
                                      : std::min(steer_rate, j->limit.velocity);
        }
      }
      const bool wheel = (j->type == UrdfJointType::kContinuous ||
                          j->type == UrdfJointType::kRevolute) &&
                         std::fabs(axis.y()) > 0.9;
      const bool downstream = below_steer[link->name] || steer;
      const auto child = links.find(j->child);
      const UrdfLink* child_link = child == links.end() ? nullptr : child->second;
      if (wheel) {
        UrdfWheel w;
        w.joint = j->name;
        w.x_m = jt.translation().x();
        w.y_m = jt.translation().y();
        w.z_m = jt.translation().z();
        w.steered = downstream;
        w.radius_m = LinkRadius(child_link);
        v.wheels.push_back(w);
        if (downstream) {
          front_x.push_back(jt.translation().x());
          front_y.push_back(jt.translation().y());
          front_links.push_back(j->child);
          ++v.num_front_wheels;
        } else {
          rear_x.push_back(jt.translation().x());
          rear_y.push_back(jt.translation().y());
          rear_links.push_back(j->child);
          ++v.num_rear_wheels;
        }
      }
      link_tf[j->child] = jt;
      below_steer[j->child] = downstream;
      if (child_link != nullptr) stack.push_back(child_link);
    }
  }

  if (rear_x.empty()) {
    Fail(path, "found no unsteered wheel joint: expected continuous joints "
               "with a lateral axis (y) that are not below a steering joint");
  }
  auto mean = [](const std::vector<double>& a) {
    double s = 0.0;
    for (double x : a) s += x;
    return s / static_cast<double>(a.size());
  };
  v.rear_axle_x_m = mean(rear_x);
  if (v.num_steer_joints > 0) {
    if (front_x.empty()) {
      Fail(path, "found " + std::to_string(v.num_steer_joints) +
                     " steering joints but no wheel joint below them");
    }
    v.wheelbase_m = mean(front_x) - mean(rear_x);
    if (!(v.wheelbase_m > 0.0)) {
      Fail(path, "wheelbase from the wheel joints is " +
                     std::to_string(v.wheelbase_m) +
                     " m; expected > 0 (front wheels ahead of the rear ones)");
    }
    v.front_track_m = *std::max_element(front_y.begin(), front_y.end()) -
                      *std::min_element(front_y.begin(), front_y.end());
    for (const auto& w : v.wheels) {
      if (w.steered && w.radius_m > 0.0) {
        v.front_wheel_radius_m = w.radius_m;
        break;
      }
    }
  }
  v.track_m = *std::max_element(rear_y.begin(), rear_y.end()) -
              *std::min_element(rear_y.begin(), rear_y.end());
  const auto rear_wheel = links.find(rear_links.front());
  const double r =
      LinkRadius(rear_wheel == links.end() ? nullptr : rear_wheel->second);
  if (!(r > 0.0)) {
    Fail(path, "rear wheel link '" + rear_links.front() +
                   "' has no cylinder or sphere geometry with radius > 0");
  }
  v.rear_wheel_radius_m = r;
  if (!(v.mass_kg > 0.0)) {
    Fail(path, "total link mass is " + std::to_string(v.mass_kg) +
                   " kg; expected > 0 (give links <inertial><mass>)");
  }
  v.steer_max_rad = v.num_steer_joints > 0 ? steer_max : 0.0;
  if (v.num_steer_joints > 0 && !(v.steer_max_rad > 0.0)) {
    Fail(path, "steering joint limits give a steer limit of " +
                   std::to_string(steer_max) + " rad; expected > 0");
  }
  v.steer_rate_max_radps = steer_rate > 0.0 ? steer_rate : 0.0;

  // Combined CG and inertia about it.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& lm : masses) c += lm.m * lm.c;
  c /= v.mass_kg;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const auto& lm : masses) {
    const Eigen::Vector3d d = lm.c - c;
    I += lm.I + lm.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() -
                        d * d.transpose());
  }
  v.cg_x_m = c.x();
  v.cg_y_m = c.y();
  v.cg_z_m = c.z();
  v.yaw_inertia_kg_m2 = I(2, 2);
  v.roll_inertia_kg_m2 = I(0, 0);
  v.arms = DescribeUrdfArms(tree, path);
  v.body_shapes = DescribeUrdfBodyShapes(tree);
  return v;
}

// ===========================================================================
// The XML reader: text -> elements.

namespace {

struct XmlAttribute {
  std::string name;
  std::string value;
  int line = 0;
  int column = 0;
};

struct XmlElement {
  std::string name;
  int line = 0;
  int column = 0;
  std::vector<XmlAttribute> attributes;
  std::vector<XmlElement> children;

  const XmlAttribute* Attribute(std::string_view n) const {
    for (const XmlAttribute& a : attributes) {
      if (a.name == n) return &a;
    }
    return nullptr;
  }
  const XmlElement* FirstChild(std::string_view n) const {
    for (const XmlElement& c : children) {
      if (c.name == n) return &c;
    }
    return nullptr;
  }
};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool IsNameStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
         c == ':' || static_cast<unsigned char>(c) >= 0x80;
}

bool IsNameChar(char c) {
  return IsNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
}

// A recursive-descent reader over the whole text, tracking line and column.
class XmlReader {
 public:
  XmlReader(const std::string& text, const std::string& file)
      : text_(text), file_(file) {}

  // The document's one root element.
  XmlElement ReadDocument() {
    if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) Advance(3);  // UTF-8 BOM
    XmlElement root;
    bool have_root = false;
    for (;;) {
      SkipSpace();
      if (AtEnd()) break;
      if (!LookingAt("<")) {
        Error("text outside the root element");
      }
      if (SkipMarkup()) continue;
      if (have_root) Error("a second root element <" + PeekName() + ">");
      root = ReadElement();
      have_root = true;
    }
    if (!have_root) Error("no root element: the file holds no XML element");
    return root;
  }

 private:
  [[noreturn]] void Error(const std::string& what) const {
    ErrorAt(line_, column_, what);
  }
  [[noreturn]] void ErrorAt(int line, int column, const std::string& what) const {
    throw InputError(SourceLocation{file_, line, column}, "",
                     "malformed XML: " + what);
  }

  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  bool LookingAt(std::string_view s) const {
    return text_.compare(pos_, s.size(), s) == 0;
  }
  void Advance(std::size_t n = 1) {
    for (std::size_t i = 0; i < n && pos_ < text_.size(); ++i, ++pos_) {
      if (text_[pos_] == '\n') {
        ++line_;
        column_ = 1;
      } else {
        ++column_;
      }
    }
  }
  void SkipSpace() {
    while (!AtEnd() && IsSpace(Peek())) Advance();
  }
  // Skips up to and past `end`; `what` names the construct for the error.
  void SkipPast(std::string_view end, const std::string& what, int line,
                int column) {
    const std::size_t at = text_.find(end, pos_);
    if (at == std::string::npos) ErrorAt(line, column, what + " is not closed");
    Advance(at + end.size() - pos_);
  }
  std::string PeekName() const {
    std::size_t p = pos_ + 1;
    std::size_t q = p;
    while (q < text_.size() && IsNameChar(text_[q])) ++q;
    return text_.substr(p, q - p);
  }

  // At '<': skips a comment, a declaration or processing instruction and
  // returns true; rejects DOCTYPE and CDATA; returns false for an element.
  bool SkipMarkup() {
    const int line = line_, column = column_;
    if (LookingAt("<!--")) {
      Advance(4);
      SkipPast("-->", "comment", line, column);
      return true;
    }
    if (LookingAt("<?")) {
      Advance(2);
      SkipPast("?>", "processing instruction", line, column);
      return true;
    }
    if (LookingAt("<!DOCTYPE")) Error("DOCTYPE declarations are not supported");
    if (LookingAt("<![CDATA[")) Error("CDATA sections are not supported");
    if (LookingAt("<!")) Error("unsupported markup '<!'");
    return false;
  }

  std::string ReadName(const std::string& what) {
    if (!IsNameStart(Peek())) {
      Error(std::string("expected ") + what + (AtEnd() ? ", found the end of "
                                                         "the file"
                                                       : std::string(", found '") +
                                                             Peek() + "'"));
    }
    const std::size_t start = pos_;
    while (!AtEnd() && IsNameChar(Peek())) Advance();
    return text_.substr(start, pos_ - start);
  }

  // At '&' in an attribute value: appends the character it stands for.
  void ReadEntity(std::string* out) {
    const int line = line_, column = column_;
    const std::size_t semi = text_.find(';', pos_);
    if (semi == std::string::npos || semi - pos_ > 12) {
      ErrorAt(line, column, "'&' that does not start an entity reference "
                            "(write &amp;)");
    }
    const std::string name = text_.substr(pos_ + 1, semi - pos_ - 1);
    Advance(semi + 1 - pos_);
    if (name == "lt") {
      out->push_back('<');
    } else if (name == "gt") {
      out->push_back('>');
    } else if (name == "amp") {
      out->push_back('&');
    } else if (name == "quot") {
      out->push_back('"');
    } else if (name == "apos") {
      out->push_back('\'');
    } else if (name.size() > 1 && name[0] == '#') {
      const bool hex = name[1] == 'x';
      const char* first = name.data() + (hex ? 2 : 1);
      const char* last = name.data() + name.size();
      unsigned long code = 0;
      const auto [ptr, ec] = std::from_chars(first, last, code, hex ? 16 : 10);
      if (first == last || ec != std::errc() || ptr != last || code == 0 ||
          code > 0x10FFFF) {
        ErrorAt(line, column, "bad character reference '&" + name + ";'");
      }
      // UTF-8.
      if (code < 0x80) {
        out->push_back(static_cast<char>(code));
      } else if (code < 0x800) {
        out->push_back(static_cast<char>(0xC0 | (code >> 6)));
        out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
      } else if (code < 0x10000) {
        out->push_back(static_cast<char>(0xE0 | (code >> 12)));
        out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
        out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
      } else {
        out->push_back(static_cast<char>(0xF0 | (code >> 18)));
        out->push_back(static_cast<char>(0x80 | ((code >> 12) & 0x3F)));
        out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
        out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
      }
    } else {
      ErrorAt(line, column, "unknown entity reference '&" + name + ";'");
    }
  }

  static constexpr int kMaxDepth = kMaxUrdfXmlDepth;

  // At '<' of a start tag: the element, its attributes and its children,
  // through its end tag. `depth` is 1 for the root element.
  XmlElement ReadElement(int depth = 1) {
    XmlElement e;
    e.line = line_;
    e.column = column_;
    if (depth > kMaxDepth) {
      ErrorAt(e.line, e.column,
              "elements nested more than " + std::to_string(kMaxDepth) +
                  " deep; expected a URDF robot (a few levels: robot, link, "
                  "collision, geometry, shape)");
    }
    Advance();  // '<'
    e.name = ReadName("an element name after '<'");
    for (;;) {
      const bool spaced = IsSpace(Peek());
      SkipSpace();
      if (AtEnd()) {
        ErrorAt(e.line, e.column, "start tag <" + e.name + "> is not closed");
      }
      if (LookingAt("/>")) {
        Advance(2);
        return e;
      }
      if (Peek() == '>') {
        Advance();
        break;
      }
      if (!spaced) Error("expected a space, '>' or '/>' in <" + e.name + ">");
      XmlAttribute a;
      a.line = line_;
      a.column = column_;
      a.name = ReadName("an attribute name in <" + e.name + ">");
      SkipSpace();
      if (Peek() != '=') {
        Error("attribute '" + a.name + "' of <" + e.name +
              "> has no '=' and quoted value");
      }
      Advance();
      SkipSpace();
      const char quote = Peek();
      if (quote != '"' && quote != '\'') {
        Error("the value of attribute '" + a.name + "' of <" + e.name +
              "> is not in quotes");
      }
      Advance();
      a.line = line_;
      a.column = column_;
      for (;;) {
        if (AtEnd()) {
          ErrorAt(a.line, a.column, "the value of attribute '" + a.name +
                                        "' is not closed");
        }
        const char c = Peek();
        if (c == quote) {
          Advance();
          break;
        }
        if (c == '<') Error("'<' in the value of attribute '" + a.name + "'");
        if (c == '&') {
          ReadEntity(&a.value);
        } else {
          a.value.push_back(c);
          Advance();
        }
      }
      if (e.Attribute(a.name) != nullptr) {
        ErrorAt(a.line, a.column, "attribute '" + a.name + "' given twice in <" +
                                      e.name + ">");
      }
      e.attributes.push_back(std::move(a));
    }
    // Content: child elements, comments and ignored text, then the end tag.
    for (;;) {
      while (!AtEnd() && Peek() != '<') Advance();  // text is ignored
      if (AtEnd()) {
        ErrorAt(e.line, e.column, "element <" + e.name + "> is not closed");
      }
      if (LookingAt("</")) {
        const int line = line_, column = column_;
        Advance(2);
        const std::string name = ReadName("an element name after '</'");
        SkipSpace();
        if (Peek() != '>') Error("expected '>' to end </" + name + ">");
        Advance();
        if (name != e.name) {
          ErrorAt(line, column,
                  "end tag </" + name + "> does not match <" + e.name +
                      "> opened at line " + std::to_string(e.line));
        }
        return e;
      }
      if (SkipMarkup()) continue;
      e.children.push_back(ReadElement(depth + 1));
    }
  }

  const std::string& text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
};

// ===========================================================================
// Elements -> UrdfTree, reading what urdfdom reads.

class UrdfBuilder {
 public:
  explicit UrdfBuilder(const std::string& file) : file_(file) {}

  UrdfTree Build(const XmlElement& robot) {
    if (robot.name != "robot") {
      ErrorAt(robot, "", "the root element is <" + robot.name +
                             ">; expected <robot>");
    }
    UrdfTree tree;
    tree.name = Required(robot, "name");
    if (const XmlAttribute* version = robot.Attribute("version")) {
      CheckVersion(robot, *version);
    }
    std::map<std::string, int> link_lines, joint_lines;
    for (const XmlElement& c : robot.children) {
      if (c.name == "link") {
        UrdfLink link = ReadLink(c);
        const auto [it, fresh] = link_lines.emplace(link.name, c.line);
        if (!fresh) {
          ErrorAt(c, "link.name", "link '" + link.name +
                                      "' is defined twice (first at line " +
                                      std::to_string(it->second) + ")");
        }
        tree.links.push_back(std::move(link));
      }
    }
    if (tree.links.empty()) ErrorAt(robot, "", "the robot has no <link>");
    std::set<std::string> children;
    for (const XmlElement& c : robot.children) {
      if (c.name != "joint") continue;
      UrdfJoint joint = ReadJoint(c);
      const auto [it, fresh] = joint_lines.emplace(joint.name, c.line);
      if (!fresh) {
        ErrorAt(c, "joint.name", "joint '" + joint.name +
                                     "' is defined twice (first at line " +
                                     std::to_string(it->second) + ")");
      }
      for (const std::string* l : {&joint.parent, &joint.child}) {
        if (link_lines.count(*l) == 0) {
          ErrorAt(c, "", "joint '" + joint.name + "' names link '" + *l +
                             "', which is not defined");
        }
      }
      children.insert(joint.child);
      tree.joints.push_back(std::move(joint));
    }
    std::vector<const UrdfLink*> roots;
    for (const UrdfLink& l : tree.links) {
      if (children.count(l.name) == 0) roots.push_back(&l);
    }
    if (roots.empty()) {
      ErrorAt(robot, "", "no root link: every link is some joint's child");
    }
    if (roots.size() > 1) {
      ErrorAt(robot, "", "two root links (no joint's child): '" +
                             roots[0]->name + "' (line " +
                             std::to_string(roots[0]->line) + ") and '" +
                             roots[1]->name + "' (line " +
                             std::to_string(roots[1]->line) + ")");
    }
    return tree;
  }

 private:
  [[noreturn]] void ErrorAt(const XmlElement& e, const std::string& field,
                            const std::string& what) const {
    throw InputError(SourceLocation{file_, e.line, e.column}, field, what);
  }
  [[noreturn]] void ErrorAt(const XmlElement& e, const XmlAttribute& a,
                            const std::string& what) const {
    throw InputError(SourceLocation{file_, a.line, a.column},
                     e.name + "." + a.name, what);
  }

  const std::string& Required(const XmlElement& e, const std::string& name) {
    const XmlAttribute* a = e.Attribute(name);
    if (a == nullptr) {
      ErrorAt(e, e.name + "." + name,
              "<" + e.name + "> has no '" + name + "' attribute");
    }
    return a->value;
  }
  const XmlElement& RequiredChild(const XmlElement& e, const std::string& name,
                                  const std::string& context) {
    const XmlElement* c = e.FirstChild(name);
    if (c == nullptr) {
      ErrorAt(e, "", "<" + e.name + ">" + context + " has no <" + name + ">");
    }
    return *c;
  }

  // One finite decimal number filling the text (spaces around it aside);
  // converted with from_chars, correctly rounded like urdfdom's strtod.
  static bool ToNumber(std::string_view s, double* out) {
    while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
    if (s.size() > 1 && s[0] == '+' &&
        ((s[1] >= '0' && s[1] <= '9') || s[1] == '.')) {
      s.remove_prefix(1);
    }
    if (s.empty()) return false;
    double v = 0.0;
    const auto [ptr, ec] =
        std::from_chars(s.data(), s.data() + s.size(), v,
                        std::chars_format::general);
    if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) {
      return false;
    }
    *out = v;
    return true;
  }

  double Number(const XmlElement& e, const XmlAttribute& a,
                const std::string& context) {
    double v = 0.0;
    if (!ToNumber(a.value, &v)) {
      ErrorAt(e, a, "value '" + a.value + "'" + context +
                        " is not a finite number");
    }
    return v;
  }
  double RequiredNumber(const XmlElement& e, const std::string& name,
                        const std::string& context) {
    Required(e, name);
    return Number(e, *e.Attribute(name), context);
  }
  std::array<double, 3> Vector(const XmlElement& e, const XmlAttribute& a,
                               const std::string& context) {
    std::array<double, 3> v{0.0, 0.0, 0.0};
    std::size_t n = 0;
    const std::string& s = a.value;
    std::size_t i = 0;
    for (;;) {
      while (i < s.size() && IsSpace(s[i])) ++i;
      if (i == s.size()) break;
      std::size_t j = i;
      while (j < s.size() && !IsSpace(s[j])) ++j;
      double x = 0.0;
      if (n == 3 || !ToNumber(std::string_view(s).substr(i, j - i), &x)) {
        ErrorAt(e, a, "value '" + s + "'" + context +
                          " is not three finite numbers");
      }
      v[n++] = x;
      i = j;
    }
    if (n != 3) {
      ErrorAt(e, a, "value '" + s + "'" + context +
                        " is not three finite numbers");
    }
    return v;
  }

  void CheckVersion(const XmlElement& robot, const XmlAttribute& a) {
    const std::string& s = a.value;
    const std::size_t dot = s.find('.');
    auto digits = [](std::string_view d, unsigned long* out) {
      if (d.empty()) return false;
      const auto [ptr, ec] = std::from_chars(d.data(), d.data() + d.size(), *out);
      return ec == std::errc() && ptr == d.data() + d.size();
    };
    unsigned long major = 0, minor = 0;
    if (dot == std::string::npos ||
        !digits(std::string_view(s).substr(0, dot), &major) ||
        !digits(std::string_view(s).substr(dot + 1), &minor) || major != 1 ||
        minor != 0) {
      ErrorAt(robot, a, "URDF version '" + s + "' is not supported; expected "
                        "1.0");
    }
  }

  // An <origin> (or none: the identity).
  UrdfPose ReadPose(const XmlElement* origin, const std::string& context) {
    UrdfPose p;
    if (origin == nullptr) return p;
    if (const XmlAttribute* xyz = origin->Attribute("xyz")) {
      p.xyz_m = Vector(*origin, *xyz, context);
    }
    if (const XmlAttribute* rpy = origin->Attribute("rpy")) {
      p.rpy_rad = Vector(*origin, *rpy, context);
      p.quaternion_xyzw =
          UrdfQuaternionFromRpy(p.rpy_rad[0], p.rpy_rad[1], p.rpy_rad[2]);
    }
    return p;
  }

  UrdfShape ReadShape(const XmlElement& e, const std::string& context) {
    UrdfShape s;
    if (const XmlAttribute* name = e.Attribute("name")) s.name = name->value;
    s.origin = ReadPose(e.FirstChild("origin"), context);
    const XmlElement& g = RequiredChild(e, "geometry", context);
    if (g.children.empty()) {
      ErrorAt(g, "", "<geometry>" + context + " has no shape element");
    }
    const XmlElement& shape = g.children.front();
    UrdfGeometry& geo = s.geometry;
    if (shape.name == "sphere") {
      geo.type = UrdfGeometryType::kSphere;
      geo.radius_m = RequiredNumber(shape, "radius", context);
    } else if (shape.name == "box") {
      geo.type = UrdfGeometryType::kBox;
      Required(shape, "size");
      geo.size_m = Vector(shape, *shape.Attribute("size"), context);
    } else if (shape.name == "cylinder") {
      geo.type = UrdfGeometryType::kCylinder;
      Required(shape, "length");
      Required(shape, "radius");
      geo.length_m = RequiredNumber(shape, "length", context);
      geo.radius_m = RequiredNumber(shape, "radius", context);
    } else if (shape.name == "mesh") {
      geo.type = UrdfGeometryType::kMesh;
      geo.mesh_filename = Required(shape, "filename");
      if (const XmlAttribute* scale = shape.Attribute("scale")) {
        geo.mesh_scale = Vector(shape, *scale, context);
      }
    } else {
      ErrorAt(shape, "", "unknown geometry <" + shape.name + ">" + context +
                             "; expected sphere, box, cylinder or mesh");
    }
    return s;
  }

  UrdfLink ReadLink(const XmlElement& e) {
    UrdfLink link;
    link.line = e.line;
    link.name = Required(e, "name");
    const std::string context = " in link '" + link.name + "'";
    if (const XmlElement* in = e.FirstChild("inertial")) {
      link.has_inertial = true;
      UrdfInertial& i = link.inertial;
      i.origin = ReadPose(in->FirstChild("origin"), context);
      i.mass_kg =
          RequiredNumber(RequiredChild(*in, "mass", context), "value", context);
      const XmlElement& inertia = RequiredChild(*in, "inertia", context);
      for (const char* n : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
        Required(inertia, n);
      }
      i.ixx_kg_m2 = RequiredNumber(inertia, "ixx", context);
      i.ixy_kg_m2 = RequiredNumber(inertia, "ixy", context);
      i.ixz_kg_m2 = RequiredNumber(inertia, "ixz", context);
      i.iyy_kg_m2 = RequiredNumber(inertia, "iyy", context);
      i.iyz_kg_m2 = RequiredNumber(inertia, "iyz", context);
      i.izz_kg_m2 = RequiredNumber(inertia, "izz", context);
    }
    for (const XmlElement& c : e.children) {
      if (c.name == "visual") link.visuals.push_back(ReadShape(c, context));
      if (c.name == "collision") link.collisions.push_back(ReadShape(c, context));
    }
    return link;
  }

  UrdfJoint ReadJoint(const XmlElement& e) {
    UrdfJoint j;
    j.line = e.line;
    j.name = Required(e, "name");
    const std::string context = " in joint '" + j.name + "'";
    const std::string& type = Required(e, "type");
    static const std::pair<const char*, UrdfJointType> kTypes[] = {
        {"revolute", UrdfJointType::kRevolute},
        {"continuous", UrdfJointType::kContinuous},
        {"prismatic", UrdfJointType::kPrismatic},
        {"fixed", UrdfJointType::kFixed},
        {"floating", UrdfJointType::kFloating},
        {"planar", UrdfJointType::kPlanar}};
    for (const auto& [n, t] : kTypes) {
      if (type == n) j.type = t;
    }
    if (j.type == UrdfJointType::kUnknown) {
      ErrorAt(e, *e.Attribute("type"),
              "joint '" + j.name + "' has unknown type '" + type +
                  "'; expected revolute, continuous, prismatic, fixed, "
                  "floating or planar");
    }
    j.origin = ReadPose(e.FirstChild("origin"), context);
    j.parent = Required(RequiredChild(e, "parent", context), "link");
    j.child = Required(RequiredChild(e, "child", context), "link");
    if (j.type == UrdfJointType::kFixed || j.type == UrdfJointType::kFloating) {
      j.axis = {0.0, 0.0, 0.0};  // urdfdom reads no axis for these
    } else if (const XmlElement* axis = e.FirstChild("axis")) {
      j.axis = {0.0, 0.0, 0.0};  // urdfdom: <axis> without xyz is zero
      if (const XmlAttribute* xyz = axis->Attribute("xyz")) {
        j.axis = Vector(*axis, *xyz, context);
      }
    }
    if (const XmlElement* limit = e.FirstChild("limit")) {
      j.has_limit = true;
      if (const XmlAttribute* a = limit->Attribute("lower")) {
        j.limit.lower = Number(*limit, *a, context);
      }
      if (const XmlAttribute* a = limit->Attribute("upper")) {
        j.limit.upper = Number(*limit, *a, context);
      }
      Required(*limit, "effort");
      Required(*limit, "velocity");
      j.limit.effort = RequiredNumber(*limit, "effort", context);
      j.limit.velocity = RequiredNumber(*limit, "velocity", context);
    } else if (j.type == UrdfJointType::kRevolute ||
               j.type == UrdfJointType::kPrismatic) {
      ErrorAt(e, "", "joint '" + j.name + "' is " + type +
                         " but has no <limit>");
    }
    return j;
  }

  const std::string& file_;
};

}  // namespace

void CheckUrdfXmlDepth(const std::string& xml_text, const std::string& file) {
  // Start tags open a level and end tags close one; empty-element tags,
  // comments, CDATA sections, processing instructions and declarations do
  // neither. Quoted attribute values may hold '>' and are skipped whole.
  // Malformed text is left to the readers: this only bounds the nesting.
  const std::size_t n = xml_text.size();
  int depth = 0, line = 1, column = 1;
  std::size_t i = 0;
  auto step = [&] {
    if (xml_text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;  // in bytes, as the reader counts them
    }
    ++i;
  };
  auto skip_past = [&](const char* end) {
    const std::size_t len = std::char_traits<char>::length(end);
    while (i < n && xml_text.compare(i, len, end) != 0) step();
    for (std::size_t k = 0; k < len && i < n; ++k) step();
  };
  while (i < n) {
    if (xml_text[i] != '<') {
      step();
      continue;
    }
    if (xml_text.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml_text.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml_text.compare(i, 2, "<?") == 0) {
      skip_past("?>");
    } else if (xml_text.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (xml_text.compare(i, 2, "</") == 0) {
      --depth;
      skip_past(">");
    } else {
      const int tag_line = line, tag_column = column;
      bool empty = false;
      step();  // '<'
      while (i < n && xml_text[i] != '>') {
        if (xml_text[i] == '"' || xml_text[i] == '\'') {
          const char quote = xml_text[i];
          step();
          while (i < n && xml_text[i] != quote) step();
        }
        if (i < n) {
          empty = xml_text[i] == '/';
          step();
        }
      }
      if (i < n) step();  // '>'
      if (!empty && ++depth > kMaxUrdfXmlDepth) {
        throw InputError(SourceLocation{file, tag_line, tag_column}, "",
                         "malformed XML: elements nested more than " +
                             std::to_string(kMaxUrdfXmlDepth) +
                             " deep; expected a URDF robot (a few levels: "
                             "robot, link, collision, geometry, shape)");
      }
    }
  }
}

UrdfTree ParseUrdfXml(const std::string& xml_text, const std::string& file) {
  RequireUtf8(xml_text, file);
  const XmlElement root = XmlReader(xml_text, file).ReadDocument();
  return UrdfBuilder(file).Build(root);
}

UrdfVehicle ReadUrdfVehicle(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open the URDF file for reading");
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) Fail(path, "cannot read the URDF file");
  return DescribeUrdfVehicle(ParseUrdfXml(buf.str(), path), path);
}

}  // namespace furrow
