# tests: unit/geometry
include(mesh_tests.cmake)
include(curve_tests.cmake)
include(closest_tests.cmake)
