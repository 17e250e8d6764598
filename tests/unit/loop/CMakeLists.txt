# tests: unit/loop
# Label "concurrency": the loop runs a haptic thread, so TSan runs these too.
vfix_add_test(vfix_loop_tests
  SOURCES histogram_test.cpp clock_test.cpp haptic_loop_test.cpp report_test.cpp check_test.cpp
          json_writer_test.cpp guardian_loop_test.cpp
  LABELS concurrency)

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_loop_rtguard_tests
    SOURCES loop_alloc_test.cpp invariant_loop_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>"
    LABELS concurrency)
endif()
