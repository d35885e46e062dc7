// DESIGNATE_CHECK aborts with the condition, file and message in every build, NDEBUG or not.

#include "libs/common/check.h"

#include <gtest/gtest.h>

namespace designate {
namespace {

int Twice(int n) {
  DESIGNATE_CHECK(n >= 0, "n must not be negative");
  return 2 * n;
}

TEST(CheckTest, APassingCheckCostsNothingVisible) { EXPECT_EQ(Twice(21), 42); }

TEST(CheckDeathTest, AFailingCheckAbortsNamingTheConditionAndTheMessage) {
  EXPECT_DEATH(Twice(-1), "DESIGNATE_CHECK\\(n >= 0\\) failed: n must not be negative");
}

}  // namespace
}  // namespace designate
