// The contract types' checked accessors: a missing design parameter is an
// ArgumentError naming it.
#include "furrow/core/contract.h"

#include <gtest/gtest.h>

#include "furrow/core/error.h"

namespace furrow {
namespace {

TEST(DesignParametersTest, GetReturnsASetValueAndNamesAMissingOne) {
  DesignParameters d;
  d.Set("wheelbase_m", 1.2);
  d.Set("wheelbase_m", 1.25);
  EXPECT_TRUE(d.Has("wheelbase_m"));
  EXPECT_EQ(d.Get("wheelbase_m"), 1.25);
  EXPECT_FALSE(d.Has("lookahead_m"));
  try {
    d.Get("lookahead_m");
    ADD_FAILURE() << "a missing parameter was returned";
  } catch (const ArgumentError& e) {
    EXPECT_STREQ(e.what(), "no design parameter 'lookahead_m'");
  }
}

}  // namespace
}  // namespace furrow
