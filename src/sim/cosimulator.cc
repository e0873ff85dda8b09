#include "furrow/sim/cosimulator.h"

#include <cstdio>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

bool CoSimOptions::IsValid(std::string* error) const {
  if (duration_ns <= 0) {
    if (error != nullptr) {
      *error = "duration = " + std::to_string(ToSeconds(duration_ns)) +
               " s, expected > 0";
    }
    return false;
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
                "events; CVODE %ld steps, %ld rhs evals, %ld error-test "
                "fails, %ld convergence fails",
                RunStatusName(status), ToSeconds(end_time_ns), wall_time_s,
                realtime_factor(), instants, firings, input_changes,
                state_events, integrator.steps, integrator.rhs_evals,
                integrator.error_test_failures,
                integrator.nonlinear_conv_failures);
  std::string s = buf;
  if (!message.empty()) s += "; " + message;
  return s;
}

/// Adapts a Plant (with its held inputs) to CVODE's OdeSystem.
class CoSimulator::PlantOde final : public OdeSystem {
 public:
  explicit PlantOde(Plant& p) : p_(p) {}
  int num_states() const override { return p_.num_states(); }
  void Rhs(double t, const double* x, double* xdot) override {
    p_.Derivatives(t, x, xdot);
  }
  int num_roots() const override { return p_.num_roots(); }
  void Roots(double t, const double* x, double* g) override {
    p_.Roots(t, x, g);
  }

 private:
  Plant& p_;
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

StateEventHandler* CoSimulator::AddStateEventHandler(
    std::unique_ptr<StateEventHandler> handler) {
  if (handler == nullptr) throw ArgumentError("co-simulator: null handler");
  event_handlers_.push_back(std::move(handler));
  return event_handlers_.back().get();
}

RunSummary CoSimulator::Run() {
  if (ran_) throw ArgumentError("co-simulator: Run() may be called once");
  ran_ = true;
  RunSummary summary;
  const auto wall_start = std::chrono::steady_clock::now();

  PlantOde ode(*plant_);
  CvodeIntegrator integrator(ode, options_.integrator);
  std::vector<double> x0(static_cast<std::size_t>(plant_->num_states()));
  plant_->InitialState(x0.data());
  plant_->SetInputs(controlled_);
  integrator.Initialize(0.0, x0.data());

  std::vector<Firing> due;
  due.reserve(tasks_.size() + 1);
  const TimeNs t_end = options_.duration_ns;
  TimeNs t_ns = 0;
  PlantOutputs y;

  auto apply_inputs = [&](const Controlled& before) {
    if (!(controlled_ == before)) {
      plant_->SetInputs(controlled_);
      integrator.Reinitialize(integrator.time(), integrator.state());
      ++summary.input_changes;
    }
  };

  while (true) {
    TimeNs next = scheduler_.NextTime();
    if (next > t_end) next = t_end;
    if (ToSeconds(next) > integrator.time()) {
      const AdvanceStatus st = integrator.AdvanceTo(ToSeconds(next));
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
        for (int r = 0; r < static_cast<int>(roots.size()); ++r) {
          if (roots[r] == 0) continue;
          ++summary.state_events;
          for (auto& h : event_handlers_) {
            h->OnStateEvent(t_ns, r, roots[r], y, &monitored_);
          }
        }
        apply_inputs(before);
        continue;
      }
    }
    t_ns = next;
    if (scheduler_.NextTime() != t_ns) break;  // reached t_end, nothing due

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
          break;
        case Stage::kPublisher:
          observers_[ref.index]->Observe(snap);
          break;
      }
      ++summary.firings;
    }
    apply_inputs(before);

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
  summary.wall_time_s = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - wall_start)
                            .count();
  return summary;
}

}  // namespace furrow
