# End-to-end: the `vfix` command, the scene with the bundled plugins, and an
# out-of-tree plugin built against the installed SDK.
vfix_add_test(vfix_cli_test SOURCES cli_test.cpp LABELS integration)
# The 10 s acceptance run asserts its accounting (every deadline a tick or
# counted skipped), which holds on a loaded machine: not SERIAL. It sleeps
# most of its 10 s, so beside another test it costs the suite ~1 s of CPU.
vfix_add_test(vfix_cli_rate_test SOURCES cli_rate_test.cpp LABELS integration WAITS)
vfix_add_test(vfix_cli_model_test SOURCES cli_model_test.cpp LABELS integration)
vfix_test_paths(vfix_cli_model_test VFIX_ASSETS="${PROJECT_SOURCE_DIR}/assets")
# `vfix register`: point files and meshes registered, written back, plotted.
vfix_add_test(vfix_cli_register_test SOURCES cli_register_test.cpp LABELS integration SHARDS 2)
# No plugins: registration loads none, so it waits for vfix only.
vfix_test_paths(vfix_cli_register_test VFIX_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  VFIX_BINARY="$<TARGET_FILE:vfix>")
add_dependencies(vfix_cli_register_test vfix)
vfix_add_test(vfix_cli_behavior_test SOURCES cli_behavior_test.cpp LABELS integration behaviors WAITS)
vfix_test_paths(vfix_cli_behavior_test VFIX_ASSETS="${PROJECT_SOURCE_DIR}/assets")
# Each file-reading (and file-writing) command against a FIFO, a socket, a
# device and a directory: refused at once, never opened (each command a
# child killed after 10 s, so that a hang fails instead of hanging).
vfix_add_test(vfix_cli_special_files_test SOURCES cli_special_files_test.cpp LABELS integration SHARDS 2)
vfix_test_paths(vfix_cli_special_files_test VFIX_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}")
# Scripts: vfix check, vfix run SCRIPT (each example), --watch.
# Two shards: check now builds each scene, and under ASan the one process
# took 52 s, the longest single test of the preset (its tail).
vfix_add_test(vfix_cli_script_test SOURCES cli_script_test.cpp LABELS integration WAITS SHARDS 2)
# The reload under a running scene: TSan runs it (the vfix it builds).
vfix_add_test(vfix_cli_watch_test SOURCES cli_watch_test.cpp LABELS integration concurrency WAITS)
# The live update's real-time promise: a 100k-triangle model swapped under a
# 1 kHz loop. Alone (SERIAL) and labelled timing: it counts deadline misses
# (asserted only with SCHED_FIFO, outside the sanitizers).
if(TARGET vfix_rtguard)
  vfix_add_test(vfix_live_swap_test SOURCES live_swap_test.cpp
    LIBRARIES vfix_sim "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>" LABELS integration timing SERIAL)
  set_target_properties(vfix_live_swap_test PROPERTIES ENABLE_EXPORTS ON)
endif()
# Sections 3 and 4 end to end: explore, register, update (simulated time).
vfix_add_test(vfix_explore_e2e_test SOURCES explore_e2e_test.cpp LIBRARIES vfix_sim
  LABELS integration)
vfix_test_paths(vfix_explore_e2e_test VFIX_ASSETS="${PROJECT_SOURCE_DIR}/assets")
# The same chain on the bench-like simulator: records its numbers, asserts sanity.
vfix_add_test(vfix_explore_bench_e2e_test SOURCES explore_bench_e2e_test.cpp LIBRARIES vfix_sim
  LABELS integration)
vfix_test_paths(vfix_explore_bench_e2e_test VFIX_ASSETS="${PROJECT_SOURCE_DIR}/assets")
# scripts/dvrk_session.vfx against the two device emulators (processes,
# the script's fixed ports 48055 and 25000: alone) and on its stand-ins.
vfix_add_test(vfix_dvrk_session_test SOURCES dvrk_session_test.cpp LABELS integration devices timing SERIAL)
vfix_test_paths(vfix_dvrk_session_test VFIX_ASSETS="${PROJECT_SOURCE_DIR}/assets")
target_include_directories(vfix_dvrk_session_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# `vfix run --record-trial` on the exploration scene (issue 19).
vfix_add_test(vfix_trial_record_test SOURCES trial_record_test.cpp LABELS integration SHARDS 2)
foreach(t vfix_cli_script_test vfix_cli_watch_test vfix_explore_e2e_test vfix_explore_bench_e2e_test
          vfix_dvrk_session_test vfix_trial_record_test)
  vfix_test_paths(${t} VFIX_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts")
endforeach()
# The guardian against kill -9, a segfault and SIGSTOP of `vfix run`
# commanding an emulated MTM (in this process); SERIAL: real-time processes.
vfix_add_test(vfix_guardian_test SOURCES guardian_test.cpp LIBRARIES vfix_emulate
  LABELS integration devices SERIAL)
target_include_directories(vfix_guardian_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(vfix_guardian_test vfix-guardian)
# 50 normal stops against both emulators: no watchdog trips.
vfix_add_test(vfix_stop_watchdog_test SOURCES stop_watchdog_test.cpp LIBRARIES vfix_emulate
  LABELS integration devices SERIAL)
target_include_directories(vfix_stop_watchdog_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(vfix_stop_watchdog_test vfix-guardian)
# `vfix study run` on a small study (tests/integration/study/): the design,
# the sidecars, study.json, --resume, a killed trial child.
vfix_add_test(vfix_study_run_test SOURCES study_run_test.cpp LIBRARIES vfix_cli LABELS integration SHARDS 3)
vfix_test_paths(vfix_study_run_test VFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The shipped paper study (scripts/study-paper.vfx, 45 trials) and its
# analysis, in the release preset (skipped, saying so, under a sanitizer).
vfix_add_test(vfix_study_paper_test SOURCES study_paper_test.cpp
  LIBRARIES nlohmann_json::nlohmann_json LABELS integration SHARDS 2)
target_include_directories(vfix_study_paper_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
vfix_test_paths(vfix_study_paper_test VFIX_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts")
get_property(_bundled GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
foreach(t vfix_cli_test vfix_cli_rate_test vfix_cli_model_test vfix_cli_behavior_test
          vfix_cli_script_test vfix_cli_watch_test vfix_explore_e2e_test vfix_explore_bench_e2e_test
          vfix_dvrk_session_test vfix_guardian_test vfix_stop_watchdog_test vfix_cli_special_files_test
          vfix_trial_record_test vfix_study_run_test vfix_study_paper_test)
  vfix_test_paths(${t} VFIX_BINARY="$<TARGET_FILE:vfix>")
  add_dependencies(${t} vfix ${_bundled})
endforeach()
# `vfix run --record` (both sides in one bag) and `vfix plot` (issue 21):
# two seconds of the demo, the PNG decoded by libpng.
vfix_add_test(vfix_plot_cli_test SOURCES plot_cli_test.cpp LIBRARIES PNG::PNG LABELS integration)
vfix_test_paths(vfix_plot_cli_test VFIX_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts"
  VFIX_BINARY="$<TARGET_FILE:vfix>")
add_dependencies(vfix_plot_cli_test vfix ${_bundled})

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_scene_alloc_test SOURCES scene_alloc_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>" LABELS integration)
  vfix_test_paths(vfix_scene_alloc_test
    VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
    VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  set_target_properties(vfix_scene_alloc_test PROPERTIES ENABLE_EXPORTS ON)
  if(_bundled)
    add_dependencies(vfix_scene_alloc_test ${_bundled})
  endif()
  # The scene's trial tap (issue 19): samples, fixture forces, events.
  vfix_add_test(vfix_trial_tap_test SOURCES trial_tap_test.cpp
    LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>" LABELS integration)
  vfix_test_paths(vfix_trial_tap_test VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}")
  set_target_properties(vfix_trial_tap_test PROPERTIES ENABLE_EXPORTS ON)
  if(_bundled)
    add_dependencies(vfix_trial_tap_test ${_bundled})
  endif()
endif()

# Issue 21's starved priority: the report's warning on a real plugin run
# by `vfix run --sim-time` (the two runs at once), and the check's probe.
vfix_add_test(vfix_priority_starve_test SOURCES priority_starve_test.cpp
  LIBRARIES nlohmann_json::nlohmann_json LABELS integration)
vfix_test_paths(vfix_priority_starve_test VFIX_BINARY="$<TARGET_FILE:vfix>"
  VFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VFIX_TEST_PLUGIN_DIR="${VFIX_TEST_PLUGIN_DIR}")
add_dependencies(vfix_priority_starve_test vfix press_zone_inert press_zone_fixed ${_bundled})

# Installs into a temporary prefix: not under sanitizers, whose runtimes the
# out-of-tree build would not link.
if(NOT VFIX_SANITIZE)
  add_test(NAME vfix_out_of_tree_plugin
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_test.sh ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree)
  # COST: the longest tests of the release suite (15-20 s: an install and a
  # CMake build), started first so that ctest's two jobs end together (on a
  # clean checkout ctest has no timings of its own to order by).
  set_tests_properties(vfix_out_of_tree_plugin PROPERTIES LABELS integration TIMEOUT 300
    COST 15 PROCESSORS 2)
endif()

# The plugin guide's example (docs/plugin-guide.md, docs/examples/standoff):
# built here too, so that the project's warnings (-Werror) check it, and its
# behaviour tested against a model; then built out of tree exactly as the
# guide tells an author to, against vfix installed into a temporary prefix.
set(_guide_example ${PROJECT_SOURCE_DIR}/docs/examples/standoff)
vfix_add_plugin(guide_standoff SOURCES ${_guide_example}/standoff.cpp
  OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/guide-plugins)
set_target_properties(guide_standoff PROPERTIES OUTPUT_NAME standoff)
vfix_add_test(vfix_standoff_example_test SOURCES standoff_example_test.cpp LABELS integration)
vfix_test_paths(vfix_standoff_example_test
  VFIX_STANDOFF_SO="$<TARGET_FILE:guide_standoff>")
add_dependencies(vfix_standoff_example_test guide_standoff)
if(TARGET vfix_rtguard)
  target_link_libraries(vfix_standoff_example_test PRIVATE
    "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>")
  set_target_properties(vfix_standoff_example_test PROPERTIES ENABLE_EXPORTS ON)
endif()
# The guide's behaviour example, run by vfix_cli_behavior_test.
vfix_add_plugin(guide_press_down SOURCES ${PROJECT_SOURCE_DIR}/docs/examples/press_down/press_down.cpp
  OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/guide-plugins)
set_target_properties(guide_press_down PROPERTIES OUTPUT_NAME press_down)
vfix_test_paths(vfix_cli_behavior_test
  VFIX_GUIDE_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/guide-plugins"
  VFIX_PRESS_DOWN_SO="$<TARGET_FILE:guide_press_down>")
add_dependencies(vfix_cli_behavior_test guide_press_down)
if(NOT VFIX_SANITIZE)
  add_test(NAME vfix_out_of_tree_guide_example
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/guide_example_test.sh ${PROJECT_BINARY_DIR}
            ${_guide_example})
  set_tests_properties(vfix_out_of_tree_guide_example PROPERTIES LABELS integration TIMEOUT 300
    COST 18 PROCESSORS 2)
endif()

# `vfix study analyse` on a study directory written here (sidecars, trial
# bags by the trial recorder's writer, one killed): issue 19.
vfix_add_test(vfix_study_analyse_test SOURCES study_analyse_test.cpp
  LIBRARIES nlohmann_json::nlohmann_json LABELS integration SHARDS 2)
vfix_test_paths(vfix_study_analyse_test VFIX_BINARY="$<TARGET_FILE:vfix>")
add_dependencies(vfix_study_analyse_test vfix)
# `vfix bench registration`: the registration benchmark's smoke test (a case
# or two; the full run is minutes, not for CI).
vfix_add_test(vfix_bench_registration_test SOURCES bench_registration_test.cpp LABELS integration SHARDS 2)
vfix_test_paths(vfix_bench_registration_test VFIX_BINARY="$<TARGET_FILE:vfix>")
add_dependencies(vfix_bench_registration_test vfix)
