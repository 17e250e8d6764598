# The conformance suite's own tests: `vfix conform` on every bundled plugin
# (no FAIL at level 1; a behaviour PASSes every check that applies to it),
# on one deliberately faulty fixture or behaviour per check (exactly that
# check FAILs), and on good behaviours it passes entirely. The faulty
# plugins live in their own directory, which no scan of good plugins
# includes.
set(_faulty_dir ${VFIX_TEST_PLUGIN_DIR}/faulty)
set(VFIX_FAULTY_PLUGINS create_destroy rejects_out_of_range realtime_alloc realtime_lock
    realtime_throw finite_output force_limit deterministic continuous passive timing
    param_thread_safety crash hang
    behavior_create_destroy behavior_rejects_out_of_range behavior_realtime_alloc
    behavior_realtime_enter behavior_finite_output behavior_force_limit behavior_deterministic
    behavior_continuous behavior_continuous_force behavior_no_slave behavior_timing
    behavior_param_thread_safety
    device_lifecycle device_realtime device_timing device_zero_force device_watchdog
    device_lifecycle_status device_error_recovery device_check)
set(_faulty_targets)
foreach(f ${VFIX_FAULTY_PLUGINS})
  vfix_add_plugin(faulty_${f} SOURCES faulty/${f}.cpp OUTPUT_DIRECTORY ${_faulty_dir})
  target_include_directories(faulty_${f} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/faulty)
  list(APPEND _faulty_targets faulty_${f})
endforeach()
foreach(g good_behavior good_behavior_needs_slave good_device)
  vfix_add_plugin(${g} SOURCES faulty/${g}.cpp OUTPUT_DIRECTORY ${_faulty_dir})
  target_include_directories(${g} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/faulty)
  list(APPEND _faulty_targets ${g})
endforeach()

# Every bundled plugin, whoever adds it: every MODULE library defined
# anywhere under plugins/ (a behaviour added under plugins/behaviors/ is
# included when it lands, whether or not it registers itself), and what
# registered itself in VFIX_BUNDLED_PLUGINS. plugins/ is configured before
# tests/, so both are complete here.
function(_vfix_plugin_modules dir out)
  set(found)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "MODULE_LIBRARY")
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    _vfix_plugin_modules(${d} sub)
    list(APPEND found ${sub})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
_vfix_plugin_modules(${PROJECT_SOURCE_DIR}/plugins _modules)
get_property(_bundled GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
list(APPEND _bundled ${_modules})
list(REMOVE_DUPLICATES _bundled)
set(_bundled_files)
foreach(t ${_bundled})
  list(APPEND _bundled_files "$<TARGET_FILE:${t}>")
endforeach()
list(JOIN _bundled_files "|" _bundled_joined)

# WAITS in release only: there most of its wall time is the device checks'
# 1 kHz ticks in real time (device-realtime and device-timing, some 3 s of
# sleep per device; its tests took 17.5 s of CPU over 77 s). Under the
# sanitizers it runs a tenth of those ticks (conform_test.cpp) and then
# computes most of the time (each `vfix conform` a sanitized process).
set(_conform_waits "")
if(NOT VFIX_SANITIZE)
  set(_conform_waits WAITS)
endif()
vfix_add_test(vfix_conform_test SOURCES conform_test.cpp LABELS conformance integration ${_conform_waits}
  SHARDS 4)
target_include_directories(vfix_conform_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
vfix_test_paths(vfix_conform_test
  VFIX_BINARY="$<TARGET_FILE:vfix>"
  VFIX_CONFORM_BUNDLED="${_bundled_joined}"
  VFIX_CONFORM_FAULTY_DIR="${_faulty_dir}"
  VFIX_CONFORM_BROKEN_DIR="${VFIX_TEST_PLUGIN_DIR}/broken"
  VFIX_CONFORM_PLUGIN_DIR="${VFIX_TEST_PLUGIN_DIR}")
add_dependencies(vfix_conform_test vfix vfix_test_plugins ${_bundled} ${_faulty_targets})
