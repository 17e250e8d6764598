# tests: unit/record (the exploration bag: writer, reader, recorder, CSV)
set(_vfix_record_defs VFIX_RECORD_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

vfix_add_test(vfix_record_tests SOURCES bag_roundtrip_test.cpp bag_malformed_test.cpp LABELS unit)
target_compile_definitions(vfix_record_tests PRIVATE ${_vfix_record_defs})

# The recorder thread against a pushing thread: the TSan preset runs it.
vfix_add_test(vfix_recorder_concurrency_tests SOURCES recorder_test.cpp LABELS concurrency)
target_compile_definitions(vfix_recorder_concurrency_tests PRIVATE ${_vfix_record_defs})

# kill -9 of a recording child: fork() and timing, so neither under TSan
# nor in parallel with other tests.
vfix_add_test(vfix_recorder_kill_tests SOURCES recorder_kill_test.cpp LABELS unit SERIAL)
target_compile_definitions(vfix_recorder_kill_tests PRIVATE ${_vfix_record_defs})

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_recorder_alloc_test SOURCES recorder_alloc_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>" LABELS unit)
  target_compile_definitions(vfix_recorder_alloc_test PRIVATE ${_vfix_record_defs})
  set_target_properties(vfix_recorder_alloc_test PROPERTIES ENABLE_EXPORTS ON)
endif()
