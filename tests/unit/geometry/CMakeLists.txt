# tests: unit/geometry
include(curve_tests.cmake)
