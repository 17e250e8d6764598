# tests: unit/geometry
include(closest_tests.cmake)
