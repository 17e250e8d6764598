#include "core/clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace {

TEST(Clock, MonotonicNeverGoesBack) {
  int64_t prev = vfix::monotonic_ns();
  for (int i = 0; i < 100000; ++i) {
    const int64_t now = vfix::monotonic_ns();
    ASSERT_GE(now, prev);
    prev = now;
  }
}

TEST(Clock, SecondsAndNanosecondsAgreeAndAdvance) {
  const int64_t a = vfix::monotonic_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double s = vfix::monotonic_s();
  const int64_t b = vfix::monotonic_ns();
  EXPECT_GE(b - a, 5'000'000) << "a sleep of 5 ms takes at least 5 ms";
  EXPECT_GE(s, double(a) * 1e-9);
  EXPECT_LE(s, double(b) * 1e-9);
}

}  // namespace
