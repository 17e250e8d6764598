# tests: unit/record (the exploration bag: writer, reader, recorder, CSV)
set(_vfix_record_defs VFIX_RECORD_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

vfix_add_test(vfix_record_tests SOURCES bag_roundtrip_test.cpp bag_malformed_test.cpp
  bag_truncated_test.cpp LABELS unit)
# The trial bag (docs/study.md) and the session bag (vfix run --record, both
# topic sets): writer, readers, recorder thread, rosbag.
vfix_add_test(vfix_trial_bag_tests SOURCES trial_bag_test.cpp session_bag_test.cpp
  LABELS "unit;concurrency")
vfix_test_paths(vfix_trial_bag_tests ${_vfix_record_defs})
vfix_test_paths(vfix_record_tests ${_vfix_record_defs})

vfix_add_test(vfix_explore_cli_test SOURCES explore_cli_test.cpp LABELS integration)
vfix_test_paths(vfix_explore_cli_test ${_vfix_record_defs} VFIX_BINARY="$<TARGET_FILE:vfix>")
# `vfix run --record` runs the bundled sim_master and sim_slave.
get_property(_bundled GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
add_dependencies(vfix_explore_cli_test vfix ${_bundled})

# The recorder thread against a pushing thread: the TSan preset runs it.
vfix_add_test(vfix_recorder_concurrency_tests SOURCES recorder_test.cpp LABELS concurrency)
vfix_test_paths(vfix_recorder_concurrency_tests ${_vfix_record_defs})

# kill -9 of a recording child: fork(), so not under TSan. What it recovers
# is checked here; how old the newest recovered sample is, in tests/timing.
# Not SERIAL: the kill waits for a count of pushes and a flush on disk (60 s
# deadlines), so a loaded machine delays it without changing what it checks.
vfix_add_test(vfix_recorder_kill_tests SOURCES recorder_kill_test.cpp LABELS unit WAITS)
vfix_test_paths(vfix_recorder_kill_tests ${_vfix_record_defs})

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_recorder_alloc_test SOURCES recorder_alloc_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>" LABELS unit)
  vfix_test_paths(vfix_recorder_alloc_test ${_vfix_record_defs})
  set_target_properties(vfix_recorder_alloc_test PROPERTIES ENABLE_EXPORTS ON)
endif()

# The fuzz target's checks over its corpus, driven by a plain main: runs in
# every build, under the sanitizers in debug.
set(_fuzz ${PROJECT_SOURCE_DIR}/tests/fuzz)
add_executable(vfix_bag_corpus_replay ${_fuzz}/fuzz_bag.cpp ${_fuzz}/replay_main.cpp)
target_link_libraries(vfix_bag_corpus_replay PRIVATE vfix_engine)
set_target_properties(vfix_bag_corpus_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_test(NAME vfix_bag_corpus_replay COMMAND vfix_bag_corpus_replay ${_fuzz}/corpus/bag)
set_tests_properties(vfix_bag_corpus_replay PROPERTIES LABELS unit TIMEOUT 120)
