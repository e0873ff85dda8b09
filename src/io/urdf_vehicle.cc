#include "furrow/io/urdf_vehicle.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdint>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

#include "furrow/core/error.h"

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
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

Eigen::Isometry3d ToIso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
  t.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y,
                              p.rotation.z));
  return t;
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw InputError(SourceLocation{path, 0, 0}, "", what);
}

double GeometryRadius(const urdf::GeometrySharedPtr& g) {
  if (!g) return 0.0;
  if (g->type == urdf::Geometry::CYLINDER) {
    return static_cast<const urdf::Cylinder&>(*g).radius;
  }
  if (g->type == urdf::Geometry::SPHERE) {
    return static_cast<const urdf::Sphere&>(*g).radius;
  }
  return 0.0;
}

}  // namespace

namespace {

UrdfVehicle ParseUrdfVehicle(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open the URDF file for reading");
  std::stringstream buf;
  buf << in.rdbuf();

  urdf::ModelInterfaceSharedPtr model;
  CaptureHandler capture;
  {
    static std::mutex m;  // console_bridge's handler is process-global
    std::lock_guard<std::mutex> lock(m);
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    model = urdf::parseURDF(buf.str());
    console_bridge::useOutputHandler(previous);
  }
  if (!model) {
    Fail(path, "not a valid URDF model" +
                   (capture.text().empty() ? std::string()
                                           : ": " + capture.text()));
  }

  UrdfVehicle v;
  v.name = model->getName();
  // Root-frame transform of every link, at zero joint positions.
  std::map<std::string, Eigen::Isometry3d> link_tf;
  std::map<std::string, bool> below_steer;  // link is downstream of a steer joint
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) Fail(path, "the URDF has no root link");
  std::vector<urdf::LinkConstSharedPtr> stack{root};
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
    urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    if (link->inertial) {
      if (!(link->inertial->mass >= 0.0) || !std::isfinite(link->inertial->mass))
        Fail(path, "link '" + link->name + "': mass " +
                       std::to_string(link->inertial->mass) +
                       " is invalid; expected >= 0");
      v.mass_kg += link->inertial->mass;
      const Eigen::Isometry3d it = link_tf[link->name] * ToIso(link->inertial->origin);
      const auto& inertial = *link->inertial;
      Eigen::Matrix3d I;
      I << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy,
          inertial.iyz, inertial.ixz, inertial.iyz, inertial.izz;
      masses.push_back(
          {inertial.mass, it.translation(),
           it.linear() * I * it.linear().transpose()});
    }
    const Eigen::Isometry3d parent_tf = link_tf[link->name];
    for (const urdf::JointSharedPtr& j : link->child_joints) {
      const Eigen::Isometry3d jt =
          parent_tf * ToIso(j->parent_to_joint_origin_transform);
      const Eigen::Vector3d axis =
          jt.linear() * Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      bool steer = false;
      if (j->type == urdf::Joint::REVOLUTE && std::fabs(axis.z()) > 0.9) {
        steer = true;
        ++v.num_steer_joints;
        if (!j->limits) {
          Fail(path, "steering joint '" + j->name + "' has no <limit>");
        }
        const double lim =
            std::min(std::fabs(j->limits->lower), std::fabs(j->limits->upper));
        steer_max = steer_max < 0 ? lim : std::min(steer_max, lim);
        if (j->limits->velocity > 0.0) {
          steer_rate = steer_rate < 0 ? j->limits->velocity
                                      : std::min(steer_rate, j->limits->velocity);
        }
      }
      const bool wheel = (j->type == urdf::Joint::CONTINUOUS ||
                          j->type == urdf::Joint::REVOLUTE) &&
                         std::fabs(axis.y()) > 0.9;
      const bool downstream = below_steer[link->name] || steer;
      if (wheel) {
        UrdfWheel w;
        w.joint = j->name;
        w.x_m = jt.translation().x();
        w.y_m = jt.translation().y();
        w.z_m = jt.translation().z();
        w.steered = downstream;
        urdf::LinkConstSharedPtr wl = model->getLink(j->child_link_name);
        if (wl && wl->collision) w.radius_m = GeometryRadius(wl->collision->geometry);
        if (w.radius_m <= 0.0 && wl && wl->visual) {
          w.radius_m = GeometryRadius(wl->visual->geometry);
        }
        v.wheels.push_back(w);
        if (downstream) {
          front_x.push_back(jt.translation().x());
          front_y.push_back(jt.translation().y());
          front_links.push_back(j->child_link_name);
          ++v.num_front_wheels;
        } else {
          rear_x.push_back(jt.translation().x());
          rear_y.push_back(jt.translation().y());
          rear_links.push_back(j->child_link_name);
          ++v.num_rear_wheels;
        }
      }
      link_tf[j->child_link_name] = jt;
      below_steer[j->child_link_name] = downstream;
      urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
      if (child) stack.push_back(child);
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
  urdf::LinkConstSharedPtr wheel = model->getLink(rear_links.front());
  double r = 0.0;
  if (wheel && wheel->collision) r = GeometryRadius(wheel->collision->geometry);
  if (r <= 0.0 && wheel && wheel->visual) {
    r = GeometryRadius(wheel->visual->geometry);
  }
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
  return v;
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
