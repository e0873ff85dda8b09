#pragma once
/// @file
/// The continuous-time side of a co-model: a plant is an ODE system whose
/// inputs are the contract's controlled variables (held constant between
/// events) and whose outputs are sampled by sensor tasks and observers.

#include <array>
#include <limits>

#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"

namespace furrow {

/// Wheel positions in PlantOutputs' per-wheel arrays.
enum WheelIndex { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

/// The plant's true outputs at one instant: what sensors sample and what
/// metrics and loggers record. Controllers never see these directly.
/// Quantities a model does not have are 0 (NaN for wheel data it lacks).
struct PlantOutputs {
  double t_s = 0.0;          ///< Time of the sample.
  double x_m = 0.0;          ///< Reference point x (see the model's docs:
                             ///< the fixed-axle centre for the kinematic
                             ///< bicycle, the CG for dynamic models).
  double y_m = 0.0;          ///< Reference point y.
  double yaw_rad = 0.0;      ///< Heading, wrapped to (-pi, pi].
  double speed_mps = 0.0;    ///< Longitudinal (body x) speed of the
                             ///< reference point, u.
  double lateral_speed_mps = 0.0;  ///< Lateral (body y) speed, v.
  double steer_rad = 0.0;    ///< Actual road-wheel steer angle (mean of
                             ///< left and right where they differ).
  double yaw_rate_radps = 0.0;   ///< r.
  double roll_rad = 0.0;         ///< Body roll (+ = right side down).
  double roll_rate_radps = 0.0;  ///< Roll rate.
  double distance_m = 0.0;   ///< Path length of the reference point.
  double mass_kg = 0.0;      ///< Current total mass (vehicle + payload).
  double payload_kg = 0.0;   ///< Current payload mass.
  double cg_to_front_m = 0.0;  ///< a: CG to front axle (dynamic models).
  double cg_to_rear_m = 0.0;   ///< b: CG to rear axle.
  /// The chassis point: the body-fixed point that is the reference point at
  /// the initial payload. Sensors, arms and collision shapes are mounted
  /// relative to it. It equals (x_m, y_m) for models whose CG does not move
  /// in the body; for FourWheelVehicle it is the CG less (b(t) - b(0))
  /// along the heading (b = cg_to_rear_m), so it moves with the chassis
  /// while the CG moves in the body as the tank drains.
  double chassis_x_m = 0.0;
  double chassis_y_m = 0.0;    ///< Chassis point y (see chassis_x_m).
  /// Per wheel (WheelIndex order): rotation angle (rad, + rolling forward),
  /// vertical load (N), effective rolling radius (m), friction coefficient.
  std::array<double, 4> wheel_angle_rad{};
  std::array<double, 4> wheel_load_n{};
  std::array<double, 4> wheel_radius_m{};
  std::array<double, 4> wheel_mu{};
  /// Feeding arms' true joint positions (m or rad), in the order of the
  /// contract's arm commands: arm A q1, q2, arm B q1, q2 (0 without arms).
  std::array<double, 4> arm_q{};
};

/// A continuous-time plant: x' = f(x, u) with u the held Controlled values.
/// Implementations document their states, inputs, parameters and equations.
class Plant {
 public:
  virtual ~Plant() = default;
  /// Number of continuous states, > 0.
  virtual int num_states() const = 0;
  /// Writes the initial state (length num_states()).
  virtual void InitialState(double* x) const = 0;
  /// Sets the held inputs (zero-order hold until the next call).
  virtual void SetInputs(const Controlled& u) = 0;
  /// Sets the held inputs at time t_s (what the co-simulator calls): the
  /// default ignores the time. A plant part that follows its command by a
  /// profile in time (ArmedPlant's joints) needs it.
  virtual void SetInputsAt(double /*t_s*/, const Controlled& u) { SetInputs(u); }
  /// Writes x' = f(t, x, u) for the held inputs.
  virtual void Derivatives(double t_s, const double* x, double* xdot) const = 0;
  /// Writes the Jacobian df/dx of Derivatives() at (t, x) for the held
  /// inputs and the current discrete modes, as a dense column-major
  /// num_states() x num_states() matrix: jac[i + j * n] = d xdot_i / d x_j.
  /// Returns true if the plant provides it; false (the default, jac
  /// untouched) means the caller must approximate it, e.g. by differences.
  /// Where f is not differentiable (|x| at 0, a clamp at its bound, a
  /// vehicle at rest) a plant writes the derivative of one adjacent branch;
  /// for finite x the matrix is finite. Must not allocate.
  virtual bool Jacobian(double /*t_s*/, const double* /*x*/,
                        double* /*jac*/) const {
    return false;
  }
  /// Writes the outputs for state x at time t.
  virtual void Outputs(double t_s, const double* x, PlantOutputs* y) const = 0;
  /// Number of state-event root functions (0 for none).
  virtual int num_roots() const { return 0; }
  /// Writes the root functions g(t, x); sign changes are state events.
  virtual void Roots(double /*t_s*/, const double* /*x*/, double* /*g*/) const {}
  /// Called at a located state event (and once at the start, t = 0) so the
  /// plant can update its discrete modes (the friction region under each
  /// wheel). Returns true if the right-hand side changed, so the integrator
  /// must restart there.
  virtual bool UpdateModes(double /*t_s*/, const double* /*x*/) { return false; }
  /// Pose of the chassis point (PlantOutputs::chassis_x_m) for state x: the
  /// pose body-mounted sensors are placed from, and the one their root
  /// functions (tag-reader zones) take. By default the reference point
  /// (every model keeps x, y, yaw as its first three states), which is the
  /// chassis point when the CG does not move in the body; FourWheelVehicle
  /// overrides it with its chassis point.
  virtual Pose2 ReferencePose(const double* x) const {
    return Pose2{x[0], x[1], x[2]};
  }
};

}  // namespace furrow
