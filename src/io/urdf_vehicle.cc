#include "furrow/io/urdf_vehicle.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/core/utf8.h"

namespace furrow {
namespace {

// Collects urdfdom's console messages so they go into our error instead of
// straight to stderr.
class CaptureHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level,
           const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors_.empty()) errors_ += "; ";
      errors_ += text;
    }
  }
  /// Every warning and error, "; "-separated.
  const std::string& text() const { return text_; }
  /// The errors only: a parse failure, even if urdfdom went on.
  const std::string& errors() const { return errors_; }

 private:
  std::string text_;
  std::string errors_;
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw InputError(SourceLocation{path, 0, 0}, "", what);
}

// urdfdom keeps an origin's rotation as a quaternion only: that quaternion
// is copied as is (it is what the math uses); rpy is recovered from it.
UrdfPose ToPose(const urdf::Pose& p) {
  UrdfPose q;
  q.xyz_m = {p.position.x, p.position.y, p.position.z};
  q.quaternion_xyzw = {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w};
  p.rotation.getRPY(q.rpy_rad[0], q.rpy_rad[1], q.rpy_rad[2]);
  return q;
}

UrdfGeometry ToGeometry(const urdf::GeometrySharedPtr& g) {
  UrdfGeometry out;
  if (!g) return out;
  switch (g->type) {
    case urdf::Geometry::SPHERE:
      out.type = UrdfGeometryType::kSphere;
      out.radius_m = static_cast<const urdf::Sphere&>(*g).radius;
      break;
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(*g).dim;
      out.type = UrdfGeometryType::kBox;
      out.size_m = {d.x, d.y, d.z};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      out.type = UrdfGeometryType::kCylinder;
      out.radius_m = c.radius;
      out.length_m = c.length;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      out.type = UrdfGeometryType::kMesh;
      out.mesh_filename = m.filename;
      out.mesh_scale = {m.scale.x, m.scale.y, m.scale.z};
      break;
    }
  }
  return out;
}

template <typename Shape>
UrdfShape ToShape(const Shape& s) {
  UrdfShape out;
  out.name = s.name;
  out.origin = ToPose(s.origin);
  out.geometry = ToGeometry(s.geometry);
  return out;
}

UrdfJointType ToJointType(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return UrdfJointType::kRevolute;
    case urdf::Joint::CONTINUOUS: return UrdfJointType::kContinuous;
    case urdf::Joint::PRISMATIC: return UrdfJointType::kPrismatic;
    case urdf::Joint::FLOATING: return UrdfJointType::kFloating;
    case urdf::Joint::PLANAR: return UrdfJointType::kPlanar;
    case urdf::Joint::FIXED: return UrdfJointType::kFixed;
    default: return UrdfJointType::kUnknown;
  }
}

// urdfdom's model as plain data, for DescribeUrdfVehicle.
UrdfTree ToTree(const urdf::ModelInterface& model) {
  UrdfTree tree;
  tree.name = model.getName();
  for (const auto& [name, link] : model.links_) {
    UrdfLink l;
    l.name = link->name;
    if (link->inertial) {
      const urdf::Inertial& i = *link->inertial;
      l.has_inertial = true;
      l.inertial.origin = ToPose(i.origin);
      l.inertial.mass_kg = i.mass;
      l.inertial.ixx_kg_m2 = i.ixx;
      l.inertial.ixy_kg_m2 = i.ixy;
      l.inertial.ixz_kg_m2 = i.ixz;
      l.inertial.iyy_kg_m2 = i.iyy;
      l.inertial.iyz_kg_m2 = i.iyz;
      l.inertial.izz_kg_m2 = i.izz;
    }
    for (const auto& c : link->collision_array) {
      if (c) l.collisions.push_back(ToShape(*c));
    }
    for (const auto& vis : link->visual_array) {
      if (vis) l.visuals.push_back(ToShape(*vis));
    }
    tree.links.push_back(std::move(l));
  }
  for (const auto& [name, joint] : model.joints_) {
    UrdfJoint j;
    j.name = joint->name;
    j.type = ToJointType(joint->type);
    j.parent = joint->parent_link_name;
    j.child = joint->child_link_name;
    j.origin = ToPose(joint->parent_to_joint_origin_transform);
    j.axis = {joint->axis.x, joint->axis.y, joint->axis.z};
    if (joint->limits) {
      j.has_limit = true;
      j.limit.lower = joint->limits->lower;
      j.limit.upper = joint->limits->upper;
      j.limit.velocity = joint->limits->velocity;
      j.limit.effort = joint->limits->effort;
    }
    tree.joints.push_back(std::move(j));
  }
  return tree;
}

// Parses with urdfdom (its messages go into the error), checks the text
// with ParseUrdfXml and describes the model.
UrdfVehicle ParseUrdfVehicle(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open the URDF file for reading");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  RequireUtf8(text, path);
  CheckUrdfXmlDepth(text, path);  // before urdfdom's recursive TinyXML

  urdf::ModelInterfaceSharedPtr model;
  CaptureHandler capture;
  {
    static std::mutex m;  // console_bridge's handler is process-global
    std::lock_guard<std::mutex> lock(m);
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    model = urdf::parseURDF(text);
    console_bridge::useOutputHandler(previous);
  }
  if (!model || !capture.errors().empty()) {
    // A value our strict reader rejects (an attribute error, which names
    // the element, the attribute and its line) says more than urdfdom's
    // message; any other fault it finds is added to urdfdom's for its line.
    std::string located;
    try {
      ParseUrdfXml(text, path);
    } catch (const InputError& e) {
      if (!e.field().empty()) throw;
      located = e.what();
    }
    // Without a model: urdfdom's warnings too; with one (urdfdom logged an
    // error and went on, e.g. dropping an inertial): its errors.
    std::string why = model ? capture.errors() : capture.text();
    if (!located.empty()) why += (why.empty() ? "" : "; ") + located;
    Fail(path, std::string(model ? "urdfdom could not parse the URDF"
                                 : "not a valid URDF model") +
                   (why.empty() ? std::string() : ": " + why));
  }
  // urdfdom reads numbers leniently (a decimal comma, a trailing word);
  // ParseUrdfXml reads the same file strictly and throws at the value's
  // line. Its tree gives the lines of links and joints for the range
  // checks of DescribeUrdfVehicle; the numbers stay urdfdom's.
  const UrdfTree strict = ParseUrdfXml(text, path);
  std::map<std::string, int> link_lines, joint_lines;
  for (const UrdfLink& l : strict.links) link_lines.emplace(l.name, l.line);
  for (const UrdfJoint& j : strict.joints) joint_lines.emplace(j.name, j.line);
  UrdfTree tree = ToTree(*model);
  for (UrdfLink& l : tree.links) {
    const auto it = link_lines.find(l.name);
    if (it != link_lines.end()) l.line = it->second;
  }
  for (UrdfJoint& j : tree.joints) {
    const auto it = joint_lines.find(j.name);
    if (it != joint_lines.end()) j.line = it->second;
  }
  return DescribeUrdfVehicle(tree, path);
}

}  // namespace

// Parsed vehicles by file, for a study's thousands of runs of one vehicle:
// keyed by the path and the file's size and modification time, so an
// edited file is parsed again. The value is plain data, copied out.
UrdfVehicle LoadUrdfVehicle(const std::string& path) {
  struct Key {
    std::string path;
    std::uintmax_t size;
    std::filesystem::file_time_type mtime;
    bool operator==(const Key& o) const {
      return path == o.path && size == o.size && mtime == o.mtime;
    }
  };
  static std::mutex mutex;
  static std::vector<std::pair<Key, UrdfVehicle>> cache;
  std::error_code ec1, ec2;
  const std::uintmax_t size = std::filesystem::file_size(path, ec1);
  const auto mtime = std::filesystem::last_write_time(path, ec2);
  if (ec1 || ec2) return ParseUrdfVehicle(path);  // its errors name the file
  const Key key{path, size, mtime};
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [k, v] : cache) {
      if (k == key) return v;
    }
  }
  UrdfVehicle v = ParseUrdfVehicle(path);
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 32) cache.clear();
  cache.emplace_back(key, v);
  return v;
}

}  // namespace furrow
