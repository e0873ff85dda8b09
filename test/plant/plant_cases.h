#pragma once
// Test fixtures shared by the plant right-hand-side tests: parameter
// variants of every vehicle model that between them take every branch of
// the right-hand sides (front and rear steering, speed and torque drive,
// Fiala and linear tyres, Ackermann, blending on and off, acceleration
// limits, friction patches under some wheels), hand-picked states at the
// branches and kinks, and seeded random states within sensible ranges.
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "furrow/core/angles.h"
#include "furrow/core/contract.h"
#include "furrow/plant/plant.h"
#include "furrow/plant/terrain.h"
#include "furrow/plant/vehicle.h"

namespace furrow::plant_cases {

/// Every model, in VehicleModel order.
inline constexpr VehicleModel kModels[] = {
    VehicleModel::kKinematicBicycle, VehicleModel::kDynamicBicycle,
    VehicleModel::kFourWheel, VehicleModel::kDifferentialDrive};

/// A half-plane patch y >= y0_m (within +/-100 m) with friction mu.
inline FrictionMap WithPatch(double default_mu, double y0_m, double mu) {
  FrictionMap map(default_mu);
  map.AddRegion(FrictionRegion{"patch",
                               {Vec2(-100.0, y0_m), Vec2(100.0, y0_m),
                                Vec2(100.0, 100.0), Vec2(-100.0, 100.0)},
                               mu});
  return map;
}

/// Number of parameter variants of a model.
inline int NumVariants(VehicleModel m) {
  switch (m) {
    case VehicleModel::kKinematicBicycle: return 3;
    case VehicleModel::kDynamicBicycle: return 6;
    case VehicleModel::kFourWheel: return 5;
    case VehicleModel::kDifferentialDrive: return 3;
  }
  return 0;
}

/// The vehicle spec of a model's parameter variant (see the comments).
inline VehicleSpec VariantSpec(VehicleModel m, int variant) {
  VehicleSpec s;
  s.model = m;
  switch (m) {
    case VehicleModel::kKinematicBicycle: {
      KinematicBicycleParams& p = s.kinematic;
      if (variant == 1) p.steer_axle = SteerAxle::kRear;  // 0: defaults
      if (variant == 2) {  // slow servos: rate and acceleration limits
        p.steer_rate_max_radps = 0.5;
        p.accel_max_mps2 = 0.4;
      }
      break;
    }
    case VehicleModel::kDynamicBicycle: {
      DynamicBicycleParams& p = s.dynamic;  // 0: defaults (front, Fiala)
      if (variant == 1) p.steer_axle = SteerAxle::kRear;
      if (variant == 2) p.drive.mode = DriveMode::kTorque;
      if (variant == 3) {  // linear tyres, one per axle, no blending
        p.tyre_model = TyreModel::kLinear;
        p.tyres_per_axle = 1;
        p.blend_low_mps = p.blend_high_mps = 0.0;
      }
      if (variant == 4) {  // a slippery patch, an offset CG
        p.terrain = WithPatch(0.7, 0.5, 0.2);
        p.cg_shift_back_m = 0.15;
        p.drive.max_accel_mps2 = 2.5;
      }
      if (variant == 5) {  // rear steer, torque drive with a force limit,
                           // a step from kinematic to dynamic at 0.4 m/s
        p.steer_axle = SteerAxle::kRear;
        p.drive.mode = DriveMode::kTorque;
        p.drive.max_accel_mps2 = 2.0;
        p.blend_low_mps = p.blend_high_mps = 0.4;
      }
      break;
    }
    case VehicleModel::kFourWheel: {
      FourWheelParams& p = s.four_wheel;  // 0: defaults (equal steer, Fiala)
      if (variant == 1) p.ackermann = true;
      if (variant == 2) {
        p.ackermann = true;
        p.drive.mode = DriveMode::kTorque;
        p.drive.max_accel_mps2 = 1.5;
      }
      if (variant == 3) {
        p.tyre_model = TyreModel::kLinear;
        p.drive.max_accel_mps2 = 0.8;
      }
      if (variant == 4) {  // a slippery patch under the left wheels at y = 0
        p.terrain = WithPatch(0.7, 0.1, 0.25);
        p.ackermann = true;
      }
      break;
    }
    case VehicleModel::kDifferentialDrive: {
      DifferentialDriveParams& p = s.differential;  // 0: defaults
      if (variant == 1) {
        p.wheel_x_m = {0.0};
        p.speed_steer_commands = true;
      }
      if (variant == 2) {
        p.wheel_x_m = {0.4, 0.0, -0.4};
        p.drive.max_accel_mps2 = 0.8;
        p.terrain = WithPatch(0.8, 0.1, 0.3);
      }
      break;
    }
  }
  return s;
}

/// The plant of a model's parameter variant.
inline std::unique_ptr<Plant> MakeVariant(VehicleModel m, int variant) {
  return MakePlant(VariantSpec(m, variant));
}

/// Number of states of a model.
inline int NumStates(VehicleModel m) {
  switch (m) {
    case VehicleModel::kKinematicBicycle: return KinematicBicycle::kNumStates;
    case VehicleModel::kDynamicBicycle: return DynamicBicycle::kNumStates;
    case VehicleModel::kFourWheel: return FourWheelVehicle::kNumStates;
    case VehicleModel::kDifferentialDrive:
      return DifferentialDrive::kNumStates;
  }
  return 0;
}

/// One evaluation point: a plant variant, held inputs and a state.
struct Case {
  VehicleModel model;
  int variant;
  std::string what;
  Controlled u;
  std::vector<double> x;
};

inline Controlled Inputs(double speed, double steer, double left = 0.0,
                         double right = 0.0, double dispense = 0.0,
                         double torque = 0.0) {
  Controlled c;
  c.speed_cmd_mps = speed;
  c.steer_cmd_rad = steer;
  c.left_speed_cmd_mps = left;
  c.right_speed_cmd_mps = right;
  c.dispense_rate_kgps = dispense;
  c.drive_torque_cmd_nm = torque;
  return c;
}

/// Hand-picked states of one model (applied to each of its variants): at
/// rest, in the low-speed blend, cruising, sliding (Fiala saturation), at
/// the traction limit, reversing, with wheels unloaded, and so on.
inline std::vector<Case> SpecialCases(VehicleModel m) {
  std::vector<Case> c;
  auto add = [&](const char* what, Controlled u, std::vector<double> x) {
    c.push_back(Case{m, 0, what, u, std::move(x)});
  };
  switch (m) {
    case VehicleModel::kKinematicBicycle:
      // x, y, yaw, steer, speed, distance
      add("rest", Inputs(0, 0), {0, 0, 0, 0, 0, 0});
      add("moving", Inputs(0.2, 0.1), {1.0, 2.0, 0.3, 0.05, 0.19, 4.0});
      add("commands beyond the limits", Inputs(5.0, 1.2),
          {-3.0, 7.0, 2.5, -0.4, 0.5, 10.0});
      add("reversing", Inputs(-0.5, -0.3), {0.5, -1.0, -2.0, 0.2, -0.3, 2.0});
      add("steer at its limit", Inputs(-5.0, -1.2),
          {0.0, 0.0, 3.0, -0.5235987755982988, -1.0, 1.0});
      break;
    case VehicleModel::kDynamicBicycle:
      // x, y, yaw, u, v, r, steer, distance, wheel f, wheel r, drive force
      add("rest", Inputs(0, 0), std::vector<double>(11, 0.0));
      add("rest with a steer command", Inputs(0, 0.3, 0, 0, 0, 50.0),
          {1, 1, 0.5, 0, 0, 0, 0.1, 0, 0, 0, 0});
      add("below the blend", Inputs(0.2, 0.2, 0, 0, 0, 40.0),
          {2, -1, 0.1, 0.1, 0.005, 0.02, 0.15, 3, 1, 1, 80});
      add("in the blend", Inputs(0.5, 0.2, 0, 0, 0, 60.0),
          {2, -1, 0.1, 0.45, 0.01, 0.05, 0.2, 3, 1, 1, 120});
      add("cruising", Inputs(1.5, 0.05, 0, 0, 0, 30.0),
          {1, 2, 0.3, 1.5, -0.02, 0.06, 0.05, 4, 10, 11, 60});
      add("sliding (Fiala saturation)", Inputs(2.0, 0.5, 0, 0, 0, 200.0),
          {0, 0, -1, 2.0, 0.8, 0.5, 0.4, 5, 0, 0, 400});
      add("traction limit", Inputs(2.0, -0.1, 0, 0, 0, 800.0),
          {0, 0, 1, 0.62, -0.05, -0.1, -0.1, 5, 0, 0, 1500});
      add("reversing", Inputs(-1.0, -0.2, 0, 0, 0, -100.0),
          {3, 3, 2, -1.0, 0.05, -0.1, -0.2, 5, -3, -3, -200});
      add("front axle unloaded", Inputs(2.0, 0.1, 0, 0, 0, 3000.0),
          {0, 0, 0, 1.0, 0.02, 0.05, 0.1, 0, 0, 0, 5000});
      add("sideways at u = 0", Inputs(0, 0),
          {0, 0, 0, 0, 0.3, 0, 0, 0, 0, 0, 0});
      add("on the patch", Inputs(1.0, 0.1, 0, 0, 0, 100.0),
          {0, 0.6, 0.2, 1.0, 0.02, 0.1, 0.1, 0, 0, 0, 100});
      break;
    case VehicleModel::kFourWheel:
      // x, y, yaw, u, v, r, roll, roll rate, steer, payload, wheels FL FR
      // RL RR, distance, drive force
      add("rest", Inputs(0, 0), std::vector<double>(16, 0.0));
      add("moving, dispensing", Inputs(0.25, 0.1, 0, 0, 0.5, 40.0),
          {0, 0, 0.3, 0.25, -0.002, 0.02, 0.001, 0.0, 0.1, 300, 0, 0, 0, 0, 1,
           60});
      add("in the blend", Inputs(0.2, 0.2, 0, 0, 0, 30.0),
          {0, 0, 0, 0.1, 0.001, 0.02, 0.0, 0.0, 0.15, 100, 0, 0, 0, 0, 1, 30});
      add("tank nearly empty", Inputs(0.5, 0.0, 0, 0, 1.0, 20.0),
          {0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0.004, 0, 0, 0, 0, 0, 20});
      add("tank below empty", Inputs(0.5, 0.0, 0, 0, 1.0, 20.0),
          {0, 0, 0, 0.5, 0, 0, 0, 0, 0, -0.001, 0, 0, 0, 0, 0, 20});
      add("sliding (Fiala saturation)", Inputs(1.5, 0.5, 0, 0, 0, 300.0),
          {0, 0, 1, 1.5, 0.5, 0.8, 0.02, 0.1, 0.5, 200, 0, 0, 0, 0, 0, 500});
      add("wheels lifted by roll", Inputs(1.0, 0.3, 0, 0, 0, 100.0),
          {0, 0, 0, 1.0, 0.1, 0.3, 0.3, 2.0, 0.3, 500, 0, 0, 0, 0, 0, 100});
      add("steering right", Inputs(0.8, -0.4, 0, 0, 0, 50.0),
          {0, 0, -0.5, 0.8, -0.01, -0.2, -0.005, -0.01, -0.3, 50, 0, 0, 0, 0,
           0, 50});
      add("straight", Inputs(1.0, 0.0, 0, 0, 0, 10.0),
          {0, 0, 0, 1.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 10});
      add("traction limit", Inputs(5.0, 0.1, 0, 0, 0, 2000.0),
          {0, 0, 0, 0.5, 0.01, 0.05, 0.0, 0.0, 0.1, 600, 0, 0, 0, 0, 0, 8000});
      add("reversing", Inputs(-1.0, 0.2, 0, 0, 0, -100.0),
          {0, 0, 2, -1.0, 0.02, -0.1, 0.01, 0, 0.2, 150, 0, 0, 0, 0, 0, -100});
      add("dispense rate negative", Inputs(0.3, 0.0, 0, 0, -1.0, 0.0),
          {0, 0, 0, 0.3, 0, 0, 0, 0, 0, 10, 0, 0, 0, 0, 0, 0});
      break;
    case VehicleModel::kDifferentialDrive:
      // x, y, yaw, u, v, r, s_L, s_R, wheel L, wheel R, distance
      add("rest", Inputs(0, 0), std::vector<double>(11, 0.0));
      add("moving", Inputs(0.5, 0.1, 0.45, 0.55),
          {0, 0, 0.3, 0.5, -0.01, 0.15, 0.45, 0.55, 0, 0, 0});
      add("sliding", Inputs(1.0, 0.3, 1.0, 0.2),
          {0, 0, 0, 0.2, 0.1, 0.5, 1.0, 0.2, 0, 0, 0});
      add("small slips", Inputs(0.5, 0.0, 0.5, 0.5),
          {0, 0, 0, 0.5, 0.001, 0.02, 0.51, 0.52, 0, 0, 0});
      add("commands beyond the limits", Inputs(3.0, 0.5, -4.0, 4.0),
          {0, 0.5, 0, 0.1, 0, 0, -0.5, 0.5, 0, 0, 0});
      add("reversing", Inputs(-0.5, -0.2, -0.5, -0.4),
          {0, -2, 1, -0.4, 0.02, 0.1, -0.45, -0.4, 0, 0, 0});
      break;
  }
  return c;
}

/// Uniform in [lo, hi), from the generator's raw 64-bit output (the same
/// sequence on every platform, unlike std::uniform_real_distribution).
inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

/// A random state and inputs of a model within sensible ranges (speeds to a
/// few m/s, steer within the limits, small side slip and roll).
inline Case RandomCase(VehicleModel m, int variant, std::mt19937_64& rng) {
  Case c{m, variant, "random", Controlled{}, {}};
  auto U = [&](double lo, double hi) { return Uniform(rng, lo, hi); };
  const double pose_x = U(-50, 50), pose_y = U(-50, 50), yaw = U(-kPi, kPi);
  switch (m) {
    case VehicleModel::kKinematicBicycle:
      c.x = {pose_x, pose_y, yaw, U(-0.5, 0.5), U(-1.2, 1.2), U(0, 100)};
      c.u = Inputs(U(-1.3, 1.3), U(-0.6, 0.6));
      break;
    case VehicleModel::kDynamicBicycle:
      c.x = {pose_x, pose_y, yaw, U(-3, 3), U(-0.4, 0.4), U(-1, 1),
             U(-0.5, 0.5), U(0, 100), U(-50, 50), U(-50, 50), U(-1500, 1500)};
      c.u = Inputs(U(-2.3, 2.3), U(-0.6, 0.6), 0, 0, 0, U(-500, 500));
      break;
    case VehicleModel::kFourWheel:
      c.x = {pose_x, pose_y, yaw, U(-2, 2), U(-0.3, 0.3), U(-0.8, 0.8),
             U(-0.05, 0.05), U(-0.5, 0.5), U(-0.5, 0.5), U(0.5, 600),
             U(-50, 50), U(-50, 50), U(-50, 50), U(-50, 50), U(0, 100),
             U(-1500, 1500)};
      c.u = Inputs(U(-2.3, 2.3), U(-0.6, 0.6), 0, 0, U(0, 2), U(-400, 400));
      break;
    case VehicleModel::kDifferentialDrive:
      c.x = {pose_x, pose_y, yaw, U(-1, 1), U(-0.2, 0.2), U(-1, 1),
             U(-1.2, 1.2), U(-1.2, 1.2), U(-50, 50), U(-50, 50), U(0, 100)};
      c.u = Inputs(U(-1.5, 1.5), U(-0.6, 0.6), U(-2.3, 2.3), U(-2.3, 2.3));
      break;
  }
  return c;
}

/// The plant of a case, with its inputs held and its friction modes set
/// for the case's state.
inline std::unique_ptr<Plant> PlantFor(const Case& c) {
  std::unique_ptr<Plant> p = MakeVariant(c.model, c.variant);
  p->SetInputs(c.u);
  p->UpdateModes(0.0, c.x.data());
  return p;
}

}  // namespace furrow::plant_cases
