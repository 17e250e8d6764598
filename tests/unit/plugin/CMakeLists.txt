# tests: unit/plugin (and core/units, which the plugin schemas are built on).
# Every test carries exactly one label: tests/CMakeLists.txt passes LABELS
# before ENVIRONMENT, and an empty or multi-entry label list garbles the
# ENVIRONMENT property (VFIX_TEST_PLUGIN_DIR would be lost).
set(_handmade ${PROJECT_SOURCE_DIR}/tests/plugins/broken)  # handmade.hpp

vfix_add_test(test_units SOURCES test_units.cpp LABELS plugin)
vfix_add_test(test_plugin_names SOURCES test_plugin_names.cpp LABELS plugin)
vfix_add_test(test_plugin_schema SOURCES test_plugin_schema.cpp LIBRARIES GTest::gmock
  LABELS plugin)
vfix_add_test(test_plugin_params SOURCES test_plugin_params.cpp LABELS plugin)

# These load the plugins of tests/plugins.
vfix_add_test(test_plugin_loader SOURCES test_plugin_loader.cpp
  LIBRARIES GTest::gmock LABELS plugin)
vfix_add_test(test_plugin_instances SOURCES test_plugin_instances.cpp alloc_counter.cpp
  LIBRARIES GTest::gmock LABELS plugin)
vfix_add_test(test_plugin_report SOURCES test_plugin_report.cpp LABELS plugin)
vfix_add_test(test_plugin_abi SOURCES test_plugin_abi.cpp LIBRARIES GTest::gmock ${CMAKE_DL_LIBS}
  LABELS plugin)
foreach(t test_plugin_loader test_plugin_instances test_plugin_report test_plugin_abi)
  add_dependencies(${t} vfix_test_plugins)
endforeach()

foreach(t test_plugin_schema test_plugin_params test_plugin_instances)
  target_include_directories(${t} PRIVATE ${_handmade})
endforeach()

# The log queue under several producers: the TSan preset runs this label.
vfix_add_test(test_plugin_log_queue SOURCES test_plugin_log_queue.cpp alloc_counter.cpp
  LIBRARIES GTest::gmock LABELS concurrency)

# The SDK's runtime vectors under a writer that never pauses (TSan: concurrency).
vfix_add_test(test_sdk_params SOURCES test_sdk_params.cpp LIBRARIES Threads::Threads
  LABELS concurrency)

# It replaces the global operator new/delete: merged into a unity source,
# GCC pairs them with the other files' calls (-Wmismatched-new-delete).
set_source_files_properties(alloc_counter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
