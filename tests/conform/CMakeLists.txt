# The conformance suite's own tests: `vfix conform` on every bundled plugin
# (all PASS at level 1), and on one deliberately faulty fixture per check
# (exactly that check FAILs). The faulty plugins live in their own
# directory, which no scan of good plugins includes.
set(_faulty_dir ${VFIX_TEST_PLUGIN_DIR}/faulty)
set(VFIX_FAULTY_PLUGINS create_destroy rejects_out_of_range realtime_alloc realtime_lock
    realtime_throw finite_output force_limit deterministic continuous passive timing
    param_thread_safety crash hang)
set(_faulty_targets)
foreach(f ${VFIX_FAULTY_PLUGINS})
  vfix_add_plugin(faulty_${f} SOURCES faulty/${f}.cpp OUTPUT_DIRECTORY ${_faulty_dir})
  target_include_directories(faulty_${f} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/faulty)
  list(APPEND _faulty_targets faulty_${f})
endforeach()

# Every bundled plugin, whoever adds it: plugins/ is configured before
# tests/, so the property is complete here.
get_property(_bundled GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
set(_bundled_files)
foreach(t ${_bundled})
  list(APPEND _bundled_files "$<TARGET_FILE:${t}>")
endforeach()
list(JOIN _bundled_files "|" _bundled_joined)

vfix_add_test(vfix_conform_test SOURCES conform_test.cpp LABELS conformance integration)
target_include_directories(vfix_conform_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(vfix_conform_test PRIVATE
  VFIX_BINARY="$<TARGET_FILE:vfix>"
  VFIX_CONFORM_BUNDLED="${_bundled_joined}"
  VFIX_CONFORM_FAULTY_DIR="${_faulty_dir}"
  VFIX_CONFORM_BROKEN_DIR="${VFIX_TEST_PLUGIN_DIR}/broken")
add_dependencies(vfix_conform_test vfix vfix_test_plugins ${_bundled} ${_faulty_targets})
