# tests: behaviors
# The behaviours' shared pieces and the mode blend (unit), and every bundled
# behaviour in closed loop with the simulated devices on the deformed phantom.
vfix_add_test(vfix_behavior_unit_tests SOURCES common_test.cpp mode_blend_test.cpp
  LIBRARIES vfix_behavior_common LABELS behaviors unit)

set(_vfix_behavior_plugins sim_master sim_slave surface_following position_following
    model_mediated force_bias palpation_overlay autonomous_scan)
vfix_add_test(vfix_behavior_closed_loop_tests SOURCES closed_loop_test.cpp rig.cpp
  LABELS behaviors sim)
vfix_test_paths(vfix_behavior_closed_loop_tests
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_include_directories(vfix_behavior_closed_loop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(vfix_behavior_closed_loop_tests ${_vfix_behavior_plugins})

# The switch requests across threads: TSan runs this one (label concurrency).
vfix_add_test(vfix_behavior_mode_tests SOURCES mode_set_test.cpp rig.cpp
  LIBRARIES Threads::Threads LABELS behaviors concurrency)
vfix_test_paths(vfix_behavior_mode_tests
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_include_directories(vfix_behavior_mode_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(vfix_behavior_mode_tests ${_vfix_behavior_plugins})

# The rules of a script at run time, and the telemetry they read (TSan runs
# the concurrency test of the triple buffer).
vfix_add_test(vfix_rules_tests SOURCES rules_test.cpp rig.cpp
  LIBRARIES Threads::Threads LABELS behaviors concurrency)
vfix_test_paths(vfix_rules_tests
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_include_directories(vfix_rules_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(vfix_rules_tests ${_vfix_behavior_plugins})
