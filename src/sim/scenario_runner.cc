#include "furrow/sim/scenario_runner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

class PoseSensorTask final : public SensorTask {
 public:
  PoseSensorTask(const PoseSensorParams& p, std::uint64_t seed)
      : sensor_(p, seed) {}
  void Sample(TimeNs t_ns, const PlantOutputs& truth, Monitored* m) override {
    sensor_.Sample(t_ns, truth, &m->pose);
  }

 private:
  PoseSensor sensor_;
};

// Writes the k-th recorded command at the k-th recorded instant.
class PlaybackTask final : public ControllerTask {
 public:
  explicit PlaybackTask(const CommandPlayback& p) : p_(p) {}
  void Step(TimeNs, const Monitored&, Controlled* c) override {
    if (k_ < p_.commands.size()) *c = p_.commands[k_++];
  }

 private:
  const CommandPlayback& p_;
  std::size_t k_ = 0;
};

// The scenario's MissionController, in process.
class InProcessMission final : public MissionTask {
 public:
  explicit InProcessMission(const MissionConfig& c) : ctl_(c) {
    report_ = ctl_.report();
  }
  void Step(TimeNs t, const Monitored& m, Controlled* c) override {
    ctl_.Step(t, m, c);
    report_ = ctl_.report();
  }
  bool done() const override { return ctl_.done(); }
  const MissionReport& report() const override { return report_; }
  const std::vector<HealthWarning>& warnings() const override {
    return ctl_.warnings();
  }

 private:
  MissionController ctl_;
  MissionReport report_;
};

// A task the caller owns, stepped through this forwarder.
class BorrowedTask final : public ControllerTask {
 public:
  explicit BorrowedTask(ControllerTask* task) : task_(task) {}
  void Step(TimeNs t, const Monitored& m, Controlled* c) override {
    task_->Step(t, m, c);
  }
  bool done() const override { return task_->done(); }

 private:
  ControllerTask* task_;
};

// The odometry radius against the true rear rolling radius (mean of the
// two rear wheels), from the third dual-tag pass on; there also the share
// of samples with |error| <= 2 x the sigma the controller reports.
class RadiusRecorder final : public ObserverTask {
 public:
  explicit RadiusRecorder(const MissionTask* task) : task_(task) {}
  void Observe(const Snapshot& s) override {
    const double truth = 0.5 * (s.truth->wheel_radius_m[kRearLeft] +
                                s.truth->wheel_radius_m[kRearRight]);
    if (!std::isfinite(truth)) return;
    const MissionReport& c = task_->report();
    const double e = c.wheel_radius_m - truth;
    ++n_all_;
    sum2_all_ += e * e;
    if (c.radius_passes >= 3) {
      ++n_;
      sum2_ += e * e;
      if (std::fabs(e) <= 2.0 * c.wheel_radius_sigma_m) ++inside_2sigma_;
    }
    last_truth_ = truth;
    last_used_ = c.wheel_radius_m;
    if (first_truth_ == 0.0) first_truth_ = truth;
  }
  WheelRadiusStats stats() const {
    WheelRadiusStats w;
    w.rms_error_m = n_all_ > 0 ? std::sqrt(sum2_all_ / static_cast<double>(n_all_)) : 0.0;
    w.rms_error_after_3_tags_m =
        n_ > 0 ? std::sqrt(sum2_ / static_cast<double>(n_)) : std::numeric_limits<double>::quiet_NaN();
    w.coverage_2sigma = n_ > 0 ? static_cast<double>(inside_2sigma_) / static_cast<double>(n_)
                               : std::numeric_limits<double>::quiet_NaN();
    w.samples_after_3_tags = n_;
    w.final_true_m = last_truth_;
    w.initial_true_m = first_truth_;
    w.final_used_m = last_used_;
    w.passes = task_->report().radius_passes;
    w.final_sigma_m = task_->report().wheel_radius_sigma_m;
    return w;
  }

 private:
  const MissionTask* task_;
  long n_ = 0, n_all_ = 0, inside_2sigma_ = 0;
  double sum2_ = 0.0, sum2_all_ = 0.0, last_truth_ = 0.0, last_used_ = 0.0,
         first_truth_ = 0.0;
};

// Where the fodder lands (the true outlet: the fixed outlet offset, or the
// forward kinematics of the true joint positions), per portion, and the
// feeding's times.
class FeedingRecorder final : public ObserverTask {
 public:
  FeedingRecorder(const Scenario& sc, const MissionTask* task, TimeNs period_ns)
      : sc_(sc), task_(task), geometry_(sc.mission.feeding),
        period_(DurationSeconds(period_ns)),
        mass_(sc.mission.feeding.targets.size(), 0.0), moment_(sc.mission.feeding.targets.size(), 0.0) {
    const FeedingParams& f = sc.mission.feeding;
    for (std::size_t a = 0; a < f.arms.size(); ++a) row_arm_[static_cast<std::size_t>(ArmRow(f.arms[a]))] = static_cast<int>(a);
  }
  void Observe(const Snapshot& s) override {
    const PlantOutputs& y = *s.truth;
    // The outlet is mounted on the chassis point (fixed in the body).
    const Pose2 truth{y.chassis_x_m, y.chassis_y_m, y.yaw_rad};
    const MissionReport& rep = task_->report();
    const double t = ToSeconds(s.t_ns);
    if (rep.has_feeding) {
      if (rep.feeding_phase != FeedingPhase::kApproach && std::isnan(t_deploy_)) t_deploy_ = t;
      if (rep.feeding_phase == FeedingPhase::kFeeding && std::isnan(t_feed_)) t_feed_ = t;
      if (rep.feeding_phase == FeedingPhase::kDone && std::isnan(t_done_)) t_done_ = t;
    }
    // The portions' flow: the command less any bulk discharge.
    double q = s.controlled->dispense_rate_kgps;
    if (rep.has_feeding && rep.feeding_phase == FeedingPhase::kFeeding) {
      q -= sc_.mission.feeding.bulk_rate_kgps;
    }
    if (q > 1e-12 && rep.has_feeding && !mass_.empty()) {
      std::size_t k = rep.next_target;
      if (k >= mass_.size()) k = mass_.size() - 1;
      // The flow over the coming period, landing as the outlet moves.
      const double m = q * period_;
      const double s0 = OutletS(truth, y, k) + 0.5 * y.speed_mps * period_;
      mass_[k] += m;
      moment_[k] += m * s0;
    }
  }
  FeedingMetrics metrics(int collisions) const {
    FeedingMetrics f;
    f.b_tot = static_cast<int>(mass_.size());
    for (std::size_t i = 0; i < mass_.size(); ++i) {
      f.landed_kg += mass_[i];
      const FeedingTarget& tg = sc_.mission.feeding.targets[i];
      f.landing_row.push_back(tg.row);
      f.target_s_m.push_back(tg.centre_s_m);
      f.landed_portion_kg.push_back(mass_[i]);
      f.portion_kg.push_back(tg.portion_kg);
      if (mass_[i] <= 0.0) {
        f.landing_error_m.push_back(std::numeric_limits<double>::quiet_NaN());
        f.landed_s_m.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      const double err = moment_[i] / mass_[i] - tg.centre_s_m;
      f.landed_s_m.push_back(moment_[i] / mass_[i]);
      f.landing_error_m.push_back(err);
      f.max_placement_error_m = std::max(f.max_placement_error_m, std::fabs(err));
      if (std::fabs(err) <= sc_.feeding_check.tolerance_m &&
          mass_[i] >= 0.99 * tg.portion_kg) {
        ++f.b_suc;
      }
    }
    f.tolerance_m = sc_.feeding_check.tolerance_m;
    f.cost = f.b_tot > 0 ? -static_cast<double>(f.b_suc) * f.b_suc / f.b_tot : 0.0;
    f.collisions = collisions;
    if (!std::isnan(t_deploy_) && !std::isnan(t_done_)) {
      f.feeding_time_s = t_done_ - t_deploy_;
      if (f.b_tot > 0) f.feeding_time_per_cage_s = f.feeding_time_s / f.b_tot;
    }
    if (!std::isnan(t_deploy_) && !std::isnan(t_feed_)) f.deploy_time_s = t_feed_ - t_deploy_;
    return f;
  }

 private:
  double OutletS(const Pose2& truth, const PlantOutputs& y, std::size_t k) const {
    const FeedingParams& f = sc_.mission.feeding;
    if (f.arms.empty()) return geometry_.OutletS(truth);
    const int a = row_arm_[static_cast<std::size_t>(f.targets[k].row)];
    const auto ai = static_cast<std::size_t>(a);
    const ArmPositions q(y.arm_q[2 * ai], y.arm_q[2 * ai + 1]);
    const Vec2 o = ArmOutletXY(f.arms[ai], f.arm_mount, q, truth);
    return (o - f.row_origin).dot(Vec2(std::cos(f.row_angle_rad), std::sin(f.row_angle_rad)));
  }

  const Scenario& sc_;
  const MissionTask* task_;
  FeedingSequencer geometry_;  // for the fixed outlet's row coordinate only
  double period_;
  std::vector<double> mass_, moment_;
  std::array<int, 2> row_arm_{-1, -1};
  double t_deploy_ = std::numeric_limits<double>::quiet_NaN();
  double t_feed_ = std::numeric_limits<double>::quiet_NaN();
  double t_done_ = std::numeric_limits<double>::quiet_NaN();
};

// The collision checks (CollisionMetrics).
class CollisionRecorder final : public ObserverTask {
 public:
  CollisionRecorder(const Scenario& sc, const MissionTask* task, std::size_t rows)
      : world_(WorldObstacles(sc.world)),
        robot_(sc.vehicle.body_shapes, sc.vehicle.arms, ArmMountOf(sc.vehicle)),
        task_(task) {
    thinnest_ = std::numeric_limits<double>::infinity();
    for (const CollisionShape& o : world_.objects()) {
      const double t = o.kind == CollisionShape::Kind::kBox ? o.size.minCoeff() : 2.0 * o.size.x();
      thinnest_ = std::min(thinnest_, t);
    }
    trace_.reserve(rows);
    in_contact_.assign(robot_.size() * world_.objects().size(), false);
  }
  void Observe(const Snapshot& s) override {
    const PlantOutputs& y = *s.truth;
    robot_.Place(Pose2{y.chassis_x_m, y.chassis_y_m, y.yaw_rad}, y.arm_q, &now_);
    const double t = ToSeconds(s.t_ns);
    ++m_.checks;
    const CollisionCheck c = world_.Check(now_, first_arm());
    // A sweep over the interval before, where a shape moved far enough to
    // pass through the thinnest object unseen.
    if (have_prev_) {
      double moved = 0.0;
      for (std::size_t i = 0; i < now_.size(); ++i) {
        moved = std::max(moved, (now_[i].pose.translation() - prev_[i].pose.translation()).norm());
        // A rotating shape's far end moves by up to angle * radius.
        const Eigen::AngleAxisd turn(prev_[i].pose.linear().transpose() * now_[i].pose.linear());
        moved = std::max(moved, std::fabs(turn.angle()) * 0.5 * now_[i].size.norm());
      }
      if (moved > 0.5 * thinnest_ && prev_clear_ && c.contacts.empty()) {
        ++m_.sweeps;
        // Enough instants that no shape moves more than half the thinnest
        // object between two (at most 1000; clamped as a double first, so a
        // diverging run cannot overflow the int).
        const int steps = static_cast<int>(std::min(1000.0, 2.0 + std::ceil(2.0 * moved / thinnest_)));
        const CollisionSweep sw = world_.Sweep(prev_, now_, steps);
        if (sw.contact) {
          ++m_.contacts;
          m_.max_penetration_m = std::max(m_.max_penetration_m, sw.max_depth_m);
          if (std::isnan(m_.first_contact_t_s)) {
            m_.first_contact_t_s = prev_t_ + sw.time_fraction * (t - prev_t_);
            m_.first_contact_link = now_[sw.robot].name;
            m_.first_contact_object = world_.objects()[sw.object].name;
          }
        }
      }
    }
    std::vector<bool> touching(in_contact_.size(), false);
    const std::size_t no = world_.objects().size();
    for (const CollisionContact& k : c.contacts) {
      const std::size_t idx = k.robot * no + k.object;
      touching[idx] = true;
      m_.max_penetration_m = std::max(m_.max_penetration_m, k.depth_m);
      if (!in_contact_[idx]) {
        ++m_.contacts;
        if (std::isnan(m_.first_contact_t_s)) {
          m_.first_contact_t_s = t;
          m_.first_contact_link = now_[k.robot].name;
          m_.first_contact_object = world_.objects()[k.object].name;
        }
      }
    }
    in_contact_.swap(touching);
    if (c.clearance_m < m_.min_clearance_m) {
      m_.min_clearance_m = c.clearance_m;
      m_.min_clearance_t_s = t;
      m_.min_clearance_link = now_[c.clearance_robot].name;
      m_.min_clearance_object = world_.objects()[c.clearance_object].name;
    }
    m_.min_arm_clearance_m = std::min(m_.min_arm_clearance_m, c.arm_clearance_m);
    trace_.push_back({m_.contacts, c.clearance_m, c.max_depth_m(), y.arm_q});
    const MissionReport& rep = task_ != nullptr ? task_->report() : no_report_;
    if (rep.has_feeding && rep.feeding_phase == FeedingPhase::kFeeding && feeding_pose_.empty()) {
      feeding_pose_ = now_;
      feeding_t_ = t;
    }
    prev_.swap(now_);
    prev_t_ = t;
    have_prev_ = true;
    prev_clear_ = c.contacts.empty();
  }
  const CollisionMetrics& metrics() const { return m_; }
  /// Moves the trace out, as the tracking recorder's is.
  std::vector<CollisionTraceRow> TakeTrace() { return std::move(trace_); }
  const std::vector<CollisionShape>& feeding_pose() const { return feeding_pose_; }
  double feeding_t() const { return feeding_t_; }
  const std::vector<CollisionShape>& objects() const { return world_.objects(); }

 private:
  std::size_t first_arm() const {
    std::size_t i = 0;
    while (i < robot_.size() && !robot_.IsArm(i)) ++i;
    return i;
  }
  CollisionWorld world_;
  RobotShapes robot_;
  const MissionTask* task_;
  MissionReport no_report_;
  double thinnest_ = 0.0;
  CollisionMetrics m_;
  std::vector<CollisionShape> now_, prev_, feeding_pose_;
  std::vector<bool> in_contact_;
  std::vector<CollisionTraceRow> trace_;
  double prev_t_ = 0.0, feeding_t_ = std::numeric_limits<double>::quiet_NaN();
  bool have_prev_ = false, prev_clear_ = true;
};

// The arms' joint encoders: the true joint positions, every control period.
class ArmEncoderTask final : public SensorTask {
 public:
  void Sample(TimeNs t, const PlantOutputs& y, Monitored* m) override {
    m->arm.stamp_ns = t;
    m->arm.valid = true;
    m->arm.seq = ++seq_;
    m->arm.arm_a_q1 = y.arm_q[0];
    m->arm.arm_a_q2 = y.arm_q[1];
    m->arm.arm_b_q1 = y.arm_q[2];
    m->arm.arm_b_q2 = y.arm_q[3];
  }

 private:
  long seq_ = 0;
};

// Sensor adapters: each model polled at its own period.
template <typename Model, typename Field>
class PollTask final : public SensorTask {
 public:
  PollTask(Model* model, Field Monitored::*field) : model_(model), field_(field) {}
  void Sample(TimeNs t, const PlantOutputs& y, Monitored* m) override {
    model_->Poll(t, y, &(m->*field_));
  }

 private:
  Model* model_;
  Field Monitored::*field_;
};

class TagReaderRoots final : public RootSource {
 public:
  explicit TagReaderRoots(TagReaders* r) : r_(r) {}
  int num_roots() const override { return r_->num_roots(); }
  void Roots(const Pose2& pose, double* g) const override { r_->Roots(pose, g); }
  void OnRoot(TimeNs t, int index, int direction, const PlantOutputs& y) override {
    r_->OnCrossing(t, index, direction, y);
  }

 private:
  TagReaders* r_;
};

class TagReaderPoll final : public SensorTask {
 public:
  TagReaderPoll(TagReaders* r, int reader) : r_(r), reader_(reader) {}
  void Sample(TimeNs t, const PlantOutputs&, Monitored* m) override {
    r_->Poll(reader_, t, &m->tags);
  }

 private:
  TagReaders* r_;
  int reader_;
};

// The mission controller's report at every log instant, for the trace.
class MissionReportRecorder final : public ObserverTask {
 public:
  MissionReportRecorder(const MissionTask* task, std::size_t rows) : task_(task) {
    trace_.reserve(rows);
  }
  void Observe(const Snapshot&) override { trace_.push_back(task_->report()); }
  /// Moves the reports out, or none when no row has an estimate or a
  /// feeding phase.
  std::vector<MissionReport> TakeTrace() {
    for (const MissionReport& r : trace_) {
      if (r.has_estimate || r.has_feeding) return std::move(trace_);
    }
    return {};
  }

 private:
  const MissionTask* task_;
  std::vector<MissionReport> trace_;
};

class LocalizationRecorder final : public ObserverTask {
 public:
  explicit LocalizationRecorder(const MissionTask* task) : task_(task) {}
  void Observe(const Snapshot& s) override {
    const Pose2 e = task_->report().estimate;
    const double d = std::hypot(e.x_m - s.truth->x_m, e.y_m - s.truth->y_m);
    ++st_.samples;
    sum_ += d;
    sum2_ += d * d;
    st_.max_m = std::max(st_.max_m, d);
    st_.yaw_max_rad =
        std::max(st_.yaw_max_rad, std::fabs(WrapToPi(e.yaw_rad - s.truth->yaw_rad)));
  }
  LocalizationStats stats() const {
    LocalizationStats o = st_;
    if (o.samples > 0) {
      o.mean_m = sum_ / static_cast<double>(o.samples);
      o.rms_m = std::sqrt(sum2_ / static_cast<double>(o.samples));
    }
    o.ekf = task_->report().stats;
    return o;
  }

 private:
  const MissionTask* task_;
  LocalizationStats st_;
  double sum_ = 0.0, sum2_ = 0.0;
};

// Coverage of the implement (at the reference point) over the field.
class CoverageRecorder final : public ObserverTask {
 public:
  CoverageRecorder(const Scenario& sc, const Route& route)
      : meter_(Field{sc.coverage.field, sc.coverage.holes}, sc.coverage.working_width_m,
               std::max(sc.coverage.working_width_m / 10.0, 0.005)),
        follower_(route), working_(sc.coverage.element_working) {}
  void Observe(const Snapshot& s) override {
    const Vec2 p(s.truth->x_m, s.truth->y_m);
    const RouteProjection pr = follower_.Update(p);
    const bool working = pr.element < working_.size() && working_[pr.element];
    meter_.Add(ToSeconds(s.t_ns), p, static_cast<int>(pr.element), working);
  }
  CoverageMetrics metrics() const { return meter_.metrics(); }
  CoverageGrid grid() const { return meter_.grid(); }

 private:
  CoverageMeter meter_;
  RouteFollower follower_;
  std::vector<bool> working_;
};

// A period of the scenario: > 0 ns.
TimeNs CheckedPeriod(TimeNs ns, const char* what) {
  if (!(ns > 0)) {
    throw ArgumentError(std::string(what) + " = " +
                        std::to_string(DurationSeconds(ns)) +
                        " s, expected > 0");
  }
  return ns;
}

void CheckPlayback(const CommandPlayback& p) {
  if (p.times_ns.empty() || p.times_ns.size() != p.commands.size()) {
    throw ArgumentError("playback: " + std::to_string(p.times_ns.size()) +
                        " times for " + std::to_string(p.commands.size()) +
                        " commands; expected the same number, at least one");
  }
}

// The scenario's simulation options (duration, integrator, stop rule and
// real-time pacing, passed through as given) with the vehicle's dead times.
CoSimOptions SimOptions(const Scenario& sc) {
  CoSimOptions o = sc.sim;
  o.steer_dead_time_ns = sc.vehicle.steer_dead_time_ns;
  o.drive_dead_time_ns = sc.vehicle.drive_dead_time_ns;
  return o;
}

}  // namespace

DesignParameters Scenario::design_parameters() const {
  DesignParameters d;
  AddVehicleDesignParameters(vehicle, &d);
  AddDesignParameters(mission, &d);
  d.Set("pose_period_s", DurationSeconds(sensors.pose.period_ns));
  return d;
}

Route ScenarioRoute(const Scenario& sc) {
  if (!sc.mission.route_elements.empty()) return Route(sc.mission.route_elements);
  return Route::FromWaypoints(sc.mission.waypoints);
}

namespace {

// Runs `check`; an ArgumentError it throws becomes a ScenarioCheckError of
// `part`.
template <class Check>
void InPart(ScenarioPart part, Check&& check) {
  try {
    check();
  } catch (const ScenarioCheckError&) {
    throw;
  } catch (const ArgumentError& e) {
    throw ScenarioCheckError(part, e.what());
  }
}

}  // namespace

void CheckScenario(const Scenario& sc) {
  using P = ScenarioPart;
  InPart(P::kController, [&] { CheckedPeriod(sc.mission.control_period_ns, "control_period_s"); });
  InPart(P::kSimulation, [&] { CheckedPeriod(sc.log_period_ns, "log_period_s"); });
  InPart(P::kPoseSensor, [&] {
    CheckedPeriod(sc.sensors.pose.period_ns, "pose period_s");
    const PoseSensor sensor(sc.sensors.pose, 0);
  });
  InPart(P::kVehicle, [&] {
    std::string why;
    if (!sc.vehicle.IsValid(&why)) throw ArgumentError("vehicle: " + why);
    MakePlant(sc.vehicle);
  });
  if (sc.mission.kind == ControllerKind::kPlayback) {
    InPart(P::kPlayback, [&] { CheckPlayback(sc.playback); });
    if (!sc.mission.waypoints.empty() || !sc.mission.route_elements.empty()) {
      InPart(P::kRoute, [&] { ScenarioRoute(sc); });
    }
  } else {
    InPart(P::kRoute, [&] {
      const Route route = ScenarioRoute(sc);
      if (!sc.coverage.field.empty() &&
          (sc.coverage.field.size() < 3 || !(sc.coverage.working_width_m > 0.0))) {
        throw ArgumentError("coverage: needs a field of 3 or more corners and a working width > 0");
      }
      if (sc.mission.kind == ControllerKind::kPathTracker &&
          !sc.mission.element_methods.empty() &&
          sc.mission.element_methods.size() != route.elements().size()) {
        throw ArgumentError("tracker methods given for " +
                            std::to_string(sc.mission.element_methods.size()) + " of " +
                            std::to_string(route.elements().size()) + " elements");
      }
    });
    InPart(P::kController, [&] {
      if (sc.mission.kind == ControllerKind::kPathTracker) {
        std::string tw;
        if (!sc.mission.tracker_params.IsValid(&tw)) throw ArgumentError("tracker: " + tw);
      } else {
        const HeadingErrorTracker tracker(sc.mission.tracker, sc.mission.waypoints);
      }
      if (sc.mission.kind == ControllerKind::kEkfHeadingError) {
        if (!sc.sensors.has_encoders || !sc.sensors.has_imu) {
          throw ArgumentError("the EKF controller needs wheel encoders and an IMU");
        }
        const EkfLocalizer check(sc.mission.localization.ekf);
      }
      // The controller RunScenario runs, with every check of its parts
      // (route manager, feeding sequence, wheel-radius estimator).
      MakeInProcessMission(sc);
    });
  }
  InPart(P::kSimulation, [&] {
    std::string why;
    if (!SimOptions(sc).IsValid(&why)) throw ArgumentError("simulation: " + why);
  });
  const SensorSuite& ss = sc.sensors;
  if (ss.has_gnss) InPart(P::kGnss, [&] { GnssSensor(ss.gnss, 0); });
  if (ss.has_imu) InPart(P::kImu, [&] { ImuSensor(ss.imu, 0); });
  if (ss.has_encoders) InPart(P::kEncoders, [&] { WheelEncoders{ss.encoders}; });
  if (!ss.tag_readers.empty()) {
    InPart(P::kTagReaders, [&] { TagReaders(ss.tag_readers, sc.world.tags, 0); });
  }
  if (ss.has_vision) InPart(P::kVision, [&] { VisionSensor(ss.vision, sc.world, 0); });
  if (ss.has_radius_estimator) {
    InPart(P::kRadiusEstimator, [&] {
      VisionRadiusEstimator(ss.radius_estimator, sc.world, ss.vision.mount_offset_m, 0);
    });
  }
}

std::unique_ptr<MissionTask> MakeInProcessMission(const Scenario& sc) {
  return std::make_unique<InProcessMission>(sc.mission);
}

ScenarioResult RunScenario(const Scenario& sc,
                           std::vector<ExtraObserver> extra,
                           MissionTask* mission) {
  CheckScenario(sc);
  std::optional<Route> route;
  if (!sc.mission.waypoints.empty() || !sc.mission.route_elements.empty()) {
    route.emplace(ScenarioRoute(sc));
  }
  const TimeNs control_ns = sc.mission.control_period_ns;
  const TimeNs log_ns = sc.log_period_ns;
  const TimeNs pose_ns = sc.sensors.pose.period_ns;

  CoSimulator sim(MakePlant(sc.vehicle), SimOptions(sc));
  sim.AddSensor("pose_sensor",
                std::make_unique<PoseSensorTask>(sc.sensors.pose,
                                                 DeriveSeed(sc.seed, 1)),
                pose_ns);
  // Further sensors: models owned here, polled by adapter tasks.
  const SensorSuite& ss = sc.sensors;
  std::unique_ptr<GnssSensor> gnss;
  std::unique_ptr<ImuSensor> imu;
  std::unique_ptr<WheelEncoders> enc;
  std::unique_ptr<TagReaders> readers;
  std::unique_ptr<TagReaderRoots> reader_roots;
  std::unique_ptr<VisionSensor> vision;
  if (ss.has_gnss) {
    gnss = std::make_unique<GnssSensor>(ss.gnss, DeriveSeed(sc.seed, 2));
    sim.AddSensor("gnss",
                  std::make_unique<PollTask<GnssSensor, GnssMeasurement>>(
                      gnss.get(), &Monitored::gnss),
                  ss.gnss.timing.period_ns);
  }
  if (ss.has_imu) {
    imu = std::make_unique<ImuSensor>(ss.imu, DeriveSeed(sc.seed, 3));
    sim.AddSensor("imu",
                  std::make_unique<PollTask<ImuSensor, ImuMeasurement>>(
                      imu.get(), &Monitored::imu),
                  ss.imu.timing.period_ns);
  }
  if (ss.has_encoders) {
    enc = std::make_unique<WheelEncoders>(ss.encoders, DeriveSeed(sc.seed, 6));
    sim.AddSensor("encoders",
                  std::make_unique<PollTask<WheelEncoders, EncoderMeasurement>>(
                      enc.get(), &Monitored::encoders),
                  ss.encoders.timing.period_ns);
  }
  if (!ss.tag_readers.empty()) {
    readers = std::make_unique<TagReaders>(ss.tag_readers, sc.world.tags,
                                           DeriveSeed(sc.seed, 4));
    readers->set_counts_per_revolution(ss.encoders.counts_per_revolution);
    reader_roots = std::make_unique<TagReaderRoots>(readers.get());
    sim.AddRootSource(reader_roots.get());
    for (int r = 0; r < readers->num_readers(); ++r) {
      sim.AddSensor("tag_reader_" + std::to_string(r),
                    std::make_unique<TagReaderPoll>(readers.get(), r),
                    ss.tag_readers[static_cast<std::size_t>(r)].poll_period_ns);
    }
  }
  if (ss.has_vision) {
    vision = std::make_unique<VisionSensor>(ss.vision, sc.world,
                                            DeriveSeed(sc.seed, 5));
    sim.AddSensor("vision",
                  std::make_unique<PollTask<VisionSensor, VisionMeasurement>>(
                      vision.get(), &Monitored::vision),
                  ss.vision.timing.period_ns);
  }

  if (!sc.vehicle.arms.empty()) {
    sim.AddSensor("arm_encoders", std::make_unique<ArmEncoderTask>(), control_ns);
  }

  std::unique_ptr<VisionRadiusEstimator> radius_est;
  if (ss.has_radius_estimator) {
    radius_est = std::make_unique<VisionRadiusEstimator>(
        ss.radius_estimator, sc.world, ss.vision.mount_offset_m, DeriveSeed(sc.seed, 7));
    sim.AddSensor("radius_estimator",
                  std::make_unique<PollTask<VisionRadiusEstimator, RadiusMeasurement>>(
                      radius_est.get(), &Monitored::radius),
                  ss.radius_estimator.timing.period_ns);
  }

  const MissionTask* mission_task = nullptr;
  if (sc.mission.kind == ControllerKind::kPlayback) {
    if (mission != nullptr) {
      throw ArgumentError(
          "a playback scenario has no mission controller to stand in for");
    }
    sim.AddTimedController("playback",
                           std::make_unique<PlaybackTask>(sc.playback),
                           sc.playback.times_ns);
  } else {
    std::unique_ptr<ControllerTask> task;
    if (mission == nullptr) {
      std::unique_ptr<MissionTask> own = MakeInProcessMission(sc);
      mission_task = own.get();
      task = std::move(own);
    } else {
      mission_task = mission;
      task = std::make_unique<BorrowedTask>(mission);
    }
    sim.AddController("mission_controller", std::move(task), control_ns);
  }
  const bool ekf = sc.mission.kind == ControllerKind::kEkfHeadingError &&
                   mission_task != nullptr;
  const auto rows = static_cast<std::size_t>(sc.sim.duration_ns / log_ns + 2);
  auto* rec = static_cast<TrackingRecorder*>(sim.AddObserver(
      "tracking_recorder",
      std::make_unique<TrackingRecorder>(route ? &*route : nullptr, rows),
      log_ns));
  // Same period and registration right after the tracking recorder: one
  // report per trace row. Only the EKF mission reports an estimate or a
  // feeding phase (MissionReport), so only its reports are kept.
  MissionReportRecorder* reports = nullptr;
  if (ekf) {
    reports = static_cast<MissionReportRecorder*>(sim.AddObserver(
        "mission_report_recorder",
        std::make_unique<MissionReportRecorder>(mission_task, rows), log_ns));
  }
  CoverageRecorder* cov = nullptr;
  if (route && !sc.coverage.field.empty()) {
    cov = static_cast<CoverageRecorder*>(sim.AddObserver(
        "coverage_recorder", std::make_unique<CoverageRecorder>(sc, *route),
        log_ns));
  }
  RadiusRecorder* rad = nullptr;
  if (ekf) {
    rad = static_cast<RadiusRecorder*>(sim.AddObserver(
        "radius_recorder", std::make_unique<RadiusRecorder>(mission_task), log_ns));
  }
  FeedingRecorder* feed = nullptr;
  if (ekf && sc.mission.has_feeding) {
    feed = static_cast<FeedingRecorder*>(sim.AddObserver(
        "feeding_recorder",
        std::make_unique<FeedingRecorder>(sc, mission_task, control_ns),
        control_ns));
  }
  CollisionRecorder* col = nullptr;
  if (!sc.world.cages.empty() || !sc.world.walls.empty() || !sc.world.landmarks.empty()) {
    if (!sc.vehicle.body_shapes.empty() || !sc.vehicle.arms.empty()) {
      col = static_cast<CollisionRecorder*>(sim.AddObserver(
          "collision_recorder", std::make_unique<CollisionRecorder>(sc, mission_task, rows), log_ns));
    }
  }
  LocalizationRecorder* loc = nullptr;
  if (ekf) {
    loc = static_cast<LocalizationRecorder*>(sim.AddObserver(
        "localization_recorder", std::make_unique<LocalizationRecorder>(mission_task),
        log_ns));
  }
  for (auto& e : extra) {
    sim.AddObserver(e.name, std::move(e.task), e.period_ns);
  }

  ScenarioResult r;
  r.run = sim.Run();
  r.xte = rec->xte();
  r.xte_per_element = rec->xte_per_element();
  r.has_route = route.has_value();
  r.distance_m = rec->distance_m();
  if (mission_task != nullptr && mission_task->failed()) {
    r.run.status = RunStatus::kFailed;
    r.run.message = mission_task->failure_message();
  }
  r.route_complete = sc.mission.kind != ControllerKind::kPlayback &&
                     r.run.status == RunStatus::kControllersDone;
  if (mission_task != nullptr) r.warnings = mission_task->warnings();
  if (rad != nullptr) {
    r.has_wheel_radius = true;
    r.wheel_radius = rad->stats();
  }
  if (col != nullptr) {
    r.has_collision = true;
    r.collision = col->metrics();
    r.collision_trace = col->TakeTrace();
    r.feeding_pose_shapes = col->feeding_pose();
    r.feeding_pose_t_s = col->feeding_t();
    r.world_objects = col->objects();
  }
  if (feed != nullptr) {
    r.has_feeding = true;
    r.feeding = feed->metrics(col != nullptr ? col->metrics().contacts : 0);
  }
  if (cov != nullptr) {
    r.has_coverage = true;
    r.coverage = cov->metrics();
    r.coverage_grid = cov->grid();
  }
  if (loc != nullptr) {
    r.has_localization = true;
    r.localization = loc->stats();
  }
  r.route_length_m = route ? route->length_m() : 0.0;
  r.trace = rec->TakeTrace();
  if (reports != nullptr) r.mission_trace = reports->TakeTrace();
  return r;
}

}  // namespace furrow
