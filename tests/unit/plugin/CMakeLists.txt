# tests: unit/plugin (and core/units, which the plugin schemas are built on).
# Every test carries a label: tests/CMakeLists.txt passes LABELS before
# ENVIRONMENT, and an empty label list would swallow the ENVIRONMENT keyword.
set(_handmade ${PROJECT_SOURCE_DIR}/tests/plugins/broken)

vfix_add_test(test_units SOURCES test_units.cpp LABELS plugin)
vfix_add_test(test_plugin_names SOURCES test_plugin_names.cpp LABELS plugin)
vfix_add_test(test_plugin_schema SOURCES test_plugin_schema.cpp LIBRARIES GTest::gmock
  LABELS plugin)
vfix_add_test(test_plugin_params SOURCES test_plugin_params.cpp LABELS plugin)
target_include_directories(test_plugin_schema PRIVATE ${_handmade})
target_include_directories(test_plugin_params PRIVATE ${_handmade})

# These load the plugins of tests/plugins.
vfix_add_test(test_plugin_loader SOURCES test_plugin_loader.cpp
  LIBRARIES GTest::gmock LABELS plugin)
vfix_add_test(test_plugin_instances SOURCES test_plugin_instances.cpp alloc_counter.cpp
  LIBRARIES GTest::gmock LABELS plugin)
vfix_add_test(test_plugin_report SOURCES test_plugin_report.cpp
  LABELS plugin)
foreach(t test_plugin_loader test_plugin_instances test_plugin_report)
  add_dependencies(${t} vfix_test_plugins)
endforeach()

# The log queue under several producers: the TSan preset runs this label.
# (One label only, for the same reason as above.)
vfix_add_test(test_plugin_log_queue SOURCES test_plugin_log_queue.cpp alloc_counter.cpp
  LIBRARIES GTest::gmock LABELS concurrency)
