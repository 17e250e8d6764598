# tests: the live view (engine/view): its server against a Beast client
# with the real loop running the phantom scene, and its access checks.
vfix_add_test(vfix_view_test SOURCES view_test.cpp
  LIBRARIES vfix_view Boost::headers nlohmann_json::nlohmann_json Threads::Threads LABELS view)
vfix_test_paths(vfix_view_test
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_include_directories(vfix_view_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/scene)
add_dependencies(vfix_view_test sim_master sim_slave surface_following)
# As engine/view/CMakeLists.txt says: Asio's and libstdc++'s inlined code.
# -O1: the Beast client's templates are the test's compile time (see there).
target_compile_options(vfix_view_test PRIVATE -Wno-null-dereference -O1
  $<$<CXX_COMPILER_ID:GNU>:-Wno-tsan>)
