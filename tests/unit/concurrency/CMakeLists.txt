# tests: unit/concurrency
# Label "concurrency": the TSan preset runs these.
vfix_add_test(vfix_concurrency_tests
  SOURCES spsc_ring_test.cpp snapshot_cell_test.cpp rt_guard_absent_test.cpp telemetry_test.cpp
  LABELS concurrency)

if(TARGET vfix_rtguard)
  # Whole archive: the interposed malloc must be linked even though nothing
  # in the test names it.
  vfix_add_test(vfix_rtguard_tests
    SOURCES rt_guard_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>"
    LABELS concurrency)
endif()
