// The timing suite's one rule: a bound on wall time means something only in
// an optimised build without a sanitizer; elsewhere the test says it is
// skipped (ctest counts it as skipped, not passed).
#pragma once

#include <gtest/gtest.h>

#include "../unit/concurrency/sanitizer_build.hpp"

#if defined(__OPTIMIZE__)
#define VFIX_TIMING_OPTIMISED 1
#else
#define VFIX_TIMING_OPTIMISED 0
#endif

#define VFIX_TIMING_NEEDS_OPTIMISED_BUILD()                                                   \
  do {                                                                                        \
    if (!VFIX_TIMING_OPTIMISED || ::vfix::test::kSanitized)                                   \
      GTEST_SKIP() << "a wall-time bound: measured in the optimised build without sanitizers"; \
  } while (0)
