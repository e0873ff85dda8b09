// Pins every model's double right-hand side bit for bit: Derivatives() at
// the states of plant_rhs_golden.inc must reproduce the recorded values
// exactly (compared as bit patterns, so not even a sign of zero or the last
// bit may drift). The table was recorded from the right-hand sides as they
// were before they became templates over the scalar type (see
// plant_golden_record.cc); it covers every model and parameter variant of
// plant_cases.h at rest, in the low-speed blend, at Fiala saturation, at
// the traction limit, in torque mode, with rear and Ackermann steering,
// unloaded wheels, friction patches and seeded random states.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "plant_cases.h"

namespace furrow {
namespace {

struct GoldenRow {
  VehicleModel model;
  int variant;
  const char* what;
  std::array<double, 6> u;      // speed, steer, left, right, dispense, torque
  std::array<double, 16> x;     // num_states() used, the rest 0
  std::array<double, 16> xdot;  // Derivatives() as recorded
};

const GoldenRow kGolden[] = {
#include "plant_rhs_golden.inc"
};

std::string Hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

plant_cases::Case CaseOf(const GoldenRow& row) {
  plant_cases::Case c{row.model, row.variant, row.what, {}, {}};
  c.u = plant_cases::Inputs(row.u[0], row.u[1], row.u[2], row.u[3], row.u[4],
                            row.u[5]);
  const int n = plant_cases::NumStates(row.model);
  c.x.assign(row.x.begin(), row.x.begin() + n);
  return c;
}

TEST(PlantRhsGoldenTest, DerivativesAreBitIdenticalToTheRecordedOnes) {
  int compared = 0;
  for (const GoldenRow& row : kGolden) {
    const plant_cases::Case c = CaseOf(row);
    const auto plant = plant_cases::PlantFor(c);
    std::vector<double> xd(c.x.size());
    plant->Derivatives(0.0, c.x.data(), xd.data());
    for (std::size_t i = 0; i < xd.size(); ++i) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(xd[i]),
                std::bit_cast<std::uint64_t>(row.xdot[i]))
          << VehicleModelName(row.model) << " variant " << row.variant << " ("
          << row.what << "): xdot[" << i << "] = " << Hex(xd[i])
          << ", recorded " << Hex(row.xdot[i]);
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
}

// The table is not accidentally truncated: every variant of every model is
// there with all of its hand-picked states and some random ones, and the
// recorded values are finite.
TEST(PlantRhsGoldenTest, TableCoversEveryModelAndVariant) {
  std::map<std::pair<VehicleModel, int>, std::set<std::string>> seen;
  for (const GoldenRow& row : kGolden) {
    seen[{row.model, row.variant}].insert(row.what);
    for (double v : row.xdot) EXPECT_TRUE(std::isfinite(v)) << row.what;
  }
  for (VehicleModel m : plant_cases::kModels) {
    for (int v = 0; v < plant_cases::NumVariants(m); ++v) {
      const auto& whats = seen[{m, v}];
      for (const plant_cases::Case& c : plant_cases::SpecialCases(m)) {
        EXPECT_EQ(whats.count(c.what), 1u)
            << VehicleModelName(m) << " variant " << v << ": " << c.what;
      }
      EXPECT_EQ(whats.count("random"), 1u) << VehicleModelName(m) << " " << v;
    }
  }
}

}  // namespace
}  // namespace furrow
