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

# Tests that load these depend on this one target.
add_custom_target(vfix_test_plugins ALL
  DEPENDS ${_broken}/not_a_library.so)
add_dependencies(vfix_test_plugins testplugin_wall testplugin_device ${_broken_targets}
  broken_dup_wall broken_missing_dep)
