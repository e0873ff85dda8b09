#pragma once
/// @file
/// A vehicle plant carrying feeding arms: the vehicle's own ODE, and the
/// arms' joints following their commands (the contract's arm_*_cmd) with
/// trapezoidal velocity and acceleration limits (TrapezoidalMotion,
/// furrow/plant/joint_motion.h).
///
/// The joints are part of the plant's state in time, but not of the ODE
/// state vector: each joint's motion is piecewise constant acceleration,
/// so its position at any instant is known in closed form from the command
/// instant on. Integrating q'' = a(t) numerically would add only error and
/// switching events, and the vehicle's ODE does not depend on the arms (an
/// arm of 12 kg moves the CG of a 359 to 959 kg vehicle by under 1 cm;
/// that coupling is neglected). Outputs(t) writes the joints' positions at
/// exactly t, wherever the co-simulator samples (its dense output, or a
/// stop), so an observer sees the same value whether the integrator stops
/// there or not.
///
/// A command beyond a joint's limits is taken to the limit (the joint's
/// end stop). A joint starts at rest at 0, the folded position, which must
/// lie within its limits.

#include <array>
#include <memory>
#include <vector>

#include "furrow/core/arm_chain.h"
#include "furrow/plant/joint_motion.h"
#include "furrow/plant/plant.h"

namespace furrow {

/// The most arms a vehicle carries (the contract's arms A and B).
inline constexpr int kMaxArms = 2;

/// A vehicle plant with up to kMaxArms two-joint arms.
class ArmedPlant final : public Plant {
 public:
  /// Takes the vehicle; `arms` (1 or 2) must have joints with
  /// max_velocity > 0, max_acceleration > 0 and 0 within their limits;
  /// throws ArgumentError naming the joint otherwise.
  ArmedPlant(std::unique_ptr<Plant> vehicle, const std::vector<ArmChain>& arms);

  int num_states() const override { return vehicle_->num_states(); }
  void InitialState(double* x) const override { vehicle_->InitialState(x); }
  void SetInputs(const Controlled& u) override { SetInputsAt(last_input_t_s_, u); }
  void SetInputsAt(double t_s, const Controlled& u) override;
  void Derivatives(double t_s, const double* x, double* xdot) const override {
    vehicle_->Derivatives(t_s, x, xdot);
  }
  bool Jacobian(double t_s, const double* x, double* jac) const override {
    return vehicle_->Jacobian(t_s, x, jac);
  }
  void Outputs(double t_s, const double* x, PlantOutputs* y) const override;
  int num_roots() const override { return vehicle_->num_roots(); }
  void Roots(double t_s, const double* x, double* g) const override {
    vehicle_->Roots(t_s, x, g);
  }
  bool UpdateModes(double t_s, const double* x) override {
    return vehicle_->UpdateModes(t_s, x);
  }
  Pose2 ReferencePose(const double* x) const override { return vehicle_->ReferencePose(x); }

  /// Joint `joint` (0, 1) of arm `arm` at time t_s.
  JointState Joint(int arm, int joint, double t_s) const;

 private:
  std::unique_ptr<Plant> vehicle_;
  int num_arms_ = 0;
  std::array<double, 2 * kMaxArms> lower_{}, upper_{};
  std::vector<TrapezoidalMotion> joints_;  // arm * 2 + joint
  double last_input_t_s_ = 0.0;
};

}  // namespace furrow
