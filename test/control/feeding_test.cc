// The feeding sequence, driven along a cage row at constant speed by a
// simple kinematic loop (the true pose known exactly): with a perfect
// estimate every portion is centred on its placement area within the
// tolerance; with the estimate biased along the row by more than the
// tolerance every portion misses. Also the phases: stop to deploy, feed at
// no more than the feeding speed, stop to retract.
#include "furrow/control/feeding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "furrow/core/error.h"

namespace furrow {
namespace {

constexpr TimeNs kMs = 1'000'000;

FeedingParams Row() {
  FeedingParams p;
  p.row_origin = Vec2(0.0, 0.0);
  p.row_angle_rad = 0.0;
  for (int i = 0; i < 10; ++i) p.targets.push_back({i + 0.5, 0.08 + 0.02 * i});
  p.entry_s_m = -1.0;
  p.exit_s_m = 10.5;
  p.outlet_offset_m = Vec2(0.3, -0.8);
  p.dispense_rate_kgps = 0.5;
  return p;
}

struct Landing {
  double mass = 0.0, moment = 0.0;
  double centre() const { return moment / mass; }
};

// Drives the sequencer along y = 0.8 (the lane) from x = -3 with the
// commanded speed integrated exactly over each 50 ms step; the fodder lands
// at the true outlet position. Returns each portion's landing centre.
std::vector<Landing> Drive(const FeedingParams& p, double estimate_bias_m,
                           std::vector<FeedingPhase>* phases, double* max_feed_speed) {
  FeedingSequencer seq(p);
  double x = -3.0, v = 0.0;
  std::vector<Landing> portions(p.targets.size());
  std::size_t current = 0;
  for (int k = 0; k < 4000; ++k) {
    const TimeNs t = k * 50 * kMs;
    const Pose2 truth{x, 0.8, 0.0};
    const Pose2 est{x + estimate_bias_m, 0.8, 0.0};
    Controlled tracked;
    tracked.speed_cmd_mps = 0.4;  // the tracker asks for more than allowed
    Controlled out;
    seq.Step(t, est, tracked, &out);
    phases->push_back(seq.phase());
    if (seq.phase() == FeedingPhase::kFeeding) {
      *max_feed_speed = std::max(*max_feed_speed, out.speed_cmd_mps);
    }
    v = out.speed_cmd_mps;
    // Over the step the outlet moves from s0 to s0 + v T; the flow lands
    // uniformly along it.
    const double s0 = seq.OutletS(truth), T = 0.05;
    if (out.dispense_rate_kgps > 0.0) {
      while (current + 1 < portions.size() && current < seq.next_target()) ++current;
      const double m = out.dispense_rate_kgps * T;
      portions[current].mass += m;
      portions[current].moment += m * (s0 + 0.5 * v * T);
    }
    x += v * T;
  }
  return portions;
}

TEST(FeedingTest, PerfectEstimatePlacesEveryPortion) {
  const FeedingParams p = Row();
  std::vector<FeedingPhase> phases;
  double vmax = 0.0;
  const auto portions = Drive(p, 0.0, &phases, &vmax);
  for (std::size_t i = 0; i < portions.size(); ++i) {
    EXPECT_NEAR(portions[i].mass, p.targets[i].portion_kg, 1e-9) << i;
    EXPECT_NEAR(portions[i].centre(), p.targets[i].centre_s_m, 0.08) << i;
  }
  EXPECT_LE(vmax, p.feeding_speed_mps);
  // Phases in order, ending done.
  std::vector<FeedingPhase> order;
  for (FeedingPhase ph : phases) {
    if (order.empty() || order.back() != ph) order.push_back(ph);
  }
  const std::vector<FeedingPhase> expected = {
      FeedingPhase::kApproach, FeedingPhase::kDeploying, FeedingPhase::kFeeding,
      FeedingPhase::kRetracting, FeedingPhase::kDone};
  EXPECT_EQ(order, expected);
}

// An estimate 0.12 m ahead of the truth (more than the 0.08 m tolerance)
// drops every portion 0.12 m short.
TEST(FeedingTest, BiasedEstimateMissesEveryPortion) {
  const FeedingParams p = Row();
  std::vector<FeedingPhase> phases;
  double vmax = 0.0;
  const auto portions = Drive(p, 0.12, &phases, &vmax);
  for (std::size_t i = 0; i < portions.size(); ++i) {
    EXPECT_GT(std::fabs(portions[i].centre() - p.targets[i].centre_s_m), 0.08) << i;
    EXPECT_NEAR(portions[i].centre() - p.targets[i].centre_s_m, -0.12, 0.03) << i;
  }
}

TEST(FeedingTest, RejectsPortionsOutsideTheRange) {
  FeedingParams p = Row();
  p.targets[0].portion_kg = 0.5;
  EXPECT_THROW(FeedingSequencer{p}, ArgumentError);
}

}  // namespace
}  // namespace furrow
