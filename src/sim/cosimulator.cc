#include "furrow/sim/cosimulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool CoSimOptions::IsValid(std::string* error) const {
  if (steer_dead_time_ns < 0 || drive_dead_time_ns < 0) {
    return Invalid(error, "dead time = " +
                              std::to_string(ToSeconds(std::min(
                                  steer_dead_time_ns, drive_dead_time_ns))) +
                              " s, expected >= 0");
  }
  if (duration_ns <= 0) {
    return Invalid(error, "duration = " + std::to_string(ToSeconds(duration_ns)) +
                              " s, expected > 0");
  }
  if (!std::isfinite(realtime_factor) || realtime_factor < 0.0) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "realtime_factor = %g, expected a finite number >= 0 "
                  "(0: as fast as possible)",
                  realtime_factor);
    return Invalid(error, buf);
  }
  if (!std::isfinite(deadline_tolerance_s) || !(deadline_tolerance_s > 0.0) ||
      deadline_tolerance_s > 1e6) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "deadline_tolerance_s = %g, expected a finite number of "
                  "seconds in (0, 1e6]",
                  deadline_tolerance_s);
    return Invalid(error, buf);
  }
  return integrator.IsValid(error);
}

const char* RunStatusName(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kControllersDone: return "controllers_done";
    case RunStatus::kFailed: return "failed";
  }
  return "unknown";
}

std::string RunSummary::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "status %s, sim %.3f s, wall %.3f s (x%.1f real time), "
                "%ld instants, %ld firings, %ld input changes, %ld state "
                "events; integrator %ld steps, %ld rhs evals, %ld error-test "
                "fails, %ld convergence fails",
                RunStatusName(status), ToSeconds(end_time_ns), wall_time_s,
                realtime_factor(), instants, firings, input_changes,
                state_events, integrator.steps, integrator.rhs_evals,
                integrator.error_test_failures,
                integrator.nonlinear_conv_failures);
  std::string s = buf;
  if (pacing) s += "; pacing " + pacing->BriefReport();
  if (!message.empty()) s += "; " + message;
  return s;
}

/// Adapts a Plant (with its held inputs) and the sensor root sources to
/// the integrator's OdeSystem: the plant's roots first, then each source's.
class CoSimulator::PlantOde final : public OdeSystem {
 public:
  PlantOde(Plant& p, const std::vector<RootSource*>& sources)
      : p_(p), sources_(sources) {
    n_ = p_.num_roots();
    for (const RootSource* s : sources_) n_ += s->num_roots();
  }
  int num_states() const override { return p_.num_states(); }
  void Rhs(double t, const double* x, double* xdot) override {
    p_.Derivatives(t, x, xdot);
  }
  bool Jacobian(double t, const double* x, double* jac) override {
    return p_.Jacobian(t, x, jac);
  }
  // A plant's f(x, u) has no time of its own (Plant's contract): its inputs
  // are held between the instants where the integrator is restarted.
  bool autonomous() const override { return true; }
  int num_roots() const override { return n_; }
  void Roots(double t, const double* x, double* g) override {
    p_.Roots(t, x, g);
    int k = p_.num_roots();
    if (sources_.empty()) return;
    const Pose2 pose = p_.ReferencePose(x);
    for (const RootSource* s : sources_) {
      s->Roots(pose, g + k);
      k += s->num_roots();
    }
  }

 private:
  Plant& p_;
  const std::vector<RootSource*>& sources_;
  int n_ = 0;
};

CoSimulator::CoSimulator(std::unique_ptr<Plant> plant,
                         const CoSimOptions& options)
    : plant_(std::move(plant)), options_(options) {
  if (plant_ == nullptr) throw ArgumentError("co-simulator: null plant");
  std::string why;
  if (!options_.IsValid(&why)) throw ArgumentError("co-simulator: " + why);
}

CoSimulator::~CoSimulator() = default;

SensorTask* CoSimulator::AddSensor(std::string name,
                                   std::unique_ptr<SensorTask> task,
                                   TimeNs period_ns, TimeNs offset_ns,
                                   int priority) {
  if (task == nullptr) throw ArgumentError("co-simulator: null sensor " + name);
  scheduler_.AddPeriodic(std::move(name), period_ns, offset_ns, Stage::kSensor,
                         priority);
  tasks_.push_back({Stage::kSensor, static_cast<int>(sensors_.size())});
  sensors_.push_back(std::move(task));
  return sensors_.back().get();
}

ControllerTask* CoSimulator::AddController(std::string name,
                                           std::unique_ptr<ControllerTask> task,
                                           TimeNs period_ns, TimeNs offset_ns,
                                           int priority, Stage stage) {
  if (task == nullptr) {
    throw ArgumentError("co-simulator: null controller " + name);
  }
  if (stage != Stage::kController && stage != Stage::kEstimator) {
    throw ArgumentError("co-simulator: controller '" + name +
                        "' must be in the estimator or controller stage");
  }
  scheduler_.AddPeriodic(std::move(name), period_ns, offset_ns, stage,
                         priority);
  tasks_.push_back({stage, static_cast<int>(controllers_.size())});
  controllers_.push_back(std::move(task));
  return controllers_.back().get();
}

ControllerTask* CoSimulator::AddTimedController(
    std::string name, std::unique_ptr<ControllerTask> task,
    std::vector<TimeNs> times, int priority) {
  if (task == nullptr) {
    throw ArgumentError("co-simulator: null controller " + name);
  }
  scheduler_.AddTimeList(std::move(name), std::move(times), Stage::kController,
                         priority);
  tasks_.push_back({Stage::kController, static_cast<int>(controllers_.size())});
  controllers_.push_back(std::move(task));
  return controllers_.back().get();
}

ObserverTask* CoSimulator::AddObserver(std::string name,
                                       std::unique_ptr<ObserverTask> task,
                                       TimeNs period_ns, TimeNs offset_ns,
                                       int priority) {
  if (task == nullptr) {
    throw ArgumentError("co-simulator: null observer " + name);
  }
  scheduler_.AddPeriodic(std::move(name), period_ns, offset_ns,
                         Stage::kPublisher, priority);
  tasks_.push_back({Stage::kPublisher, static_cast<int>(observers_.size())});
  observers_.push_back(std::move(task));
  return observers_.back().get();
}

void CoSimulator::AddRootSource(RootSource* source) {
  if (source == nullptr) throw ArgumentError("co-simulator: null root source");
  root_sources_.push_back(source);
}

StateEventHandler* CoSimulator::AddStateEventHandler(
    std::unique_ptr<StateEventHandler> handler) {
  if (handler == nullptr) throw ArgumentError("co-simulator: null handler");
  event_handlers_.push_back(std::move(handler));
  return event_handlers_.back().get();
}

namespace {

// Commands on their way through an actuator's dead time: a fixed-capacity
// FIFO, allocated before the loop.
struct Pending {
  TimeNs time_ns;
  int group;  // 0 steer, 1 drive
  Controlled values;
};

class PendingQueue {
 public:
  explicit PendingQueue(std::size_t capacity) : buf_(capacity) {}
  bool empty() const { return size_ == 0; }
  const Pending& front() const { return buf_[head_]; }
  void pop() {
    head_ = (head_ + 1) % buf_.size();
    --size_;
  }
  bool push(const Pending& p) {
    if (size_ == buf_.size()) return false;
    buf_[(head_ + size_) % buf_.size()] = p;
    ++size_;
    return true;
  }

 private:
  std::vector<Pending> buf_;
  std::size_t head_ = 0, size_ = 0;
};

bool SteerDiffers(const Controlled& a, const Controlled& b) {
  return a.steer_cmd_rad != b.steer_cmd_rad;
}
bool DriveDiffers(const Controlled& a, const Controlled& b) {
  return a.speed_cmd_mps != b.speed_cmd_mps ||
         a.left_speed_cmd_mps != b.left_speed_cmd_mps ||
         a.right_speed_cmd_mps != b.right_speed_cmd_mps ||
         a.drive_torque_cmd_nm != b.drive_torque_cmd_nm;
}
void CopySteer(const Controlled& from, Controlled* to) {
  to->steer_cmd_rad = from.steer_cmd_rad;
}
void CopyDrive(const Controlled& from, Controlled* to) {
  to->speed_cmd_mps = from.speed_cmd_mps;
  to->left_speed_cmd_mps = from.left_speed_cmd_mps;
  to->right_speed_cmd_mps = from.right_speed_cmd_mps;
  to->drive_torque_cmd_nm = from.drive_torque_cmd_nm;
}

}  // namespace

RunSummary CoSimulator::Run() {
  if (ran_) throw ArgumentError("co-simulator: Run() may be called once");
  ran_ = true;
  RunSummary summary;
  const auto wall_start = std::chrono::steady_clock::now();

  PlantOde ode(*plant_, root_sources_);
  Integrator integrator(ode, options_.integrator);
  std::vector<double> x0(static_cast<std::size_t>(plant_->num_states()));
  plant_->InitialState(x0.data());
  plant_->UpdateModes(0.0, x0.data());
  applied_ = controlled_;
  plant_->SetInputsAt(0.0, applied_);
  integrator.Initialize(0.0, x0.data());

  std::vector<Firing> due;
  due.reserve(tasks_.size() + 1);
  // Room for 4096 command changes in flight through the dead times (a 1 s
  // dead time at 1 kHz control uses 2000); more ends the run with a message.
  constexpr std::size_t kPendingCapacity = 4096;
  // One FIFO per actuator group: each is in time order (a group's commands
  // all take the same dead time); the next delivery is the earlier front.
  PendingQueue pending_steer(options_.steer_dead_time_ns > 0 ? kPendingCapacity : 1);
  PendingQueue pending_drive(options_.drive_dead_time_ns > 0 ? kPendingCapacity : 1);
  bool overflow = false;
  const TimeNs t_end = options_.duration_ns;
  TimeNs t_ns = 0;
  PlantOutputs y;
  // Real-time pacing: built here (its statistics are fixed-size members),
  // started just before the loop.
  std::optional<RealtimePacer> pacer;
  if (options_.realtime_factor > 0.0) {
    PacerOptions po;
    po.realtime_factor = options_.realtime_factor;
    po.deadline_tolerance_s = options_.deadline_tolerance_s;
    pacer.emplace(po, pacer_clock_);
  }

  auto restart = [&]() {
    integrator.Reinitialize(integrator.time(), integrator.state());
  };
  // Route new commands through the dead times; returns true if the plant's
  // held inputs changed now.
  auto route_commands = [&](const Controlled& before) -> bool {
    if (controlled_ == before) return false;
    ++summary.input_changes;
    Controlled next = applied_;
    next.dispense_rate_kgps = controlled_.dispense_rate_kgps;
    next.arm_a_q1_cmd = controlled_.arm_a_q1_cmd;
    next.arm_a_q2_cmd = controlled_.arm_a_q2_cmd;
    next.arm_b_q1_cmd = controlled_.arm_b_q1_cmd;
    next.arm_b_q2_cmd = controlled_.arm_b_q2_cmd;
    if (SteerDiffers(controlled_, before)) {
      if (options_.steer_dead_time_ns == 0) {
        CopySteer(controlled_, &next);
      } else if (!pending_steer.push({t_ns + options_.steer_dead_time_ns, 0,
                                      controlled_})) {
        overflow = true;
      }
    }
    if (DriveDiffers(controlled_, before)) {
      if (options_.drive_dead_time_ns == 0) {
        CopyDrive(controlled_, &next);
      } else if (!pending_drive.push({t_ns + options_.drive_dead_time_ns, 1,
                                      controlled_})) {
        overflow = true;
      }
    }
    if (next == applied_) return false;
    applied_ = next;
    plant_->SetInputsAt(ToSeconds(t_ns), applied_);
    return true;
  };

  if (pacer) pacer->Start(0);
  while (true) {
    const TimeNs next_task = scheduler_.NextTime();
    // The next instant where the plant may change: a controller or
    // estimator firing (they write Controlled), a dead-time delivery, the
    // end. Sensor and observer instants before it only read the state, from
    // the integrator's dense output.
    TimeNs barrier = t_end;
    if (!pending_steer.empty()) barrier = std::min(barrier, pending_steer.front().time_ns);
    if (!pending_drive.empty()) barrier = std::min(barrier, pending_drive.front().time_ns);
    const TimeNs next = std::min(next_task, barrier);
    if (options_.interpolate_samples) {
      barrier = std::min(barrier, scheduler_.NextTimeOfStages(
                                      Stage::kEstimator, Stage::kController));
    } else {
      barrier = next;
    }
    if (ToSeconds(next) > integrator.time()) {
      const AdvanceStatus st =
          integrator.AdvanceTo(ToSeconds(next), ToSeconds(barrier));
      if (st == AdvanceStatus::kFailure) {
        summary.status = RunStatus::kFailed;
        char buf[96];
        std::snprintf(buf, sizeof(buf), "integrator failed at t = %.9g s: ",
                      integrator.time());
        summary.message = buf + integrator.error_message();
        t_ns = FromSeconds(integrator.time());
        break;
      }
      if (st == AdvanceStatus::kRoot) {
        TimeNs tr = FromSeconds(integrator.time());
        if (tr < t_ns) tr = t_ns;
        if (tr > next) tr = next;
        t_ns = tr;
        plant_->Outputs(integrator.time(), integrator.state(), &y);
        const Controlled before = controlled_;
        const auto& roots = integrator.roots();
        const int n_plant = plant_->num_roots();
        for (int r = 0; r < static_cast<int>(roots.size()); ++r) {
          if (roots[r] == 0) continue;
          ++summary.state_events;
          if (r < n_plant) {
            for (auto& h : event_handlers_) {
              h->OnStateEvent(t_ns, r, roots[r], y, &monitored_);
            }
            continue;
          }
          int k = r - n_plant;
          for (RootSource* src : root_sources_) {
            if (k < src->num_roots()) {
              src->OnRoot(t_ns, k, roots[r], y);
              break;
            }
            k -= src->num_roots();
          }
        }
        bool changed = plant_->UpdateModes(integrator.time(), integrator.state());
        changed = route_commands(before) || changed;
        if (changed) restart();
        continue;
      }
    }
    t_ns = next;

    // Commands whose dead time has elapsed reach the plant first.
    bool delivered = false;
    while (!pending_steer.empty() && pending_steer.front().time_ns <= t_ns) {
      CopySteer(pending_steer.front().values, &applied_);
      pending_steer.pop();
      delivered = true;
    }
    while (!pending_drive.empty() && pending_drive.front().time_ns <= t_ns) {
      CopyDrive(pending_drive.front().values, &applied_);
      pending_drive.pop();
      delivered = true;
    }
    if (delivered) {
      plant_->SetInputsAt(ToSeconds(t_ns), applied_);
      restart();
    }

    if (next_task != t_ns) {
      if (t_ns >= t_end) break;
      continue;  // a delivery instant only
    }

    // Hold the instant to its wall-clock deadline before its tasks run.
    if (pacer) pacer->WaitUntil(t_ns);
    plant_->Outputs(ToSeconds(t_ns), integrator.state(), &y);
    scheduler_.PopDue(&due);
    ++summary.instants;
    const Controlled before = controlled_;
    Snapshot snap{t_ns, &y, &monitored_, &controlled_};
    for (const Firing& f : due) {
      const TaskRef& ref = tasks_[static_cast<std::size_t>(f.id)];
      switch (ref.stage) {
        case Stage::kSensor:
          sensors_[ref.index]->Sample(t_ns, y, &monitored_);
          break;
        case Stage::kEstimator:
        case Stage::kController:
          controllers_[ref.index]->Step(t_ns, monitored_, &controlled_);
          ++summary.control_firings;
          break;
        case Stage::kPublisher:
          observers_[ref.index]->Observe(snap);
          break;
      }
      ++summary.firings;
    }
    if (route_commands(before)) restart();
    if (overflow) {
      summary.status = RunStatus::kFailed;
      summary.message = "more than 4096 command changes in flight through "
                        "the actuator dead times at t = " +
                        std::to_string(ToSeconds(t_ns)) + " s";
      break;
    }

    if (options_.stop_when_controllers_done && !controllers_.empty()) {
      bool all_done = true;
      for (const auto& c : controllers_) all_done = all_done && c->done();
      if (all_done) {
        summary.status = RunStatus::kControllersDone;
        break;
      }
    }
    if (t_ns >= t_end) break;
  }

  summary.end_time_ns = t_ns;
  summary.integrator = integrator.stats();
  if (pacer) summary.pacing = pacer->Stats();
  summary.wall_time_s = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - wall_start)
                            .count();
  return summary;
}

}  // namespace furrow
