# Plugins that only tests load. good/ holds well-formed ones (a scan of it
# must stay clean); broken/ holds one deliberately broken plugin per refusal
# the loader makes, each differing from a good one in one way.
set(_good ${VFIX_TEST_PLUGIN_DIR}/good)
set(_broken ${VFIX_TEST_PLUGIN_DIR}/broken)
set(_hidden ${PROJECT_BINARY_DIR}/tests/plugin-deps-hidden)

vfix_add_plugin(testplugin_wall SOURCES good/test_wall.cpp OUTPUT_DIRECTORY ${_good})
vfix_add_plugin(testplugin_device SOURCES good/test_device.cpp OUTPUT_DIRECTORY ${_good})

set(_broken_targets)
foreach(case no_entry null_entry abi_version struct_size behavior_kind
        schema_range schema_unit schema_name schema_many)
  vfix_add_plugin(broken_${case} SOURCES broken/${case}.cpp OUTPUT_DIRECTORY ${_broken})
  list(APPEND _broken_targets broken_${case})
endforeach()

# The same fixture as good/ again: "duplicate fixture 'test_wall'".
vfix_add_plugin(broken_dup_wall SOURCES good/test_wall.cpp OUTPUT_DIRECTORY ${_broken})

# A dependency the runtime loader will not find: built into a directory that
# is on no library path, and the plugin gets no rpath to it.
add_library(vfixtest_absent SHARED helper/absent.cpp)
set_target_properties(vfixtest_absent PROPERTIES
  VERSION 3.0.0 SOVERSION 3 LIBRARY_OUTPUT_DIRECTORY ${_hidden})
vfix_add_plugin(broken_missing_dep SOURCES broken/missing_dep.cpp LIBRARIES vfixtest_absent
  OUTPUT_DIRECTORY ${_broken})
set_target_properties(broken_missing_dep PROPERTIES SKIP_BUILD_RPATH ON)

# A text file named like a plugin, copied at build time.
add_custom_command(OUTPUT ${_broken}/not_a_library.so
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/broken/not_a_library.so.txt
          ${_broken}/not_a_library.so
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/broken/not_a_library.so.txt
  COMMENT "Writing the not-a-library test plugin")

# ABI 2's factory: one library of three plugins, one declaring a name twice,
# and one counting its init and deinit (a copy named "refuse" refuses init).
set(_multi ${VFIX_TEST_PLUGIN_DIR}/multi)
vfix_add_plugin(multi_plugins SOURCES multi/multi.cpp OUTPUT_DIRECTORY ${_multi})
vfix_add_plugin(multi_twins SOURCES multi/twins.cpp OUTPUT_DIRECTORY ${_multi})
vfix_add_plugin(multi_init_probe SOURCES multi/init_probe.cpp OUTPUT_DIRECTORY ${_multi})
vfix_add_plugin(multi_init_refuse SOURCES multi/init_probe.cpp OUTPUT_DIRECTORY ${_multi})

# The error state: a master that faults on a schedule.
vfix_add_plugin(fault_device SOURCES fault/fault_device.cpp
  OUTPUT_DIRECTORY ${VFIX_TEST_PLUGIN_DIR}/fault)

# Built against the frozen ABI 1.4 headers in abi1/include (not the engine's):
# what a third party built for vfix 1.x. Three must load through the
# adapter; abi1_zero (ABI version 0) must be refused, saying how to rebuild.
set(_abi1_targets)
foreach(case wall device hold zero)
  add_library(abi1_${case} MODULE abi1/abi1_${case}.cpp)
  target_include_directories(abi1_${case} BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abi1/include)
  target_link_libraries(abi1_${case} PRIVATE Eigen3::Eigen)
  target_compile_features(abi1_${case} PRIVATE cxx_std_20)
  set_target_properties(abi1_${case} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${VFIX_TEST_PLUGIN_DIR}/abi1)
  list(APPEND _abi1_targets abi1_${case})
endforeach()

# Devices with a scene check ("vfix.device-check/1"), in a directory of
# their own: one library that refuses some scenes and one that accepts all,
# and one whose table the loader refuses.
set(_check ${VFIX_TEST_PLUGIN_DIR}/check)
vfix_add_plugin(check_devices SOURCES check/check_devices.cpp OUTPUT_DIRECTORY ${_check})
vfix_add_plugin(check_null_table SOURCES check/check_null_table.cpp OUTPUT_DIRECTORY ${_check})

# Tests that load these depend on this one target.
add_custom_target(vfix_test_plugins ALL
  DEPENDS ${_broken}/not_a_library.so)
add_dependencies(vfix_test_plugins testplugin_wall testplugin_device ${_broken_targets}
  broken_dup_wall broken_missing_dep multi_plugins multi_twins multi_init_probe
  multi_init_refuse fault_device check_devices check_null_table ${_abi1_targets})

# Issue 21's starved priority: one fixture built twice, each in a directory
# of its own (the same name): returning an inert element outside its region
# (starve/inert) or no element (starve/fixed).
vfix_add_plugin(press_zone_inert SOURCES starve/press_zone.cpp
  OUTPUT_DIRECTORY ${VFIX_TEST_PLUGIN_DIR}/starve/inert)
target_compile_definitions(press_zone_inert PRIVATE VFIX_TEST_INERT_OUTSIDE)
vfix_add_plugin(press_zone_fixed SOURCES starve/press_zone.cpp
  OUTPUT_DIRECTORY ${VFIX_TEST_PLUGIN_DIR}/starve/fixed)
foreach(t press_zone_inert press_zone_fixed)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME press_zone)
endforeach()
add_dependencies(vfix_test_plugins press_zone_inert press_zone_fixed)
