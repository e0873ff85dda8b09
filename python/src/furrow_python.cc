// furrow._core: the Python bindings over Furrow's public C++ API (pybind11).
// The package furrow (python/furrow/__init__.py) wraps these into its
// documented functions; this file only translates types and errors.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "furrow/control/mission_controller.h"
#include "furrow/control/path_trackers.h"
#include "furrow/control/route.h"
#include "furrow/core/error.h"
#include "furrow/core/time.h"
#include "furrow/dse/study.h"
#include "furrow/dse/task_pool.h"
#include "furrow/io/outputs.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/io/study_journal.h"
#include "furrow/io/study_loader.h"
#include "furrow/io/study_outputs.h"
#include "furrow/io/study_runner.h"
#include "furrow/plant/vehicle.h"
#include "furrow/sim/path_comparison.h"
#include "furrow/sim/scenario_runner.h"

namespace py = pybind11;

namespace {

using furrow::Controlled;

// The Python exception InputError is raised from (made in the module init).
py::object g_input_error;

[[noreturn]] void RaiseInputError(const furrow::InputError& e) {
  py::object err = g_input_error(std::string(e.what()));
  err.attr("file") = e.where().file;
  err.attr("line") = e.where().line;
  err.attr("column") = e.where().column;
  err.attr("field") = e.field();
  err.attr("problem") = e.problem();
  PyErr_SetObject(g_input_error.ptr(), err.ptr());
  throw py::error_already_set();
}

// Runs f, turning a located input error into furrow.InputError and a
// precondition violation into ValueError.
template <class F>
auto Translated(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const furrow::InputError& e) {
    RaiseInputError(e);
  } catch (const furrow::ArgumentError& e) {
    throw py::value_error(e.what());
  }
}

py::object JsonLoads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// A loaded scenario, immutable from Python.
struct PyScenario {
  std::shared_ptr<const furrow::LoadedScenario> loaded;
};

PyScenario LoadScenario(const std::string& path,
                        const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::vector<furrow::ScenarioOverride> o;
  for (const auto& [p, v] : overrides) o.push_back({p, v, "overrides['" + p + "']"});
  return Translated([&] {
    PyScenario s;
    s.loaded = std::make_shared<const furrow::LoadedScenario>(
        o.empty() ? furrow::LoadScenario(path) : furrow::LoadScenario(path, o));
    return s;
  });
}

// The trace as a dict of NumPy arrays (text columns as lists of str).
py::dict TraceDict(const furrow::ScenarioResult& r) {
  const furrow::TraceTable t = furrow::TraceAsColumns(r);
  py::dict d;
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    const char* name = t.columns[i].name;
    if (!t.texts[i].empty() || (t.numbers[i].empty() && !r.trace.empty())) {
      d[name] = py::cast(t.texts[i]);
    } else {
      py::array_t<double> a(static_cast<py::ssize_t>(t.numbers[i].size()));
      auto m = a.mutable_unchecked<1>();
      for (std::size_t k = 0; k < t.numbers[i].size(); ++k) m(static_cast<py::ssize_t>(k)) = t.numbers[i][k];
      d[name] = std::move(a);
    }
  }
  return d;
}

py::dict Run(const PyScenario& s) {
  // The GIL is taken back (the guard's destructor) before Translated
  // handles an exception, so it may build Python objects.
  const furrow::ScenarioResult r = Translated([&] {
    py::gil_scoped_release release;
    return furrow::RunScenario(s.loaded->scenario);
  });
  std::optional<furrow::PathComparison> validation;
  if (s.loaded->recorded_path && !r.trace.empty()) {
    validation = furrow::ComparePaths(r.trace, *s.loaded->recorded_path);
  }
  py::dict out;
  out["summary"] = JsonLoads(furrow::SummaryJson(*s.loaded, r, validation ? &*validation : nullptr));
  out["trace"] = TraceDict(r);
  const bool has_route = !s.loaded->scenario.mission.waypoints.empty() ||
                         !s.loaded->scenario.mission.route_elements.empty();
  out["columns"] = JsonLoads(furrow::ColumnsJson(r, has_route));
  return out;
}

py::object RunStudy(const std::string& path, const std::string& out_dir, int jobs, bool resume) {
  return Translated([&]() -> py::object {
    const furrow::LoadedStudy study = furrow::LoadStudy(path, furrow::StudyLoadOptions{});
    if (jobs < 0 || jobs > furrow::TaskPool::kMaxThreads) {
      throw py::value_error("jobs = " + std::to_string(jobs) + ": expected 1.." +
                            std::to_string(furrow::TaskPool::kMaxThreads) +
                            " (or 0 for all cores)");
    }
    std::vector<std::string> files;
    {
      py::gil_scoped_release release;
      furrow::StudyJournal journal(study, out_dir, resume);
      furrow::StudyOptions opt;
      opt.jobs = jobs > 0 ? jobs : furrow::TaskPool::DefaultThreads();
      opt.cache = &journal.cache();
      opt.observer = &journal;
      const furrow::StudyResult result = furrow::RunStudy(
          study.study,
          [&study](const furrow::RunRequest& r) { return furrow::RunStudyScenario(study, r); },
          opt);
      journal.Close();
      files = furrow::WriteStudyOutputs(study, result, out_dir);
    }
    py::dict d;
    d["files"] = py::cast(files);
    return d;
  });
}

// Controlled values by field name, for Python (both directions).
const std::vector<std::pair<const char*, double Controlled::*>>& ControlledFields() {
  static const std::vector<std::pair<const char*, double Controlled::*>> f = {
      {"speed_cmd_mps", &Controlled::speed_cmd_mps},
      {"steer_cmd_rad", &Controlled::steer_cmd_rad},
      {"left_speed_cmd_mps", &Controlled::left_speed_cmd_mps},
      {"right_speed_cmd_mps", &Controlled::right_speed_cmd_mps},
      {"dispense_rate_kgps", &Controlled::dispense_rate_kgps},
      {"drive_torque_cmd_nm", &Controlled::drive_torque_cmd_nm},
      {"arm_a_q1_cmd", &Controlled::arm_a_q1_cmd},
      {"arm_a_q2_cmd", &Controlled::arm_a_q2_cmd},
      {"arm_b_q1_cmd", &Controlled::arm_b_q1_cmd},
      {"arm_b_q2_cmd", &Controlled::arm_b_q2_cmd}};
  return f;
}

py::dict ControlledDict(const Controlled& c) {
  py::dict d;
  for (const auto& [name, member] : ControlledFields()) d[name] = c.*member;
  return d;
}

Controlled ControlledFrom(const py::dict& d) {
  Controlled c;
  for (const auto& item : d) {
    const std::string key = py::cast<std::string>(item.first);
    bool found = false;
    for (const auto& [name, member] : ControlledFields()) {
      if (key == name) {
        c.*member = py::cast<double>(item.second);
        found = true;
      }
    }
    if (!found) {
      std::string names;
      for (const auto& f : ControlledFields()) names += (names.empty() ? "" : ", ") + std::string(f.first);
      throw py::key_error("unknown controlled value '" + key + "' (expected one of: " + names + ")");
    }
  }
  return c;
}

// The scenario vehicle's plant model: its right-hand side for unit use.
class PyPlant {
 public:
  explicit PyPlant(const PyScenario& s)
      : scenario_(s.loaded), plant_(Translated([&] { return furrow::MakePlant(s.loaded->scenario.vehicle); })) {}
  int num_states() const { return plant_->num_states(); }
  py::array_t<double> InitialState() const {
    py::array_t<double> x(num_states());
    plant_->InitialState(x.mutable_data());
    return x;
  }
  void SetInputs(const py::dict& u) { plant_->SetInputs(ControlledFrom(u)); }
  py::array_t<double> Derivatives(double t_s, const py::array_t<double, py::array::c_style | py::array::forcecast>& x) const {
    Check(x);
    py::array_t<double> xdot(num_states());
    plant_->Derivatives(t_s, x.data(), xdot.mutable_data());
    return xdot;
  }
  py::dict Outputs(double t_s, const py::array_t<double, py::array::c_style | py::array::forcecast>& x) const {
    Check(x);
    furrow::PlantOutputs y;
    plant_->Outputs(t_s, x.data(), &y);
    py::dict d;
    d["x_m"] = y.x_m;
    d["y_m"] = y.y_m;
    d["yaw_rad"] = y.yaw_rad;
    d["speed_mps"] = y.speed_mps;
    d["lateral_speed_mps"] = y.lateral_speed_mps;
    d["steer_rad"] = y.steer_rad;
    d["yaw_rate_radps"] = y.yaw_rate_radps;
    d["roll_rad"] = y.roll_rad;
    d["distance_m"] = y.distance_m;
    d["mass_kg"] = y.mass_kg;
    d["payload_kg"] = y.payload_kg;
    return d;
  }

 private:
  void Check(const py::array_t<double, py::array::c_style | py::array::forcecast>& x) const {
    if (x.ndim() != 1 || x.shape(0) != num_states()) {
      throw py::value_error("state of shape (" + std::to_string(x.ndim() == 1 ? x.shape(0) : -1) +
                            ",): expected (" + std::to_string(num_states()) + ",), the plant's states");
    }
  }
  std::shared_ptr<const furrow::LoadedScenario> scenario_;
  std::unique_ptr<furrow::Plant> plant_;
};

// The scenario's mission controller, stepped by hand with pose samples.
class PyController {
 public:
  explicit PyController(const PyScenario& s)
      : scenario_(s.loaded),
        ctl_(Translated([&] { return std::make_unique<furrow::MissionController>(s.loaded->scenario.mission); })) {}
  py::dict Step(double t_s, const std::optional<std::tuple<double, double, double>>& pose) {
    const furrow::TimeNs t = furrow::FromSeconds(t_s);
    if (pose) {
      monitored_.pose.stamp_ns = t;
      monitored_.pose.valid = true;
      monitored_.pose.x_m = std::get<0>(*pose);
      monitored_.pose.y_m = std::get<1>(*pose);
      monitored_.pose.yaw_rad = std::get<2>(*pose);
    }
    ctl_->Step(t, monitored_, &controlled_);
    return ControlledDict(controlled_);
  }
  bool done() const { return ctl_->done(); }

 private:
  std::shared_ptr<const furrow::LoadedScenario> scenario_;
  std::unique_ptr<furrow::MissionController> ctl_;
  furrow::Monitored monitored_;
  Controlled controlled_;
};

// A path tracker on a polyline route.
class PyPathTracker {
 public:
  PyPathTracker(const std::string& method, const std::vector<std::pair<double, double>>& waypoints,
                const furrow::TrackerParams& params)
      : route_(std::make_unique<furrow::Route>(Translated([&] {
          std::vector<furrow::Vec2> w;
          for (const auto& [x, y] : waypoints) w.emplace_back(x, y);
          return furrow::Route::FromWaypoints(w);
        }))),
        tracker_(Translated([&] {
          return std::make_unique<furrow::PathTracker>(Method(method), params, *route_);
        })) {}
  double Steer(double x, double y, double yaw, double speed) {
    return tracker_->Steer(furrow::Pose2{x, y, yaw}, speed);
  }
  double lateral_error_m() const { return tracker_->projection().lateral_m; }

 private:
  static furrow::TrackerMethod Method(const std::string& m) {
    for (auto k : {furrow::TrackerMethod::kLateralError, furrow::TrackerMethod::kLineSegment,
                   furrow::TrackerMethod::kPurePursuit, furrow::TrackerMethod::kStanley,
                   furrow::TrackerMethod::kHeadingError}) {
      if (m == furrow::TrackerMethodName(k)) return k;
    }
    throw py::value_error("method '" + m +
                          "': expected lateral_error, line_segment, pure_pursuit, stanley or "
                          "heading_error");
  }
  std::unique_ptr<furrow::Route> route_;
  std::unique_ptr<furrow::PathTracker> tracker_;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "Furrow's C++ core (use the furrow package, not this module)";
  g_input_error = py::module_::import("furrow._errors").attr("InputError");

  py::class_<PyScenario>(m, "Scenario")
      .def_property_readonly("name", [](const PyScenario& s) { return s.loaded->scenario.name; })
      .def_property_readonly("path", [](const PyScenario& s) { return s.loaded->scenario_path; })
      .def_property_readonly("vehicle_path", [](const PyScenario& s) { return s.loaded->vehicle_path; })
      .def_property_readonly("duration_s",
                             [](const PyScenario& s) { return furrow::DurationSeconds(s.loaded->scenario.sim.duration_ns); })
      .def_property_readonly("design_parameters",
                             [](const PyScenario& s) {
                               py::dict d;
                               const furrow::DesignParameters p = s.loaded->scenario.design_parameters();
                               for (const auto& [k, v] : p.values()) d[py::str(k)] = v;
                               return d;
                             })
      .def_property_readonly("overrides", [](const PyScenario& s) {
        py::list l;
        for (const auto& o : s.loaded->overrides) l.append(py::make_tuple(o.path, o.yaml));
        return l;
      });

  m.def("load_scenario", &LoadScenario, py::arg("path"), py::arg("overrides"));
  m.def("run", &Run, py::arg("scenario"));
  m.def("run_study", &RunStudy, py::arg("path"), py::arg("out"), py::arg("jobs"), py::arg("resume"));

  py::class_<PyPlant>(m, "Plant")
      .def(py::init<const PyScenario&>())
      .def_property_readonly("num_states", &PyPlant::num_states)
      .def("initial_state", &PyPlant::InitialState)
      .def("set_inputs", &PyPlant::SetInputs)
      .def("derivatives", &PyPlant::Derivatives, py::arg("t_s"), py::arg("x"))
      .def("outputs", &PyPlant::Outputs, py::arg("t_s"), py::arg("x"));

  py::class_<PyController>(m, "Controller")
      .def(py::init<const PyScenario&>())
      .def("step", &PyController::Step, py::arg("t_s"), py::arg("pose") = py::none())
      .def_property_readonly("done", &PyController::done);

  py::class_<furrow::TrackerParams>(m, "TrackerParams")
      .def(py::init<>())
      .def_readwrite("lookahead_m", &furrow::TrackerParams::lookahead_m)
      .def_readwrite("lookahead_time_s", &furrow::TrackerParams::lookahead_time_s)
      .def_readwrite("lateral_gain_radpm", &furrow::TrackerParams::lateral_gain_radpm)
      .def_readwrite("heading_gain", &furrow::TrackerParams::heading_gain)
      .def_readwrite("stanley_gain", &furrow::TrackerParams::stanley_gain)
      .def_readwrite("stanley_softening_mps", &furrow::TrackerParams::stanley_softening_mps)
      .def_readwrite("wheelbase_m", &furrow::TrackerParams::wheelbase_m)
      .def_readwrite("steer_max_rad", &furrow::TrackerParams::steer_max_rad);

  py::class_<PyPathTracker>(m, "PathTracker")
      .def(py::init<const std::string&, const std::vector<std::pair<double, double>>&,
                    const furrow::TrackerParams&>())
      .def("steer", &PyPathTracker::Steer, py::arg("x_m"), py::arg("y_m"), py::arg("yaw_rad"),
           py::arg("speed_mps"))
      .def_property_readonly("lateral_error_m", &PyPathTracker::lateral_error_m);
}
