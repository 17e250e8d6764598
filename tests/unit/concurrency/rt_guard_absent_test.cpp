// This executable does not link vfix_rtguard: the guard must say so and
// every call must be a harmless no-op.
#include "core/rt_guard.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace {

TEST(RtGuardAbsent, ReportsUnavailableAndCountsNothing) {
  EXPECT_FALSE(vfix::rt::available());
  const vfix::rt::Features f = vfix::rt::features();
  EXPECT_FALSE(f.allocations);
  EXPECT_FALSE(f.locks);
  EXPECT_FALSE(f.throws);
  vfix::rt::reset();
  {
    vfix::rt::ScopedArm arm;
    auto p = std::make_unique<int>(7);
    EXPECT_EQ(*p, 7);
  }
  EXPECT_EQ(vfix::rt::counts(), vfix::rt::Counts{});
}

}  // namespace
