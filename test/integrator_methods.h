#pragma once
// Every integration method, for tests that run once per method, and the
// test-name suffix of a method parameter ("dopri5", ...).

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "furrow/sim/integrator.h"

namespace furrow {

inline constexpr std::array<IntegratorOptions::Method, 5> kAllIntegratorMethods{
    IntegratorOptions::Method::kDopri5, IntegratorOptions::Method::kRos34pw2,
    IntegratorOptions::Method::kErk, IntegratorOptions::Method::kAdams,
    IntegratorOptions::Method::kBdf};

/// Names the instances of INSTANTIATE_TEST_SUITE_P over the methods.
inline std::string MethodTestName(
    const testing::TestParamInfo<IntegratorOptions::Method>& info) {
  return IntegratorMethodName(info.param);
}

}  // namespace furrow
