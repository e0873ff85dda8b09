// The `controller` section (with the EKF's localisation, the feeding
// sequence and a speed schedule), and the small readers the control side's
// sections share.
#include <array>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "config/section_readers.h"
#include "furrow/control/speed_control.h"
#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow::io {

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string Resolve(const std::string& base_file, const std::string& rel) {
  namespace fs = std::filesystem;
  fs::path p(rel);
  if (p.is_absolute()) return p.string();
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

Vec2 ReadVec2(const Value& v) {
  const auto xy = v.AsSequence(2, 2);
  return Vec2(xy[0].AsDouble(), xy[1].AsDouble());
}

std::vector<Vec2> ReadPoints(const Value& v, std::size_t min_len,
                             bool distinct_consecutive) {
  std::vector<Vec2> pts;
  for (const Value& w : v.AsSequence(min_len)) {
    const auto xy = w.AsSequence(2, 2);
    pts.emplace_back(ReadMapCoordinate(xy[0]), ReadMapCoordinate(xy[1]));
    if (distinct_consecutive && pts.size() >= 2 &&
        (pts.back() - pts[pts.size() - 2]).norm() <= 0.0) {
      w.Fail("waypoint repeats the previous one; consecutive waypoints "
             "must differ");
    }
  }
  return pts;
}

std::optional<TrackerMethod> ParseMethod(const Value& v) {
  const std::string m = v.AsEnum(
      {"heading_error", "lateral_error", "line_segment", "pure_pursuit", "stanley"});
  if (m == "heading_error") return TrackerMethod::kHeadingError;
  if (m == "lateral_error") return TrackerMethod::kLateralError;
  if (m == "line_segment") return TrackerMethod::kLineSegment;
  if (m == "pure_pursuit") return TrackerMethod::kPurePursuit;
  return TrackerMethod::kStanley;
}

Pose2 ReadInitialPose(const std::optional<Value>& ip) {
  Pose2 pose;
  if (ip) {
    MapReader pm(*ip, {"x_m", "y_m", "yaw_deg"});
    if (auto x = pm.Optional("x_m")) pose.x_m = ReadMapCoordinate(*x);
    if (auto y = pm.Optional("y_m")) pose.y_m = ReadMapCoordinate(*y);
    pose.yaw_rad =
        DegToRad(pm.Double("yaw_deg", Range::Closed(-360.0, 360.0), 0.0));
  }
  return pose;
}

namespace {

// The EKF controller's configuration: its map is the world, its sensor
// geometry and noise those fitted (a well-calibrated robot).
void ReadLocalization(const Value* v, const ControllerContext& ctx,
                      EkfTrackerConfig* c) {
  const SensorFacts& ss = ctx.sensors;
  const VehicleFacts& vs = ctx.vehicle;
  const Pose2& initial_pose = ctx.initial_pose;
  c->initial_pose = initial_pose;
  c->wheel_radius_m = vs.rear_wheel_radius_m;
  c->initial_payload_kg = vs.four_wheel ? vs.payload_initial_kg : 0.0;
  // The odometry measures the rear axle's speed; the plant's reference
  // point (the CG of the dynamic models) lies b ahead of it.
  c->ekf.reference_ahead_m = vs.reference_ahead_m;
  c->counts_per_revolution = ss.counts_per_revolution;
  c->camera_offset_m = ss.vision_mount_offset_m;
  c->range_sigma_m = std::max(ss.range_noise_m, 1e-3);
  c->bearing_sigma_rad = std::max(ss.bearing_noise_rad, 1e-3);
  c->wall_distance_sigma_m = std::max(ss.wall_distance_noise_m, 1e-3);
  c->wall_angle_sigma_rad = std::max(ss.wall_angle_noise_rad, 1e-3);
  c->gnss_antenna_offset_m = ss.gnss_antenna_offset_m;
  c->gnss_sigma_m = std::max(ss.gnss_noise_m, 1e-3);
  // The controller uses the latest gyro sample at each step, so its input
  // noise is the sample noise; twice it leaves room for the bias drift.
  c->ekf.yaw_rate_noise_radps = 2.0 * std::max(ss.imu_rate_noise_radps, 1e-4);
  c->readers.clear();
  for (const auto& r : ss.tag_readers) {
    c->readers.push_back({r.mount_offset_m, r.half_length_m, r.half_width_m});
  }
  c->tags.clear();
  for (const auto& t : ctx.world.tags) c->tags.push_back({t.id, t.position});
  c->landmarks.clear();
  for (const auto& l : ctx.world.landmarks) c->landmarks.push_back({l.id, l.position});
  c->walls.clear();
  for (const auto& w : ctx.world.walls) c->walls.push_back({w.a, w.angle_rad()});
  if (v == nullptr) return;
  MapReader m(*v, {"wheel_radius_m", "initial_position_sigma_m",
                   "initial_yaw_sigma_deg", "speed_noise_mps",
                   "yaw_rate_noise_radps", "use_vision", "use_tags", "use_gnss",
                   "tag_along_sigma_m", "gate_chi2", "radius_mode", "precalibration",
                   "precalibration_error_m", "dual_tag", "initial_pose"});
  // `auto` radii come from the plant's own model of the rear tyres, which
  // needs a four-wheel vehicle with a payload to vary.
  auto need_payload = [&](const Value& at, const std::string& what,
                          const std::string& instead) {
    if (!vs.four_wheel) {
      at.Fail(what + " needs a vehicle of model four_wheel (the rear "
              "effective radius by payload), not " + vs.model + "; give " +
              instead);
    }
    if (!(vs.payload_max_kg > 0.0)) {
      at.Fail(what + " needs a payload to vary: the vehicle's "
              "payload.max_mass_kg is " + Fmt(vs.payload_max_kg));
    }
    if (vs.rear_radius_by_payload.size() != 11) {
      at.Fail(what + " is the simulator's static rear radius from its tyre "
              "model, which a controller process does not have; give " +
              instead);
    }
  };
  auto is_auto = [](const Value& x) {
    return x.IsScalar() && x.node().Tag() != "!" && x.node().Scalar() == "auto";
  };
  // The believed start: the scenario's initial_pose unless given here, key
  // by key (the operator's nominal placement where the robot is misplaced).
  if (auto ip = m.Optional("initial_pose")) {
    MapReader pm(*ip, {"x_m", "y_m", "yaw_deg"});
    c->initial_pose.x_m = pm.Double("x_m", Range::Any(), initial_pose.x_m);
    c->initial_pose.y_m = pm.Double("y_m", Range::Any(), initial_pose.y_m);
    c->initial_pose.yaw_rad = DegToRad(pm.Double(
        "yaw_deg", Range::Closed(-360.0, 360.0), RadToDeg(initial_pose.yaw_rad)));
  }
  if (auto rm = m.Optional("radius_mode")) {
    const std::string mode =
        rm->AsEnum({"static", "precalibration", "estimator", "dual_tag"});
    c->radius_mode = mode == "static" ? RadiusMode::kStatic
                     : mode == "precalibration" ? RadiusMode::kPreCalibration
                     : mode == "estimator" ? RadiusMode::kEstimator
                                           : RadiusMode::kDualTag;
    if (c->radius_mode == RadiusMode::kEstimator && !ss.has_radius_estimator) {
      rm->Fail("radius mode estimator needs sensors.radius_estimator");
    }
    if (c->radius_mode == RadiusMode::kDualTag && c->readers.size() < 2) {
      rm->Fail("radius mode dual_tag needs two sensors.tag_readers (0 ahead of 1)");
    }
    if (c->radius_mode == RadiusMode::kDualTag &&
        !(c->readers[0].offset_m.x() - c->readers[1].offset_m.x() >
          c->readers[0].half_length_m + c->readers[1].half_length_m)) {
      rm->Fail("radius mode dual_tag needs tag reader 0 ahead of reader 1 by "
               "more than their zones' half lengths");
    }
  }
  if (auto pt = m.Optional("precalibration"); pt && is_auto(*pt)) {
    // The true rear effective radius at 0, 10, ..., 100 % of the payload
    // capacity (the thesis' pre-measured table).
    need_payload(*pt, "precalibration: auto", "a table of [kg, m] rows");
    c->precalibration = vs.rear_radius_by_payload;
  } else if (pt) {
    for (const Value& row : pt->AsSequence(1)) {
      const auto xy = row.AsSequence(2, 2);
      const double kg = xy[0].AsDouble(Range::NonNegative());
      const double r = xy[1].AsDouble(Range::Positive());
      if (!c->precalibration.empty() && !(kg > c->precalibration.back().first)) {
        xy[0].Fail("payloads must increase down the table");
      }
      c->precalibration.emplace_back(kg, r);
    }
  }
  if (c->radius_mode == RadiusMode::kPreCalibration && c->precalibration.empty()) {
    m.value().Fail("radius mode precalibration needs a precalibration table");
  }
  c->precalibration_error_m =
      m.Double("precalibration_error_m", Range::Any(), c->precalibration_error_m);
  if (auto dv = m.Optional("dual_tag")) {
    MapReader dm(*dv, {"window_passes", "cauchy_scale", "edge_sigma_m", "load_model",
                       "load_sensitivity_prior_m_per_kg",
                       "load_sensitivity_sigma_m_per_kg"});
    if (auto w = dm.Optional("window_passes")) {
      c->dual_tag.window_passes = static_cast<int>(w->AsInt(1, 1000));
    }
    c->dual_tag.cauchy_scale =
        dm.Double("cauchy_scale", Range::NonNegative(), c->dual_tag.cauchy_scale);
    c->dual_tag.edge_sigma_m =
        dm.Double("edge_sigma_m", Range::Positive(), c->dual_tag.edge_sigma_m);
    if (auto lm = dm.Optional("load_model")) {
      c->dual_tag.load_model = lm->AsEnum({"constant", "linear"}) == "constant"
                                   ? RadiusLoadModel::kConstant
                                   : RadiusLoadModel::kLinear;
    }
    c->dual_tag.load_sensitivity_prior_m_per_kg =
        dm.Double("load_sensitivity_prior_m_per_kg", Range::Any(),
                  c->dual_tag.load_sensitivity_prior_m_per_kg);
    c->dual_tag.load_sensitivity_sigma_m_per_kg =
        dm.Double("load_sensitivity_sigma_m_per_kg", Range::Positive(),
                  c->dual_tag.load_sensitivity_sigma_m_per_kg);
  }
  if (auto wr = m.Optional("wheel_radius_m"); wr && is_auto(*wr)) {
    // The thesis' Static estimate: the mean of the rear effective radius
    // with the empty and with the full payload.
    need_payload(*wr, "wheel_radius_m: auto", "a radius in m");
    c->wheel_radius_m = 0.5 * (vs.rear_radius_by_payload.front().second +
                               vs.rear_radius_by_payload.back().second);
  } else if (wr) {
    c->wheel_radius_m = wr->AsDouble(Range::Positive());
  }
  c->initial_position_sigma_m = m.Double("initial_position_sigma_m", Range::Positive(),
                                         c->initial_position_sigma_m);
  c->initial_yaw_sigma_rad = DegToRad(m.Double(
      "initial_yaw_sigma_deg", Range::Positive(), RadToDeg(c->initial_yaw_sigma_rad)));
  c->ekf.speed_noise_mps =
      m.Double("speed_noise_mps", Range::NonNegative(), c->ekf.speed_noise_mps);
  c->ekf.yaw_rate_noise_radps = m.Double("yaw_rate_noise_radps", Range::NonNegative(),
                                         c->ekf.yaw_rate_noise_radps);
  c->tag_along_sigma_m =
      m.Double("tag_along_sigma_m", Range::Positive(), c->tag_along_sigma_m);
  c->ekf.gate_2d = m.Double("gate_chi2", Range::Positive(), c->ekf.gate_2d);
  c->use_vision = m.Bool("use_vision", c->use_vision);
  c->use_tags = m.Bool("use_tags", c->use_tags);
  c->use_gnss = m.Bool("use_gnss", c->use_gnss);
}

// The feeding of a vehicle with arms: the portions of the rows an arm
// serves (in the order the outlets reach them), each row's placement, and
// the reach check: at the lane centre (the tags' mean row-frame d, else the
// initial pose's) heading along the row, every arm must reach its row.
void ReadArmFeeding(const Value& fv, MapReader& fm, const ControllerContext& ctx,
                    FeedingParams* f) {
  for (const char* key : {"outlet_offset", "arm_deploy_time_s", "arm_retract_time_s"}) {
    if (auto k = fm.Optional(key)) {
      k->Fail(std::string(key) + " does not apply to a vehicle with feeding arms: the "
              "outlet is the arms' forward kinematics, and deploying takes the joints' "
              "own time (remove it)");
    }
  }
  f->arms = ctx.vehicle.arms;
  f->arm_mount = ctx.vehicle.arm_mount;
  const double above = fm.Double("outlet_height_above_cage_m", Range::Closed(0.0, 5.0), 0.1);
  const double inset = fm.Double("placement_inset_m", Range::Closed(0.0, 5.0), 0.15);
  if (auto e = fm.Optional("elbow")) {
    f->elbow = e->AsEnum({"up", "down"}) == "up" ? ArmElbow::kUp : ArmElbow::kDown;
  }
  f->joint_tolerance = fm.Double("joint_tolerance", Range::OpenClosed(0.0, 0.1), 1e-3);
  if (auto rd = fm.Optional("revolute_deploy")) {
    f->revolute_staged = rd->AsEnum({"staged", "together"}) == "staged";
  }
  std::array<int, 2> row_arm{-1, -1};
  for (std::size_t a = 0; a < f->arms.size(); ++a) {
    row_arm[static_cast<std::size_t>(ArmRow(f->arms[a]))] = static_cast<int>(a);
  }
  std::array<bool, 2> has_row{false, false};
  for (const Cage& c : ctx.world.cages) {
    const auto r = static_cast<std::size_t>(c.row);
    if (!has_row[r]) {
      has_row[r] = true;
      f->rows[r].placement_d_m = c.row == 0 ? c.front_d_m - inset : c.front_d_m + inset;
      f->rows[r].outlet_z_m = c.height_m + above;
    }
  }
  struct Keyed {
    double key;
    FeedingTarget target;
  };
  std::vector<Keyed> keyed;
  for (const Cage& c : ctx.world.cages) {
    const int a = row_arm[static_cast<std::size_t>(c.row)];
    if (a < 0) continue;  // no arm on that side
    const double centre = 0.5 * (c.placement_start_m + c.placement_end_m);
    const double outlet_x =
        f->arm_mount.x_m + f->arms[static_cast<std::size_t>(a)].Outlet(ArmPositions::Zero()).x();
    keyed.push_back({centre - outlet_x, {centre, c.portion_kg, c.row}});
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const Keyed& x, const Keyed& y) { return x.key < y.key; });
  for (const Keyed& k : keyed) f->targets.push_back(k.target);
  if (f->targets.empty()) {
    fv.Fail("the vehicle's arms serve the " +
            std::string(row_arm[0] >= 0 ? "right" : "left") +
            "-hand row, and the barn has no cages there");
  }
  // The reach check.
  const Vec2 n(-std::sin(f->row_angle_rad), std::cos(f->row_angle_rad));
  double lane_d = (Vec2(ctx.initial_pose.x_m, ctx.initial_pose.y_m) - f->row_origin).dot(n);
  if (!ctx.world.tags.empty()) {
    double sum = 0.0;
    for (const Tag& t : ctx.world.tags) sum += (t.position - f->row_origin).dot(n);
    lane_d = sum / static_cast<double>(ctx.world.tags.size());
  }
  const Pose2 nominal{f->row_origin.x() + n.x() * lane_d, f->row_origin.y() + n.y() * lane_d,
                      f->row_angle_rad};
  for (std::size_t a = 0; a < f->arms.size(); ++a) {
    const int r = ArmRow(f->arms[a]);
    if (!has_row[static_cast<std::size_t>(r)]) continue;
    const FeedingRowPlacement& row = f->rows[static_cast<std::size_t>(r)];
    const ArmIkSolution ik = ArmDeployIk(f->arms[a], f->arm_mount, row, f->row_origin,
                                         f->row_angle_rad, nominal, f->elbow);
    if (!ik.reachable) {
      const double lateral = std::fabs(row.placement_d_m - lane_d);
      fv.Fail("arm '" + f->arms[a].name + "' cannot reach the " + (r == 0 ? "right" : "left") +
              "-hand row from the lane centre (row-frame d " + Fmt(lane_d) +
              " m): the placement line is " + Fmt(lateral) + " m to the side at a height of " +
              Fmt(row.outlet_z_m) + " m (cage top + outlet_height_above_cage_m), so the reach "
              "needed is " + Fmt(lateral) + " m sideways and " +
              Fmt(row.outlet_z_m - f->arm_mount.z_m) + " m above the arm's base frame; " +
              ik.problem);
    }
  }
}

}  // namespace

ControllerSection ReadController(const Value& cv, const ControllerContext& ctx) {
  ControllerSection sc;
  const VehicleFacts& vs = ctx.vehicle;
  std::optional<Value> speed_schedule;
  {
    MapReader cm(cv, {"type", "period_s", "lookahead_m", "heading_gain",
                      "cruise_speed_mps", "goal_tolerance_m", "commands",
                      "localization", "method", "lookahead_time_s",
                      "lateral_gain_radpm", "stanley_gain",
                      "stanley_softening_mps", "max_accel_mps2", "feeding",
                      "speed_schedule"});
    const std::string type = cm.Required("type").AsEnum(
        {"heading_error", "ekf_heading_error", "path_tracker", "playback"});
    {
      // Keys of another controller type are errors, not silently ignored.
      const std::vector<std::string> common = {"type", "period_s"};
      std::vector<std::string> own;
      if (type == "heading_error") {
        own = {"lookahead_m", "heading_gain", "cruise_speed_mps", "goal_tolerance_m",
               "speed_schedule"};
      } else if (type == "ekf_heading_error") {
        own = {"lookahead_m", "heading_gain", "cruise_speed_mps", "goal_tolerance_m",
               "localization", "feeding", "speed_schedule"};
      } else if (type == "path_tracker") {
        own = {"method", "lookahead_m", "lookahead_time_s", "lateral_gain_radpm",
               "heading_gain", "stanley_gain", "stanley_softening_mps",
               "cruise_speed_mps", "max_accel_mps2", "goal_tolerance_m",
               "speed_schedule"};
      } else {
        own = {"commands"};
      }
      for (const auto& kv : cv.node()) {
        const std::string k = kv.first.Scalar();
        if (std::find(common.begin(), common.end(), k) == common.end() &&
            std::find(own.begin(), own.end(), k) == own.end()) {
          cv.Child(kv.first, "controller." + k)
              .Fail("key '" + k + "' does not apply to controller type " + type);
        }
      }
    }
    if (type != "playback" && !vs.speed_drive) {
      cv.Fail("controller type " + type + " commands a speed, but the "
              "vehicle's drive is in torque mode; use drive.mode: speed or "
              "a playback of torque commands");
    }
    speed_schedule = cm.Optional("speed_schedule");
    if (type == "path_tracker") {
      sc.mission.kind = ControllerKind::kPathTracker;
      sc.mission.control_period_ns = FromSeconds(cm.Double("period_s", kPeriodRange));
      TrackerParams& tp = sc.mission.tracker_params;
      if (auto mv = cm.Optional("method")) sc.mission.tracker_method = *ParseMethod(*mv);
      tp.lookahead_m = cm.Double("lookahead_m", Range::Positive(), tp.lookahead_m);
      tp.lookahead_time_s =
          cm.Double("lookahead_time_s", Range::NonNegative(), tp.lookahead_time_s);
      tp.lateral_gain_radpm =
          cm.Double("lateral_gain_radpm", Range::Positive(), tp.lateral_gain_radpm);
      tp.heading_gain = cm.Double("heading_gain", Range::Positive(), tp.heading_gain);
      tp.stanley_gain = cm.Double("stanley_gain", Range::Positive(), tp.stanley_gain);
      tp.stanley_softening_mps = cm.Double("stanley_softening_mps", Range::Positive(),
                                           tp.stanley_softening_mps);
      sc.mission.tracker.cruise_speed_mps = cm.Double("cruise_speed_mps", Range::Positive());
      sc.mission.tracker.goal_tolerance_m =
          cm.Double("goal_tolerance_m", Range::Positive(), sc.mission.tracker.goal_tolerance_m);
      sc.mission.max_accel_mps2 = cm.Double("max_accel_mps2", Range::Positive(), sc.mission.max_accel_mps2);
      if (sc.mission.tracker.cruise_speed_mps > vs.max_speed_mps) {
        cm.Required("cruise_speed_mps")
            .Fail("value " + Fmt(sc.mission.tracker.cruise_speed_mps) +
                  " exceeds the vehicle's drive.max_speed_mps " +
                  Fmt(vs.max_speed_mps));
      }
      tp.wheelbase_m = vs.tracker_wheelbase_m;
      tp.steer_max_rad = vs.tracker_steer_max_rad;
    } else if (type == "heading_error" || type == "ekf_heading_error") {
      sc.mission.kind = type == "heading_error" ? ControllerKind::kHeadingError
                                              : ControllerKind::kEkfHeadingError;
      if (sc.mission.kind == ControllerKind::kEkfHeadingError) {
        if (!ctx.sensors.has_encoders || !ctx.sensors.has_imu) {
          cv.Fail("controller type ekf_heading_error needs sensors.encoders "
                  "and sensors.imu (its odometry)");
        }
        if (!vs.has_wheel_rotation) {
          cv.Fail("controller type ekf_heading_error needs wheel rotation for "
                  "its encoders; the kinematic bicycle has none (use a "
                  "dynamic model)");
        }
        std::optional<Value> lv = cm.Optional("localization");
        ReadLocalization(lv ? &*lv : nullptr, ctx, &sc.mission.localization);
        // Readers 0 and 1 are the pair of the dual-tag radius estimate,
        // whatever the radius mode: their zones must not overlap along x.
        const auto& rd = sc.mission.localization.readers;
        if (rd.size() >= 2 &&
            !(rd[0].offset_m.x() - rd[1].offset_m.x() >
              rd[0].half_length_m + rd[1].half_length_m)) {
          cv.Fail("controller type ekf_heading_error pairs sensors.tag_readers 0 "
                  "and 1 for its dual-tag radius estimate: reader 0 (mount x " +
                  Fmt(rd[0].offset_m.x()) + " m, half length " +
                  Fmt(rd[0].half_length_m) + " m) must be ahead of reader 1 (mount x " +
                  Fmt(rd[1].offset_m.x()) + " m, half length " +
                  Fmt(rd[1].half_length_m) + " m) by more than the sum of the half "
                  "lengths, " + Fmt(rd[0].half_length_m + rd[1].half_length_m) +
                  " m; the zones overlap or are in the wrong order");
        }
        if (auto fv = cm.Optional("feeding")) {
          if (ctx.world.cages.empty()) {
            fv->Fail("feeding needs cages: give world.cage_row");
          }
          MapReader fm(*fv, {"outlet_offset", "dispense_rate_kgps",
                             "arm_deploy_time_s", "arm_retract_time_s",
                             "feeding_speed_mps", "entry_margin_m",
                             "exit_margin_m", "tolerance_m", "bulk_rate_kgps",
                             "outlet_height_above_cage_m", "placement_inset_m",
                             "elbow", "joint_tolerance", "revolute_deploy"});
          FeedingParams& f = sc.mission.feeding;
          f.row_origin = ctx.world.row_origin;
          f.row_angle_rad = ctx.world.row_angle_rad;
          f.targets.clear();
          const std::vector<ArmChain>& arms = ctx.vehicle.arms;
          if (arms.empty()) {
            for (const char* key : {"outlet_height_above_cage_m", "placement_inset_m", "elbow",
                                    "joint_tolerance", "revolute_deploy"}) {
              if (auto k = fm.Optional(key)) {
                k->Fail(std::string(key) + " applies to a vehicle with feeding arms; the "
                        "vehicle's URDF has none (no link named outlet*)");
              }
            }
            for (const Cage& c : ctx.world.cages) {
              if (c.row != 0) continue;  // a fixed outlet feeds the right-hand row
              f.targets.push_back({0.5 * (c.placement_start_m + c.placement_end_m),
                                   c.portion_kg, 0});
            }
          } else {
            ReadArmFeeding(*fv, fm, ctx, &f);
          }
          if (auto o = fm.Optional("outlet_offset"); o && arms.empty()) f.outlet_offset_m = ReadVec2(*o);
          f.dispense_rate_kgps =
              fm.Double("dispense_rate_kgps", Range::Positive(), f.dispense_rate_kgps);
          f.arm_deploy_time_ns = FromSeconds(fm.Double(
              "arm_deploy_time_s", Range::Closed(0.0, 3600.0), DurationSeconds(f.arm_deploy_time_ns)));
          f.arm_retract_time_ns = FromSeconds(fm.Double(
              "arm_retract_time_s", Range::Closed(0.0, 3600.0), DurationSeconds(f.arm_retract_time_ns)));
          f.feeding_speed_mps = fm.Double("feeding_speed_mps", Range::OpenClosed(0.0, 0.25),
                                          f.feeding_speed_mps);
          {
            // The rows' extent over the cages that are fed.
            double first = 1e300, last = -1e300;
            for (const Cage& c : ctx.world.cages) {
              bool fed = false;
              for (const FeedingTarget& tg : f.targets) fed = fed || tg.row == c.row;
              if (!fed) continue;
              first = std::min(first, c.start_m);
              last = std::max(last, c.end_m);
            }
            if (f.targets.empty()) first = last = ctx.world.cages.front().start_m;
            f.entry_s_m = first - fm.Double("entry_margin_m", Range::NonNegative(), 0.5);
            f.exit_s_m = last + fm.Double("exit_margin_m", Range::NonNegative(), 0.5);
          }
          sc.feeding_tolerance_m =
              fm.Double("tolerance_m", Range::Positive(), sc.feeding_tolerance_m);
          f.bulk_rate_kgps = fm.Double("bulk_rate_kgps", Range::NonNegative(), 0.0);
          sc.mission.has_feeding = true;
        }
      }
      sc.mission.control_period_ns = FromSeconds(cm.Double("period_s", kPeriodRange));
      HeadingErrorTrackerParams& t = sc.mission.tracker;
      t.lookahead_m = cm.Double("lookahead_m", Range::Positive());
      t.heading_gain = cm.Double("heading_gain", Range::Positive());
      t.cruise_speed_mps = cm.Double("cruise_speed_mps", Range::Positive());
      t.goal_tolerance_m =
          cm.Double("goal_tolerance_m", Range::Positive(), t.goal_tolerance_m);
      // (A differential drive's steer command becomes a yaw-rate demand
      // through the plant's virtual wheelbase: a generous virtual angle.)
      t.steer_max_rad = vs.tracker_steer_max_rad;
      if (t.cruise_speed_mps > vs.max_speed_mps) {
        cm.Required("cruise_speed_mps")
            .Fail("value " + Fmt(t.cruise_speed_mps) +
                  " exceeds the vehicle's drive.max_speed_mps " +
                  Fmt(vs.max_speed_mps) + "; expected <= " +
                  Fmt(vs.max_speed_mps));
      }
    } else {
      sc.mission.kind = ControllerKind::kPlayback;
      sc.mission.control_period_ns = FromSeconds(cm.Double("period_s", kPeriodRange, 0.05));
      sc.commands = cm.Required("commands");
    }
  }

  // Adaptive speed: the cruise speed from a table over a design parameter
  // (the thesis' ASuBot result: the viable speed for each CG shift).
  if (auto ss_in = speed_schedule) {
    // A mapping, or the name of a file holding one (as `furrow study`
    // writes its viable-speed tables).
    std::optional<Value> ss = ss_in;
    if (ss_in->IsScalar()) {
      const std::string file = Resolve(ctx.scenario_file, ss_in->AsString());
      try {
        ss = io::LoadYamlFile(file);
      } catch (const InputError& e) {
        if (e.where().line == 0) ss_in->Fail(e.what());
        throw;
      }
    }
    MapReader sm(*ss, {"parameter", "table"});
    const Value pv = sm.Required("parameter");
    const std::string param = pv.AsString();
    DesignParameters dp = vs.design_parameters;
    AddDesignParameters(sc.mission, &dp);
    if (!dp.Has(param)) {
      std::string names;
      for (const auto& [k, v] : dp.values()) names += (names.empty() ? "" : ", ") + k;
      pv.Fail("no design parameter '" + param + "'; this scenario has: " + names);
    }
    std::vector<std::pair<double, double>> table;
    const Value tv = sm.Required("table");
    for (const Value& row : tv.AsSequence(1)) {
      const auto xy = row.AsSequence(2, 2);
      table.emplace_back(xy[0].AsDouble(), xy[1].AsDouble(Range::Positive()));
    }
    try {
      const double v = SpeedSchedule(table).At(dp.Get(param));
      if (v > vs.max_speed_mps) {
        tv.Fail("scheduled speed " + Fmt(v) + " m/s exceeds the vehicle's "
                "drive.max_speed_mps " + Fmt(vs.max_speed_mps));
      }
      sc.mission.tracker.cruise_speed_mps = v;
    } catch (const ArgumentError& e) {
      tv.Fail(e.what());
    }
  }

  return sc;
}

void ReadArmLimits(const std::optional<Value>& arms_section, const Value& vehicle,
                   const Value& urdf, std::vector<ArmChain>* arms) {
  if (arms->empty()) {
    if (arms_section) {
      arms_section->Fail("the vehicle's URDF has no arms (no link named outlet*); remove the "
                         "arms section or name a URDF with feeding arms");
    }
    return;
  }
  if (!arms_section) {
    vehicle.Fail("missing required key 'arms': the URDF " + urdf.AsString() + " has " +
                 std::to_string(arms->size()) +
                 " feeding arm(s) and URDF holds no acceleration limits; give "
                 "arms: {prismatic_acceleration_mps2, revolute_acceleration_radps2}");
  }
  MapReader m(*arms_section, {"prismatic_acceleration_mps2", "revolute_acceleration_radps2"});
  bool prismatic = false, revolute = false;
  for (const ArmChain& a : *arms) {
    for (const ArmJoint& j : a.joints) {
      (j.type == ArmJointType::kPrismatic ? prismatic : revolute) = true;
    }
  }
  const Range r = Range::OpenClosed(0.0, 1e4);
  const double ap = prismatic ? m.Double("prismatic_acceleration_mps2", r) : 0.0;
  const double ar = revolute ? m.Double("revolute_acceleration_radps2", r) : 0.0;
  if (!prismatic) {
    if (auto x = m.Optional("prismatic_acceleration_mps2")) x->Fail("the arms have no prismatic joint");
  }
  if (!revolute) {
    if (auto x = m.Optional("revolute_acceleration_radps2")) x->Fail("the arms have no revolute joint");
  }
  for (ArmChain& a : *arms) {
    for (ArmJoint& j : a.joints) {
      j.max_acceleration = j.type == ArmJointType::kPrismatic ? ap : ar;
    }
  }
}

}  // namespace furrow::io
