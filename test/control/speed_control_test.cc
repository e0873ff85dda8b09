// Speed ramp limits and the interpolated speed schedule.
#include "furrow/control/speed_control.h"

#include <gtest/gtest.h>

#include "furrow/core/error.h"

namespace furrow {
namespace {

TEST(SpeedRampTest, RespectsAccelerationLimits) {
  SpeedRamp r(0.5, 1.0);
  for (int k = 0; k < 10; ++k) r.Step(2.0, 0.1);
  EXPECT_NEAR(r.speed(), 0.5, 1e-12);  // 1 s at 0.5 m/s^2
  for (int k = 0; k < 100; ++k) r.Step(2.0, 0.1);
  EXPECT_DOUBLE_EQ(r.speed(), 2.0);    // reaches, never passes
  r.Step(0.0, 0.1);
  EXPECT_NEAR(r.speed(), 1.9, 1e-12);  // deceleration limit
  EXPECT_THROW(SpeedRamp(0.0, 1.0), ArgumentError);
}

// The thesis' adaptive speed: viable speed per CG shift, interpolated.
TEST(SpeedScheduleTest, InterpolatesAndHoldsAtTheEnds) {
  SpeedSchedule s({{0.0, 2.0}, {0.2, 1.6}, {0.4, 1.2}});
  EXPECT_DOUBLE_EQ(s.At(-1.0), 2.0);
  EXPECT_DOUBLE_EQ(s.At(0.1), 1.8);
  EXPECT_NEAR(s.At(0.3), 1.4, 1e-12);
  EXPECT_DOUBLE_EQ(s.At(9.0), 1.2);
  EXPECT_THROW(SpeedSchedule({{0.1, 1.0}, {0.1, 2.0}}), ArgumentError);
  EXPECT_THROW(SpeedSchedule({}), ArgumentError);
}

}  // namespace
}  // namespace furrow
