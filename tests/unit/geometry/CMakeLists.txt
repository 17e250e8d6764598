# tests: unit/geometry
include(mesh_tests.cmake)
