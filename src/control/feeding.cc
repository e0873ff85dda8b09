#include "furrow/control/feeding.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "furrow/core/error.h"

namespace furrow {
namespace {

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

}  // namespace

int ArmRow(const ArmChain& arm) {
  return arm.Outlet(ArmPositions::Zero()).y() < 0.0 ? 0 : 1;
}

Vec2 ArmOutletXY(const ArmChain& arm, const ArmMount& mount, const ArmPositions& q,
                 const Pose2& pose) {
  const Eigen::Vector3d o = arm.Outlet(q);
  const double bx = mount.x_m + o.x(), by = o.y();
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  return Vec2(pose.x_m + c * bx - s * by, pose.y_m + s * bx + c * by);
}

ArmIkSolution ArmDeployIk(const ArmChain& arm, const ArmMount& mount,
                          const FeedingRowPlacement& row, const Vec2& row_origin,
                          double row_angle_rad, const Pose2& pose, ArmElbow elbow) {
  // Row-frame d of a body point (bx, by): d_ref + sin(dy) bx + cos(dy) by,
  // dy the heading relative to the row; the outlet's bx is the arm's own
  // (these arms move in the body's y-z plane), so by follows in closed form.
  const Vec2 n(-std::sin(row_angle_rad), std::cos(row_angle_rad));
  const double d_ref = (Vec2(pose.x_m, pose.y_m) - row_origin).dot(n);
  const double dy = pose.yaw_rad - row_angle_rad;
  const double bx = mount.x_m + arm.Outlet(ArmPositions::Zero()).x();
  const double cy = std::cos(dy);
  const double by = std::fabs(cy) > 1e-6 ? (row.placement_d_m - d_ref - std::sin(dy) * bx) / cy
                                          : row.placement_d_m - d_ref;
  return SolveArmIk(arm, Eigen::Vector2d(by, row.outlet_z_m - mount.z_m), elbow);
}

FeedingSequencer::FeedingSequencer(const FeedingParams& p) : p_(p) {
  if (!(p.dispense_rate_kgps > 0.0)) throw ArgumentError("feeding: dispense_rate_kgps must be > 0");
  if (!(p.feeding_speed_mps > 0.0)) throw ArgumentError("feeding: feeding_speed_mps must be > 0");
  if (!(p.arm_deploy_time_ns >= 0) || !(p.arm_retract_time_ns >= 0))
    throw ArgumentError("feeding: arm times must be >= 0");
  for (std::size_t i = 0; i < p.targets.size(); ++i) {
    const double m = p.targets[i].portion_kg;
    if (!(m >= 0.08 && m <= 0.3))
      throw ArgumentError("feeding: portion " + std::to_string(i) + " of " +
                          std::to_string(m) + " kg; expected 0.08 to 0.3 kg");
    if (p.targets[i].row != 0 && p.targets[i].row != 1)
      throw ArgumentError("feeding: portion " + std::to_string(i) + " on row " +
                          std::to_string(p.targets[i].row) + "; expected 0 or 1");
  }
  if (p.arms.size() > 2) {
    throw ArgumentError("feeding: " + std::to_string(p.arms.size()) + " arms; expected at most 2");
  }
  if (!(p.joint_tolerance > 0.0)) throw ArgumentError("feeding: joint_tolerance must be > 0");
  for (std::size_t a = 0; a < p.arms.size(); ++a) {
    const std::string why = ArmIkSupport(p.arms[a]);
    if (!why.empty()) throw ArgumentError("feeding: arm '" + p.arms[a].name + "': " + why);
    const int row = ArmRow(p.arms[a]);
    if (row_arm_[static_cast<std::size_t>(row)] >= 0) {
      throw ArgumentError("feeding: arms '" + p.arms[static_cast<std::size_t>(row_arm_[static_cast<std::size_t>(row)])].name +
                          "' and '" + p.arms[a].name + "' are on the same side; expected one arm per side");
    }
    row_arm_[static_cast<std::size_t>(row)] = static_cast<int>(a);
    const ArmChain& c = p.arms[a];
    if (c.joints[0].type == ArmJointType::kPrismatic) {
      const Eigen::Vector3d d0 = (c.joints[0].origin.linear() * c.joints[0].axis);
      const Eigen::Vector3d d1 = (c.LinkPose(1, ArmPositions::Zero()).linear() * c.joints[1].axis);
      first_joint_[a] = std::fabs(d0.z()) > std::fabs(d1.z()) ? 0 : 1;
    } else {
      first_joint_[a] = p.revolute_staged ? 1 : -1;
    }
  }
  if (!p.arms.empty()) {
    for (std::size_t i = 0; i < p.targets.size(); ++i) {
      if (row_arm_[static_cast<std::size_t>(p.targets[i].row)] < 0) {
        throw ArgumentError("feeding: portion " + std::to_string(i) + " is on row " +
                            std::to_string(p.targets[i].row) + " (" +
                            (p.targets[i].row == 0 ? "right" : "left") +
                            " of the lane), and no arm reaches that side");
      }
    }
  }
  skip_.assign(p.targets.size(), false);
}

double FeedingSequencer::OutletS(const Pose2& q) const {
  const double c = std::cos(q.yaw_rad), s = std::sin(q.yaw_rad);
  const Vec2 o(q.x_m + c * p_.outlet_offset_m.x() - s * p_.outlet_offset_m.y(),
               q.y_m + s * p_.outlet_offset_m.x() + c * p_.outlet_offset_m.y());
  return (o - p_.row_origin).dot(Vec2(std::cos(p_.row_angle_rad), std::sin(p_.row_angle_rad)));
}

double FeedingSequencer::TargetS(const Pose2& est, std::size_t k) const {
  if (p_.arms.empty()) return OutletS(est);
  const int a = row_arm_[static_cast<std::size_t>(p_.targets[k].row)];
  const Vec2 o = ArmOutletXY(p_.arms[static_cast<std::size_t>(a)], p_.arm_mount,
                             q_meas_[a], est);
  return (o - p_.row_origin).dot(Vec2(std::cos(p_.row_angle_rad), std::sin(p_.row_angle_rad)));
}

void FeedingSequencer::Hold(TimeNs t) {
  if (!started_) return;
  if (phase_ == FeedingPhase::kFeeding && dispensing_) {
    dispensed_kg_ += rate_prev_ * ToSeconds(t - last_t_);
  }
  rate_prev_ = 0.0;
  last_t_ = t;
}

void FeedingSequencer::PlanDeploy(TimeNs t, const Pose2& est) {
  for (std::size_t a = 0; a < p_.arms.size(); ++a) {
    const int row = ArmRow(p_.arms[a]);
    bool needed = false;
    for (const FeedingTarget& tg : p_.targets) needed = needed || tg.row == row;
    active_[a] = false;
    target_[a] = ArmPositions::Zero();
    if (!needed) continue;
    const ArmIkSolution ik =
        ArmDeployIk(p_.arms[a], p_.arm_mount, p_.rows[static_cast<std::size_t>(row)],
                    p_.row_origin, p_.row_angle_rad, est, p_.elbow);
    if (!ik.reachable) {
      HealthWarning w;
      w.kind = HealthWarning::Kind::kArmUnreachable;
      w.t_ns = t;
      w.value = ik.reach_needed_m;
      w.message = "arm '" + p_.arms[a].name + "' cannot reach row " + std::to_string(row) +
                  "'s placement (d " + Num(p_.rows[static_cast<std::size_t>(row)].placement_d_m) +
                  " m, height " + Num(p_.rows[static_cast<std::size_t>(row)].outlet_z_m) +
                  " m): " + ik.problem + "; its portions are skipped";
      warnings_.push_back(w);
      for (std::size_t k = 0; k < p_.targets.size(); ++k) {
        if (p_.targets[k].row == row) skip_[k] = true;
      }
      continue;
    }
    active_[a] = true;
    target_[a] = ik.q;
  }
}

bool FeedingSequencer::Arrived() const {
  if (!arm_valid_) return false;
  for (std::size_t a = 0; a < p_.arms.size(); ++a) {
    for (int k = 0; k < 2; ++k) {
      if (std::fabs(q_meas_[a][k] - command_[a][k]) > p_.joint_tolerance) return false;
    }
  }
  return true;
}

void FeedingSequencer::WriteArms(Controlled* out) const {
  for (std::size_t a = 0; a < p_.arms.size(); ++a) {
    ArmJointCommand(*out, static_cast<int>(a), 0) = command_[a][0];
    ArmJointCommand(*out, static_cast<int>(a), 1) = command_[a][1];
  }
}

void FeedingSequencer::Step(TimeNs t, const Pose2& est, const Controlled& tracked,
                            Controlled* out) {
  Step(t, est, ArmMeasurement{}, tracked, out);
}

void FeedingSequencer::Step(TimeNs t, const Pose2& est, const ArmMeasurement& arm,
                            const Controlled& tracked, Controlled* out) {
  if (!started_) {
    started_ = true;
    last_t_ = t;
  }
  const double dt = ToSeconds(t - last_t_);
  last_t_ = t;
  for (int a = 0; a < 2; ++a) {
    q_meas_[a] = ArmPositions(ArmJointPosition(arm, a, 0), ArmJointPosition(arm, a, 1));
  }
  arm_valid_ = arm.valid;
  StepPhases(t, dt, est, tracked, out);
  // Standing for the arms, the vehicle does not steer: the steer demand
  // stays what it was when the vehicle stopped (steering a vehicle at rest
  // only scrubs its tyres).
  const bool standing =
      phase_ == FeedingPhase::kDeploying || phase_ == FeedingPhase::kRetracting;
  if (standing && was_standing_) out->steer_cmd_rad = held_steer_rad_;
  if (!standing || !was_standing_) held_steer_rad_ = out->steer_cmd_rad;
  was_standing_ = standing;
  WriteArms(out);
}

void FeedingSequencer::StepPhases(TimeNs t, double dt, const Pose2& est,
                                  const Controlled& tracked, Controlled* out) {
  *out = tracked;
  out->dispense_rate_kgps = 0.0;
  double portion_rate = 0.0;
  const bool arms = !p_.arms.empty();
  const double s = OutletS(est);
  switch (phase_) {
    case FeedingPhase::kApproach: {
      // With arms the entry is where the first portion's outlet (at its
      // folded position's x) reaches the entry margin.
      const double entry = arms ? TargetS(est, 0) : s;
      if (p_.targets.empty() || entry >= p_.entry_s_m) {
        phase_ = FeedingPhase::kDeploying;
        phase_start_ = t;
        out->speed_cmd_mps = 0.0;
        if (arms) {
          PlanDeploy(t, est);
          stage_ = 0;
          for (std::size_t a = 0; a < p_.arms.size(); ++a) {
            command_[a] = ArmPositions::Zero();
            if (!active_[a]) continue;
            if (first_joint_[a] >= 0) {
              command_[a][first_joint_[a]] = target_[a][first_joint_[a]];
            } else {
              command_[a] = target_[a];
            }
          }
        }
      }
      break;
    }
    case FeedingPhase::kDeploying:
      out->speed_cmd_mps = 0.0;
      if (!arms) {
        if (t - phase_start_ >= p_.arm_deploy_time_ns) phase_ = FeedingPhase::kFeeding;
        break;
      }
      {
        if (Arrived() && t > phase_start_) {
          if (stage_ == 0) {
            stage_ = 1;
            for (std::size_t a = 0; a < p_.arms.size(); ++a) command_[a] = target_[a];
          } else {
            phase_ = FeedingPhase::kFeeding;
          }
        }
      }
      break;
    case FeedingPhase::kFeeding: {
      out->speed_cmd_mps = std::min(tracked.speed_cmd_mps, p_.feeding_speed_mps);
      if (dispensing_) dispensed_kg_ += rate_prev_ * dt;
      while (next_ < p_.targets.size() && skip_[next_] && !dispensing_) ++next_;
      if (next_ < p_.targets.size()) {
        const FeedingTarget& tg = p_.targets[next_];
        if (dispensing_ && dispensed_kg_ >= tg.portion_kg - 1e-12) {
          dispensing_ = false;
          dispensed_kg_ = 0.0;
          ++next_;
        } else if (!dispensing_) {
          const double flow_s = tg.portion_kg / p_.dispense_rate_kgps;
          const double lead = 0.5 * out->speed_cmd_mps * flow_s;
          if (TargetS(est, next_) >= tg.centre_s_m - lead) dispensing_ = true;
        }
        if (dispensing_) {
          // Flow at q; the last step of a portion (of the control period,
          // taken as the last step's length) flows only what remains.
          const double rest = p_.targets[next_].portion_kg - dispensed_kg_;
          const double step = dt > 0.0 ? dt : 0.05;
          out->dispense_rate_kgps = std::min(p_.dispense_rate_kgps, rest / step);
        }
      }
      portion_rate = out->dispense_rate_kgps;
      out->dispense_rate_kgps += p_.bulk_rate_kgps;
      bool past_exit = s >= p_.exit_s_m;
      if (arms) {
        // Every deployed outlet past the exit.
        past_exit = true;
        for (std::size_t a = 0; a < p_.arms.size(); ++a) {
          const Vec2 o = ArmOutletXY(p_.arms[a], p_.arm_mount, q_meas_[a], est);
          const double so = (o - p_.row_origin).dot(
              Vec2(std::cos(p_.row_angle_rad), std::sin(p_.row_angle_rad)));
          if (active_[a] && so < p_.exit_s_m) past_exit = false;
        }
      }
      if (next_ >= p_.targets.size() && past_exit) {
        phase_ = FeedingPhase::kRetracting;
        phase_start_ = t;
        out->speed_cmd_mps = 0.0;
        out->dispense_rate_kgps = 0.0;  // the outlet closes at the exit
        portion_rate = 0.0;
        if (arms) {
          stage_ = 0;
          for (std::size_t a = 0; a < p_.arms.size(); ++a) {
            if (first_joint_[a] >= 0) {
              command_[a][1 - first_joint_[a]] = 0.0;
            } else {
              command_[a] = ArmPositions::Zero();
            }
          }
        }
      }
      break;
    }
    case FeedingPhase::kRetracting:
      out->speed_cmd_mps = 0.0;
      if (!arms) {
        if (t - phase_start_ >= p_.arm_retract_time_ns) phase_ = FeedingPhase::kDone;
        break;
      }
      {
        if (Arrived() && t > phase_start_) {
          if (stage_ == 0) {
            stage_ = 1;
            for (std::size_t a = 0; a < p_.arms.size(); ++a) command_[a] = ArmPositions::Zero();
          } else {
            phase_ = FeedingPhase::kDone;
          }
        }
      }
      break;
    case FeedingPhase::kDone:
      break;
  }
  rate_prev_ = portion_rate;
}

}  // namespace furrow
