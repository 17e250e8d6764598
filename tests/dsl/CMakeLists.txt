# tests: dsl. The front end (engine/dsl/) against the bundled plugins: the
# lexer, parser, units and compiler output (unit tests), the exact text of
# every error kind (errors/NAME.vfx -> errors/NAME.expected, one ctest each;
# VFIX_DSL_REGENERATE=1 rewrites the .expected files instead of comparing),
# and every example script in scripts/ (one ctest each).
#
# Not vfix_add_test: the tests are discovered with the prefix "dsl." so that
# `ctest -R dsl` selects them all (and only them).
add_executable(vfix_dsl_tests
  lexer_test.cpp parser_test.cpp units_test.cpp render_test.cpp compiler_test.cpp
  include_test.cpp errors_test.cpp scripts_test.cpp device_check_test.cpp study_test.cpp
  odd_bytes_test.cpp support.cpp)
target_link_libraries(vfix_dsl_tests PRIVATE vfix_engine GTest::gtest GTest::gtest_main)
set_target_properties(vfix_dsl_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
vfix_test_paths(vfix_dsl_tests
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_TEST_PLUGIN_DIR="${VFIX_TEST_PLUGIN_DIR}"
  VFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(vfix_dsl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(VFIX_TESTS_PER_EXECUTABLE)
  add_test(NAME vfix_dsl_tests COMMAND vfix_dsl_tests)
  set_tests_properties(vfix_dsl_tests PROPERTIES LABELS dsl)
else()
  gtest_discover_tests(vfix_dsl_tests TEST_PREFIX "dsl." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dsl)
endif()
get_property(_bundled GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
if(_bundled)
  add_dependencies(vfix_dsl_tests ${_bundled})
endif()
add_dependencies(vfix_dsl_tests check_devices check_null_table)

# The fuzz target's corpus (tests/fuzz/corpus/dsl: the examples, the error
# cases and every input the fuzzer found a fault with) through the same
# checks, in ordinary builds: g++, and the ASan/UBSan preset.
add_executable(vfix_dsl_corpus_replay ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_dsl.cpp
  ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
target_link_libraries(vfix_dsl_corpus_replay PRIVATE vfix_engine)
vfix_test_paths(vfix_dsl_corpus_replay
  VFIX_FUZZ_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_FUZZ_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
set_target_properties(vfix_dsl_corpus_replay PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
if(_bundled)
  add_dependencies(vfix_dsl_corpus_replay ${_bundled})
endif()
add_test(NAME dsl.corpus_replay
  COMMAND vfix_dsl_corpus_replay ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/dsl)
set_tests_properties(dsl.corpus_replay PROPERTIES LABELS dsl TIMEOUT 300)
