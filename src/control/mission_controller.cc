#include "furrow/control/mission_controller.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <string>
#include <utility>

#include "furrow/control/speed_control.h"
#include "furrow/core/error.h"

namespace furrow {

const char* ControllerKindName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kHeadingError: return "heading_error";
    case ControllerKind::kPlayback: return "playback";
    case ControllerKind::kEkfHeadingError: return "ekf_heading_error";
    case ControllerKind::kPathTracker: return "path_tracker";
  }
  return "unknown";
}

namespace {

const std::vector<HealthWarning>& NoWarnings() {
  static const std::vector<HealthWarning> none;
  return none;
}

Route MissionRoute(const MissionConfig& c) {
  if (!c.route_elements.empty()) return Route(c.route_elements);
  return Route::FromWaypoints(c.waypoints);
}

}  // namespace

class MissionController::Impl {
 public:
  virtual ~Impl() = default;
  virtual void Step(TimeNs t, const Monitored& m, Controlled* c) = 0;
  virtual bool done() const = 0;
  virtual void Hold(TimeNs) {}
  virtual void Report(MissionReport*) const {}
  virtual const EkfTrackerController* ekf() const { return nullptr; }
  virtual const FeedingSequencer* sequencer() const { return nullptr; }
  /// Every warning raised, in time order (nullptr: none).
  virtual const std::vector<HealthWarning>* warnings() const { return nullptr; }
};

namespace {

// Method 1 on the pose sensor.
class HeadingErrorMission final : public MissionController::Impl {
 public:
  explicit HeadingErrorMission(const MissionConfig& c)
      : tracker_(c.tracker, c.waypoints) {}
  void Step(TimeNs, const Monitored& m, Controlled* c) override {
    tracker_.Step(m, c);
  }
  bool done() const override { return tracker_.done(); }

 private:
  HeadingErrorTracker tracker_;
};

// Method 1 on the EKF estimate, with the feeding sequence if configured.
class EkfMission final : public MissionController::Impl {
 public:
  explicit EkfMission(const MissionConfig& c)
      : ctl_(c.localization, c.tracker, c.waypoints),
        initial_payload_kg_(c.localization.initial_payload_kg),
        radius_mode_(c.localization.radius_mode) {
    if (c.has_feeding) seq_ = std::make_unique<FeedingSequencer>(c.feeding);
  }
  void Step(TimeNs t, const Monitored& m, Controlled* c) override {
    if (seq_ == nullptr) {
      ctl_.Step(t, m, c);
      return;
    }
    // The controller's own payload bookkeeping: what it has dispensed.
    if (have_t_) dispensed_kg_ += last_rate_ * ToSeconds(t - last_t_);
    // An empty tank stays empty: the plant's outflow stops at 0 kg
    // (m' = -q min(1, m / eps)), so the booking does too.
    ctl_.set_payload_kg(std::max(0.0, initial_payload_kg_ - dispensed_kg_));
    Controlled tracked = *c;
    ctl_.Step(t, m, &tracked);
    seq_->Step(t, ctl_.estimate(), m.arm, tracked, c);
    MergeWarnings();
    last_rate_ = c->dispense_rate_kgps;
    last_t_ = t;
    have_t_ = true;
  }
  void Hold(TimeNs t) override {
    if (seq_ == nullptr) return;
    if (have_t_) dispensed_kg_ += last_rate_ * ToSeconds(t - last_t_);
    last_rate_ = 0.0;
    last_t_ = t;
    have_t_ = true;
    seq_->Hold(t);
  }
  bool done() const override {
    return ctl_.done() &&
           (seq_ == nullptr || seq_->phase() == FeedingPhase::kDone ||
            seq_->phase() == FeedingPhase::kApproach);
  }
  void Report(MissionReport* r) const override {
    r->has_estimate = true;
    r->estimate = ctl_.estimate();
    const auto& p = ctl_.ekf().covariance();
    r->var_x_m2 = p(0, 0);
    r->var_y_m2 = p(1, 1);
    r->var_yaw_rad2 = p(2, 2);
    r->cov_xy_m2 = p(0, 1);
    r->wheel_radius_m = ctl_.wheel_radius_m();
    r->wheel_radius_sigma_m = ctl_.radius_estimate().sigma_m;
    r->radius_passes = ctl_.radius_estimate().passes;
    r->radius_mode = radius_mode_;
    r->stats = ctl_.stats();
    if (seq_ != nullptr) {
      r->has_feeding = true;
      r->feeding_phase = seq_->phase();
      r->next_target = seq_->next_target();
    }
  }
  const EkfTrackerController* ekf() const override { return &ctl_; }
  const FeedingSequencer* sequencer() const override { return seq_.get(); }
  const std::vector<HealthWarning>* warnings() const override {
    return seq_ != nullptr ? &merged_ : &ctl_.warnings();
  }

 private:
  // The reader-health and the feeding warnings in time order (each list is
  // in time order; ties keep the reader's first). Rebuilt only when one
  // grew, which is rare.
  void MergeWarnings() {
    const auto& a = ctl_.warnings();
    const auto& b = seq_->warnings();
    if (a.size() + b.size() == merged_.size()) return;
    merged_.clear();
    std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(merged_),
               [](const HealthWarning& x, const HealthWarning& y) { return x.t_ns < y.t_ns; });
  }
  std::vector<HealthWarning> merged_;
  EkfTrackerController ctl_;
  std::unique_ptr<FeedingSequencer> seq_;
  double initial_payload_kg_ = 0.0, dispensed_kg_ = 0.0, last_rate_ = 0.0;
  TimeNs last_t_ = 0;
  bool have_t_ = false;
  RadiusMode radius_mode_;
};

// Route trackers, one per method, chosen by the element the vehicle is on.
class PathTrackerMission final : public MissionController::Impl {
 public:
  explicit PathTrackerMission(const MissionConfig& c)
      : route_(MissionRoute(c)), methods_(c.element_methods),
        default_(c.tracker_method), cruise_(c.tracker.cruise_speed_mps),
        tol_(c.tracker.goal_tolerance_m), period_(DurationSeconds(c.control_period_ns)),
        follower_(route_), ramp_(c.max_accel_mps2, c.max_accel_mps2) {
    std::string why;
    if (!c.tracker_params.IsValid(&why)) throw ArgumentError("tracker: " + why);
    if (!methods_.empty() && methods_.size() != route_.elements().size()) {
      throw ArgumentError("tracker methods given for " +
                          std::to_string(methods_.size()) + " of " +
                          std::to_string(route_.elements().size()) +
                          " elements");
    }
    for (int m = 0; m < kMethods; ++m) {
      trackers_.push_back(std::make_unique<PathTracker>(
          static_cast<TrackerMethod>(m), c.tracker_params, route_));
    }
  }
  void Step(TimeNs, const Monitored& m, Controlled* c) override {
    if (done_ || !m.pose.valid) {
      c->speed_cmd_mps = 0.0;
      c->steer_cmd_rad = 0.0;
      ramp_.Reset(0.0);
      return;
    }
    const Pose2 pose{m.pose.x_m, m.pose.y_m, m.pose.yaw_rad};
    const RouteProjection pr = follower_.Update(Vec2(pose.x_m, pose.y_m));
    const Vec2 end = route_.elements().back().stop;
    if (pr.s_m >= route_.length_m() - 1e-9 ||
        (pr.element + 1 == route_.elements().size() &&
         (Vec2(pose.x_m, pose.y_m) - end).norm() < tol_)) {
      done_ = true;
      c->speed_cmd_mps = 0.0;
      c->steer_cmd_rad = 0.0;
      return;
    }
    const TrackerMethod method =
        methods_.empty() ? default_ : methods_[pr.element];
    const double speed = ramp_.Step(cruise_, period_);
    double steer = 0.0;
    for (int k = 0; k < kMethods; ++k) {
      const double s =
          trackers_[static_cast<std::size_t>(k)]->Steer(pose, speed);
      if (k == static_cast<int>(method)) steer = s;
    }
    c->speed_cmd_mps = speed;
    c->steer_cmd_rad = steer;
  }
  bool done() const override { return done_; }
  void Hold(TimeNs) override { ramp_.Reset(0.0); }

 private:
  static constexpr int kMethods = 5;
  Route route_;
  std::vector<TrackerMethod> methods_;
  TrackerMethod default_;
  double cruise_, tol_, period_;
  RouteFollower follower_;
  SpeedRamp ramp_;
  std::vector<std::unique_ptr<PathTracker>> trackers_;
  bool done_ = false;
};

}  // namespace

MissionController::MissionController(const MissionConfig& c) : kind_(c.kind) {
  if (!(c.control_period_ns > 0)) {
    throw ArgumentError("control_period_s = " +
                        std::to_string(DurationSeconds(c.control_period_ns)) +
                        " s, expected > 0");
  }
  switch (c.kind) {
    case ControllerKind::kHeadingError:
      impl_ = std::make_unique<HeadingErrorMission>(c);
      break;
    case ControllerKind::kEkfHeadingError:
      impl_ = std::make_unique<EkfMission>(c);
      break;
    case ControllerKind::kPathTracker:
      impl_ = std::make_unique<PathTrackerMission>(c);
      break;
    case ControllerKind::kPlayback:
      throw ArgumentError(
          "controller type playback replays recorded commands (open loop); "
          "it is not a mission controller: expected heading_error, "
          "ekf_heading_error or path_tracker");
  }
}

MissionController::~MissionController() = default;

void MissionController::Step(TimeNs t_ns, const Monitored& m, Controlled* c) {
  impl_->Step(t_ns, m, c);
}

bool MissionController::done() const { return impl_->done(); }

void MissionController::Hold(TimeNs t_ns) { impl_->Hold(t_ns); }

MissionReport MissionController::report() const {
  MissionReport r;
  impl_->Report(&r);
  return r;
}

const std::vector<HealthWarning>& MissionController::warnings() const {
  const std::vector<HealthWarning>* w = impl_->warnings();
  return w != nullptr ? *w : NoWarnings();
}

const EkfTrackerController* MissionController::ekf() const {
  return impl_->ekf();
}

const FeedingSequencer* MissionController::sequencer() const {
  return impl_->sequencer();
}

void AddDesignParameters(const MissionConfig& c, DesignParameters* d) {
  if (c.kind == ControllerKind::kPathTracker) {
    d->Set("lookahead_m", c.tracker_params.lookahead_m);
    d->Set("lookahead_time_s", c.tracker_params.lookahead_time_s);
    d->Set("cruise_speed_mps", c.tracker.cruise_speed_mps);
    d->Set("control_period_s", DurationSeconds(c.control_period_ns));
  } else if (c.kind != ControllerKind::kPlayback) {
    d->Set("lookahead_m", c.tracker.lookahead_m);
    d->Set("heading_gain", c.tracker.heading_gain);
    d->Set("cruise_speed_mps", c.tracker.cruise_speed_mps);
    d->Set("control_period_s", DurationSeconds(c.control_period_ns));
  }
}

}  // namespace furrow
