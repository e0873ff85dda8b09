#pragma once
// Test helpers: integrate a Plant at tight tolerances.
#include <vector>

#include "furrow/plant/plant.h"
#include "furrow/sim/integrator.h"

namespace furrow::testing_util {

class PlantOde final : public OdeSystem {
 public:
  explicit PlantOde(Plant& p) : p_(p) {}
  int num_states() const override { return p_.num_states(); }
  void Rhs(double t, const double* x, double* xd) override {
    p_.Derivatives(t, x, xd);
  }
  bool Jacobian(double t, const double* x, double* jac) override {
    return p_.Jacobian(t, x, jac);
  }

 private:
  Plant& p_;
};

inline IntegratorOptions Tight(
    double rtol = 1e-10,
    IntegratorOptions::Method method = IntegratorOptions{}.method) {
  IntegratorOptions o;
  o.method = method;
  o.rel_tol = rtol;
  o.abs_tol = rtol * 1e-2;
  o.max_num_steps = 5000000;
  return o;
}

/// Integrates plant (with its held inputs) from its initial state to t_end
/// and returns the final state.
inline std::vector<double> Simulate(
    Plant& plant, double t_end, double rtol = 1e-10,
    IntegratorOptions::Method method = IntegratorOptions{}.method) {
  PlantOde ode(plant);
  Integrator integ(ode, Tight(rtol, method));
  std::vector<double> x(static_cast<std::size_t>(plant.num_states()));
  plant.InitialState(x.data());
  plant.UpdateModes(0.0, x.data());
  integ.Initialize(0.0, x.data());
  if (integ.AdvanceTo(t_end) != AdvanceStatus::kReachedStop) {
    return {};
  }
  return std::vector<double>(integ.state(), integ.state() + x.size());
}

}  // namespace furrow::testing_util
