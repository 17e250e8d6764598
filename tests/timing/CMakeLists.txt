# tests: timing. Every bound on wall time the suite asserts that is not part
# of a real-time run's own accounting: one executable, label "timing",
# RUN_SERIAL (alone on the machine, so that other tests do not take its
# CPU), bounds that a loaded 2-core machine keeps. Each test skips (and
# ctest counts it skipped) outside an optimised build without sanitizers.
# The speed targets themselves are benchmarks (tests/bench).
vfix_add_test(vfix_timing_tests
  SOURCES curve_timing_test.cpp recorder_timing_test.cpp
  LABELS timing SERIAL)
# record_support.hpp (shared with tests/unit/record) names its data directory.
vfix_test_paths(vfix_timing_tests
  VFIX_RECORD_TEST_DIR="${PROJECT_SOURCE_DIR}/tests/unit/record")
