# tests: scene building and the run session's pieces
# The builder on hand-written SceneSpecs (the built plugins, the shipped
# phantom), the command line's flags as a spec, and a generation swapped in
# while the real loop runs (TSan runs that one: label concurrency).
set(_vfix_scene_plugins sim_master sim_slave surface_following curve_following wall
    position_following model_mediated autonomous_scan dvrk_mtm cartesian_slave)

vfix_add_test(vfix_scene_build_test SOURCES scene_build_test.cpp flags_spec_test.cpp
  switch_protocol_test.cpp source_watch_test.cpp servo_ci_command_test.cpp spec_change_test.cpp
  LIBRARIES vfix_cli LABELS scene)
vfix_test_paths(vfix_scene_build_test
  VFIX_TEST_PLUGIN_BUILD_DIR="${VFIX_TEST_PLUGIN_DIR}")
add_dependencies(vfix_scene_build_test vfix_test_plugins)
vfix_add_test(vfix_scene_switch_test SOURCES scene_switch_test.cpp
  LIBRARIES Threads::Threads LABELS scene concurrency)
if(TARGET vfix_rtguard)
  target_link_libraries(vfix_scene_switch_test PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>")
  set_target_properties(vfix_scene_switch_test PROPERTIES ENABLE_EXPORTS ON)
endif()
# The device error state: a faulting test device, the scene's zero force,
# the main thread's recovery (TSan runs the threaded case).
vfix_add_test(vfix_device_fault_test SOURCES device_fault_test.cpp
  LIBRARIES Threads::Threads LABELS scene concurrency)
target_compile_definitions(vfix_device_fault_test PRIVATE
  VFIX_TEST_PLUGIN_BUILD_DIR="${VFIX_TEST_PLUGIN_DIR}")
add_dependencies(vfix_device_fault_test vfix_test_plugins)
# A study's trial monitor: the judge alone, and around the switch in the
# real loop with the main thread reading its results (TSan: concurrency).
vfix_add_test(vfix_trial_monitor_test SOURCES trial_monitor_test.cpp
  LIBRARIES Threads::Threads LABELS scene concurrency)
if(TARGET vfix_rtguard)
  target_link_libraries(vfix_trial_monitor_test PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>")
  set_target_properties(vfix_trial_monitor_test PROPERTIES ENABLE_EXPORTS ON)
endif()
foreach(t vfix_scene_build_test vfix_scene_switch_test vfix_trial_monitor_test)
  vfix_test_paths(${t}
    VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
    VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(${t} ${_vfix_scene_plugins})
endforeach()
