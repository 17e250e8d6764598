# tests: the curve part of unit/geometry (CSV, fits, the query curve,
# projection onto a mesh, the phantom generator). Included from
# CMakeLists.txt in this directory.
vfix_add_test(vfix_curve_tests
  SOURCES curve_csv_test.cpp curve_spline_test.cpp curve_bernstein_test.cpp curve_query_test.cpp
          curve_projection_test.cpp phantom_mesh_test.cpp phantom_curve_test.cpp
  LABELS unit)

# The haptic-thread queries under the rt guard: zero allocations.
if(TARGET vfix_rtguard)
  vfix_add_test(vfix_curve_rtguard_tests
    SOURCES curve_query_alloc_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>"
    LABELS unit)
endif()
