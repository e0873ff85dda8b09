#pragma once
/// @file
/// The continuous-time side of a co-model: a plant is an ODE system whose
/// inputs are the contract's controlled variables (held constant between
/// events) and whose outputs are sampled by sensor tasks and observers.

#include "furrow/core/contract.h"

namespace furrow {

/// The plant's true outputs at one instant: what sensors sample and what
/// metrics and loggers record. Controllers never see these directly.
struct PlantOutputs {
  double t_s = 0.0;         ///< Time of the sample.
  double x_m = 0.0;         ///< Reference point (rear-axle centre) x.
  double y_m = 0.0;         ///< Reference point y.
  double yaw_rad = 0.0;     ///< Heading, wrapped to (-pi, pi].
  double speed_mps = 0.0;   ///< Longitudinal speed of the reference point.
  double steer_rad = 0.0;   ///< Actual road-wheel steer angle.
  double yaw_rate_radps = 0.0;  ///< Yaw rate.
  double distance_m = 0.0;  ///< Path length travelled (integral of |speed|).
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
  /// Writes x' = f(t, x, u) for the held inputs.
  virtual void Derivatives(double t_s, const double* x, double* xdot) const = 0;
  /// Writes the outputs for state x at time t.
  virtual void Outputs(double t_s, const double* x, PlantOutputs* y) const = 0;
  /// Number of state-event root functions (0 for none).
  virtual int num_roots() const { return 0; }
  /// Writes the root functions g(t, x); sign changes are state events.
  virtual void Roots(double /*t_s*/, const double* /*x*/, double* /*g*/) const {}
};

}  // namespace furrow
