# tests: the live view (engine/view): its server against a Beast client
# with the real loop running the phantom scene, and its access checks.
vfix_add_test(vfix_view_test SOURCES view_test.cpp
  LIBRARIES vfix_view Boost::headers nlohmann_json::nlohmann_json Threads::Threads LABELS view)
vfix_test_paths(vfix_view_test
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_include_directories(vfix_view_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/scene)
add_dependencies(vfix_view_test sim_master sim_slave surface_following)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/view_test.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-null-dereference")
