// Plant::Jacobian of every model (forward-mode automatic differentiation of
// the templated right-hand side) against central differences of
// Derivatives() at seeded random states, finite at the kinks (rest, clamps
// at their bounds, unloaded wheels, an empty tank, tiny speeds), the
// branch it takes at a kink, and no heap allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../sim/counting_allocator.h"  // counts every allocation in g_allocs
#include "plant_cases.h"

namespace furrow {
namespace {

using plant_cases::Case;

std::string Where(const Case& c) {
  return std::string(VehicleModelName(c.model)) + " variant " +
         std::to_string(c.variant) + " (" + c.what + ")";
}

std::vector<double> Rhs(const Plant& p, std::vector<double> x) {
  std::vector<double> xd(x.size());
  p.Derivatives(0.0, x.data(), xd.data());
  return xd;
}

std::vector<double> AdJacobian(const Plant& p, const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<double> jac(n * n, std::nan(""));
  EXPECT_TRUE(p.Jacobian(0.0, x.data(), jac.data()));
  return jac;
}

// Central differences of Derivatives(), column j with the step h_j (the
// step actually taken, after rounding).
std::vector<double> DifferenceJacobian(const Plant& p,
                                       const std::vector<double>& x,
                                       double relative_step) {
  const std::size_t n = x.size();
  std::vector<double> jac(n * n);
  for (std::size_t j = 0; j < n; ++j) {
    const double h = relative_step * std::max(1.0, std::fabs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const std::vector<double> fp = Rhs(p, xp), fm = Rhs(p, xm);
    for (std::size_t i = 0; i < n; ++i) {
      jac[i + j * n] = (fp[i] - fm[i]) / (xp[j] - xm[j]);
    }
  }
  return jac;
}

// Seeded random states of every variant of every model: generic points,
// where every clamp, max() and branch is away from its switching point.
std::vector<Case> RandomCases(int per_variant) {
  std::mt19937_64 rng(977);
  std::vector<Case> cases;
  for (VehicleModel m : plant_cases::kModels) {
    for (int v = 0; v < plant_cases::NumVariants(m); ++v) {
      for (int k = 0; k < per_variant; ++k) {
        cases.push_back(plant_cases::RandomCase(m, v, rng));
      }
    }
  }
  return cases;
}

// The hand-picked states of plant_cases.h (at rest, unloaded wheels,
// commands at the limits, ...) for every variant, and states with tiny
// speeds: the non-differentiable points and their neighbourhood.
std::vector<Case> KinkCases() {
  std::vector<Case> cases;
  for (VehicleModel m : plant_cases::kModels) {
    for (int v = 0; v < plant_cases::NumVariants(m); ++v) {
      for (Case c : plant_cases::SpecialCases(m)) {
        c.variant = v;
        cases.push_back(c);
        // The same state at tiny speeds (just above and far below the
        // point where Atan2 takes the gradient as 0).
        for (double tiny : {1e-120, 1e-200, 5e-324}) {
          Case t = c;
          t.what += " at tiny speed " + std::to_string(tiny);
          if (m == VehicleModel::kKinematicBicycle) {
            t.x[KinematicBicycle::kSpeed] = tiny;
          } else {
            // u, v, r are states 3, 4, 5 of every dynamic model.
            t.x[3] = tiny;
            t.x[4] = -tiny;
            t.x[5] = tiny;
          }
          cases.push_back(t);
        }
      }
    }
  }
  return cases;
}

// The AD Jacobian matches central differences to 1e-5 (relative, and
// absolute for small entries) at generic states of every model. The
// reference is the Richardson extrapolation of the central differences
// with steps 1e-6 and 0.5e-6 (relative to max(1, |x_j|)); where those two
// disagree by more than the tolerance the differences themselves have not
// converged (a kink or a square-root edge, e.g. a tyre at its friction
// ellipse, within reach of the step) and the entry is not compared: such
// entries must stay rare.
TEST(PlantJacobianTest, MatchesCentralDifferencesAtGenericStates) {
  int entries = 0, unconverged = 0;
  for (const Case& c : RandomCases(25)) {
    const auto plant = plant_cases::PlantFor(c);
    const std::size_t n = c.x.size();
    const std::vector<double> ad = AdJacobian(*plant, c.x);
    const std::vector<double> d1 = DifferenceJacobian(*plant, c.x, 1e-6);
    const std::vector<double> d2 = DifferenceJacobian(*plant, c.x, 0.5e-6);
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = i + j * n;
        const double reference = (4.0 * d2[k] - d1[k]) / 3.0;
        const double tol = 1e-5 * std::max(1.0, std::fabs(reference));
        ++entries;
        if (!(std::fabs(d2[k] - d1[k]) <= tol)) {
          ++unconverged;
          continue;
        }
        ASSERT_NEAR(ad[k], reference, tol)
            << Where(c) << ": d xdot[" << i << "] / d x[" << j << "]";
      }
    }
  }
  RecordProperty("entries", entries);
  RecordProperty("unconverged", unconverged);
  EXPECT_GT(entries, 50000);
  EXPECT_LT(unconverged, entries / 1000) << unconverged << " of " << entries;
}

// At the kinks the Jacobian is finite (a derivative of one adjacent
// branch), never NaN or inf: at rest, at tiny speeds, with wheels lifted,
// at the traction limit, with commands beyond the limits.
TEST(PlantJacobianTest, FiniteAtTheKinks) {
  int cases = 0;
  for (const Case& c : KinkCases()) {
    const auto plant = plant_cases::PlantFor(c);
    const std::size_t n = c.x.size();
    const std::vector<double> ad = AdJacobian(*plant, c.x);
    for (std::size_t k = 0; k < n * n; ++k) {
      ASSERT_TRUE(std::isfinite(ad[k]))
          << Where(c) << ": d xdot[" << k % n << "] / d x[" << k / n
          << "] = " << ad[k];
    }
    ++cases;
  }
  EXPECT_GT(cases, 500);
}

// At rest the distance rate |u| (kinematic bicycle) takes the u >= 0
// branch, and hypot(u, v) (the other models) a zero gradient; the slip
// angles, undefined at rest, contribute nothing.
TEST(PlantJacobianTest, AtRestTheDistanceRateTakesADefinedBranch) {
  for (VehicleModel m : plant_cases::kModels) {
    const Case rest = plant_cases::SpecialCases(m).front();
    ASSERT_EQ(rest.what, "rest");
    const auto plant = plant_cases::PlantFor(rest);
    const std::size_t n = rest.x.size();
    const std::vector<double> jac = AdJacobian(*plant, rest.x);
    if (m == VehicleModel::kKinematicBicycle) {
      const std::size_t i = KinematicBicycle::kDistance;
      EXPECT_EQ(jac[i + KinematicBicycle::kSpeed * n], 1.0);
      continue;
    }
    const std::size_t i =
        m == VehicleModel::kDynamicBicycle
            ? std::size_t{DynamicBicycle::kDistance}
        : m == VehicleModel::kFourWheel
            ? std::size_t{FourWheelVehicle::kDistance}
            : std::size_t{DifferentialDrive::kDistance};
    for (std::size_t j = 0; j < n; ++j) {
      EXPECT_EQ(jac[i + j * n], 0.0)
          << VehicleModelName(m) << " x[" << j << "]";
    }
  }
}

// A servo saturated at its rate limit, and a drive at its acceleration
// limit, do not respond to their own state: the clamp's active branch.
TEST(PlantJacobianTest, SaturatedServosHaveZeroGradient) {
  Case c{VehicleModel::kKinematicBicycle, 2, "saturated",
         plant_cases::Inputs(1.0, 0.5), {0, 0, 0, -0.3, 0.1, 0}};
  const auto plant = plant_cases::PlantFor(c);
  const std::size_t n = c.x.size();
  const std::vector<double> jac = AdJacobian(*plant, c.x);
  using K = KinematicBicycle;
  EXPECT_EQ(jac[K::kSteer + K::kSteer * n], 0.0);
  EXPECT_EQ(jac[K::kSpeed + K::kSpeed * n], 0.0);
  // Unsaturated (variant 0, small errors): -1 / tau.
  Case free{VehicleModel::kKinematicBicycle, 0, "free",
            plant_cases::Inputs(0.11, 0.01), {0, 0, 0, 0.0, 0.1, 0}};
  const auto p0 = plant_cases::PlantFor(free);
  const std::vector<double> j0 = AdJacobian(*p0, free.x);
  const KinematicBicycleParams kp;
  EXPECT_DOUBLE_EQ(j0[K::kSteer + K::kSteer * n],
                   -1.0 / kp.steer_time_constant_s);
  EXPECT_DOUBLE_EQ(j0[K::kSpeed + K::kSpeed * n],
                   -1.0 / kp.drive_time_constant_s);
}

// The default Plant::Jacobian says it provides none and leaves jac alone.
TEST(PlantJacobianTest, DefaultPlantProvidesNone) {
  class Scalar final : public Plant {
   public:
    int num_states() const override { return 1; }
    void InitialState(double* x) const override { x[0] = 0.0; }
    void SetInputs(const Controlled&) override {}
    void Derivatives(double, const double* x, double* xd) const override {
      xd[0] = -x[0];
    }
    void Outputs(double, const double*, PlantOutputs*) const override {}
  };
  const Scalar s;
  double x = 1.0, jac = 42.0;
  EXPECT_FALSE(s.Jacobian(0.0, &x, &jac));
  EXPECT_EQ(jac, 42.0);
}

// Jacobian() allocates nothing (fixed-size derivative vectors on the
// stack): it is called inside the integrator's Newton iterations.
TEST(PlantJacobianTest, DoesNotAllocate) {
  FURROW_SKIP_WITHOUT_ALLOCATION_COUNTING();
  std::mt19937_64 rng(5);
  for (VehicleModel m : plant_cases::kModels) {
    for (int v = 0; v < plant_cases::NumVariants(m); ++v) {
      const Case c = plant_cases::RandomCase(m, v, rng);
      const auto plant = plant_cases::PlantFor(c);
      std::vector<double> jac(c.x.size() * c.x.size());
      const long before = g_allocs.load();
      for (int k = 0; k < 100; ++k) {
        plant->Jacobian(0.0, c.x.data(), jac.data());
      }
      const long after = g_allocs.load();
      EXPECT_EQ(after, before) << VehicleModelName(m) << " variant " << v;
    }
  }
}

}  // namespace
}  // namespace furrow
