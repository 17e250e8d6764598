find_package(GTest REQUIRED)
include(GoogleTest)

# vfix_add_test(<name> SOURCES <files...> [LIBRARIES <targets...>] [LABELS <labels...>] [SERIAL]
#               [WAITS] [SHARDS <n>])
# One GoogleTest executable, its tests discovered into ctest: one ctest test
# per TEST, each its own process. With VFIX_TESTS_PER_EXECUTABLE (the
# sanitizer presets) one ctest test per executable instead: a sanitized
# process costs ~0.2 s of CPU to start, which over ~1 300 tests was a
# third of the ASan suite's time (docs/architecture.md, "Build and CI time").
# Label "concurrency" marks tests that the TSan preset runs. SERIAL runs the
# tests alone (for the few that measure a real-time run end to end). Label
# "timing" marks tests that assert a bound on wall time (tests/timing, and
# the real-time runs that count deadline misses): SERIAL, with bounds a
# loaded 2-core machine keeps.
# WAITS marks an executable whose wall time is real time, not CPU (1 kHz
# sessions against emulators, watchdog timeouts, a child paced at 1 kHz):
# the same seconds in release as under ASan. ctest's slots are half-cores:
# the presets run 4 jobs, a test takes 2 (PROCESSORS), a WAITS test 1, so
# that two of them share a core's slot beside a test that computes instead
# of holding a whole one while they sleep (docs/architecture.md, "Build and
# CI time"). By hand, run ctest with -j 4 (with -j 2 the tests run one at a
# time). A plain add_test() takes ctest's default of 1: the corpus replays
# and layer checks last a fraction of a second; the two long ones (the
# out-of-tree builds) set 2 themselves.
function(vfix_add_test name)
  cmake_parse_arguments(ARG "SERIAL;WAITS" "SHARDS" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  set(_serial FALSE)
  if(ARG_SERIAL)
    set(_serial TRUE)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vfix_engine GTest::gtest GTest::gtest_main ${ARG_LIBRARIES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if("concurrency" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY VFIX_CONCURRENCY_TESTS ${name})
  endif()
  # Not under TSan, whose 5-15x slower code makes a waiting test compute.
  set(_slots 2)
  if(ARG_WAITS AND NOT "thread" IN_LIST VFIX_SANITIZE)
    set(_slots 1)
  endif()
  set(_props ENVIRONMENT "VFIX_TEST_PLUGIN_DIR=${PROJECT_BINARY_DIR}/tests/plugins"
      RUN_SERIAL ${_serial} PROCESSORS ${_slots})
  if(VFIX_TESTS_PER_EXECUTABLE)
    # SHARDS n: the executable's tests split over n processes (GoogleTest's
    # sharding), so that one long executable does not hold a core while
    # the other idles at the end of the run.
    if(NOT ARG_SHARDS)
      set(ARG_SHARDS 1)
    endif()
    math(EXPR _last "${ARG_SHARDS} - 1")
    foreach(_shard RANGE ${_last})
      set(_test ${name})
      if(ARG_SHARDS GREATER 1)
        set(_test ${name}/${_shard})
      endif()
      add_test(NAME ${_test} COMMAND ${name})
      set_tests_properties(${_test} PROPERTIES ${_props})
      if(ARG_SHARDS GREATER 1)
        set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT
          "GTEST_TOTAL_SHARDS=${ARG_SHARDS}" "GTEST_SHARD_INDEX=${_shard}")
      endif()
      if(ARG_LABELS)
        set_tests_properties(${_test} PROPERTIES LABELS "${ARG_LABELS}")
      endif()
    endforeach()
    return()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${_props})
  # Labels are set after discovery, from the list of the tests it found:
  # gtest_discover_tests' PROPERTIES cannot carry a list (LABELS "sim;
  # concurrency" arrived as LABELS sim, and the TSan preset, which selects
  # label concurrency, silently skipped such tests).
  if(ARG_LABELS)
    set(_labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${_labels_file}
      "foreach(_t IN LISTS ${name}_TESTS)\n"
      "  set_tests_properties(\"\${_t}\" PROPERTIES LABELS \"${ARG_LABELS}\")\n"
      "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_file})
  endif()
endfunction()

# vfix_test_paths(<target> NAME="value" ...)
# Paths of this checkout or build tree that a test needs (data, plugins, the
# vfix binary; generator expressions allowed). The target sees each NAME as a
# macro that yields a const char* (tests/support/test_paths.hpp), found at
# run time in vfix-test-paths.txt at the top of the build tree, so that no
# absolute path reaches the compile flags and a fresh clone elsewhere still
# hits the compiler cache. A NAME means one path everywhere in the tree.
function(vfix_test_paths target)
  foreach(def IN LISTS ARGN)
    if(NOT def MATCHES "^([A-Za-z_][A-Za-z0-9_]*)=\"?([^\"]*)\"?$")
      message(FATAL_ERROR "vfix_test_paths(${target}): '${def}' is not NAME=\"path\"")
    endif()
    set(_name ${CMAKE_MATCH_1})
    set(_value ${CMAKE_MATCH_2})
    get_property(_known GLOBAL PROPERTY VFIX_TEST_PATH_${_name})
    if(NOT "${_known}" STREQUAL "" AND NOT "${_known}" STREQUAL "${_value}")
      message(FATAL_ERROR "vfix_test_paths(${target}): ${_name} is '${_value}' here but "
                          "'${_known}' elsewhere; give one of them another name")
    endif()
    if("${_known}" STREQUAL "")
      set_property(GLOBAL PROPERTY VFIX_TEST_PATH_${_name} "${_value}")
      set_property(GLOBAL APPEND PROPERTY VFIX_TEST_PATH_NAMES ${_name})
    endif()
    target_compile_definitions(${target} PRIVATE "${_name}=::vfix_test_paths::path(\"${_name}\")")
  endforeach()
  target_compile_options(${target} PRIVATE
    "SHELL:-include ${PROJECT_SOURCE_DIR}/tests/support/test_paths.hpp")
endfunction()

# Plugins that only tests load (deliberately broken ones among them).
set(VFIX_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/plugins)

add_subdirectory(unit/concurrency)
add_subdirectory(unit/core)
add_subdirectory(unit/loop)
add_subdirectory(unit/guard)
add_subdirectory(unit/plugin)
add_subdirectory(unit/render)
add_subdirectory(unit/compose)
add_subdirectory(unit/geometry)
add_subdirectory(unit/model)
add_subdirectory(unit/explore)
add_subdirectory(unit/pipeline)
add_subdirectory(unit/register)
add_subdirectory(unit/control)
add_subdirectory(unit/record)
add_subdirectory(unit/cli)
add_subdirectory(unit/study)
add_subdirectory(unit/regbench)
add_subdirectory(plugins)
add_subdirectory(sim)
add_subdirectory(fixtures)
add_subdirectory(behaviors)
add_subdirectory(scene)
add_subdirectory(devices)
add_subdirectory(integration)
add_subdirectory(conform)
add_subdirectory(dsl)
add_subdirectory(layers)
add_subdirectory(timing)
add_subdirectory(view)

# What the TSan preset builds: only the tests labelled "concurrency".
get_property(_vfix_concurrency GLOBAL PROPERTY VFIX_CONCURRENCY_TESTS)
add_custom_target(vfix_tsan_targets)
if(_vfix_concurrency)
  add_dependencies(vfix_tsan_targets ${_vfix_concurrency})
endif()
if(VFIX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(VFIX_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
add_subdirectory(assets)

# The paths every vfix_test_paths() declared, one NAME=path a line.
get_property(_names GLOBAL PROPERTY VFIX_TEST_PATH_NAMES)
set(_lines "")
foreach(_name IN LISTS _names)
  get_property(_value GLOBAL PROPERTY VFIX_TEST_PATH_${_name})
  string(APPEND _lines "${_name}=${_value}\n")
endforeach()
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/vfix-test-paths.txt CONTENT "${_lines}")
