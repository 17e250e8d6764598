# Closest-point tests (included from this directory's CMakeLists.txt).
vfix_add_test(vfix_closest_tests
  SOURCES
    closest_point_triangle_test.cpp
    closest_topology_test.cpp
    closest_signed_test.cpp
    closest_backends_test.cpp
    closest_large_test.cpp
    closest_obb_tree_test.cpp
  LABELS geometry)

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_closest_rtguard_tests
    SOURCES closest_alloc_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>"
    LABELS geometry)
endif()
