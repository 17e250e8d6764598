# tests: the live view (engine/view): its server against a Beast client
# with the real loop running the phantom scene, and its access checks.
vfix_add_test(vfix_view_test SOURCES view_test.cpp
  LIBRARIES vfix_view Boost::headers nlohmann_json::nlohmann_json Threads::Threads LABELS view)
vfix_test_paths(vfix_view_test
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  VFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VFIX_BINARY="$<TARGET_FILE:vfix>"
  VFIX_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts" VFIX_TEST_PLUGIN_DIR="${VFIX_TEST_PLUGIN_DIR}")
target_include_directories(vfix_view_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/scene)
# vfix itself and its plugins: a page's change through `vfix run
# --view-allow-changes`, the scan plan's scene (the demo's modes), and the
# warnings' runs with the starved priority's and an allocating plugin.
get_property(_bundled GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
add_dependencies(vfix_view_test sim_master sim_slave surface_following curve_following
  model_mediated autonomous_scan position_following vfix press_zone_inert faulty_realtime_alloc
  ${_bundled})
# As engine/view/CMakeLists.txt says: Asio's and libstdc++'s inlined code.
# -O1: the Beast client's templates are the test's compile time (see there).
target_compile_options(vfix_view_test PRIVATE -Wno-null-dereference -O1
  $<$<CXX_COMPILER_ID:GNU>:-Wno-tsan>)

# The view's display meshes: decimation for the page, its thread and cache
# (no Beast here: a quick build).
vfix_add_test(vfix_display_mesh_test SOURCES display_mesh_test.cpp
  LIBRARIES vfix_view nlohmann_json::nlohmann_json LABELS view)

# The live view's page in a real browser (view_browser_test.py): Debian's
# headless Chromium over the DevTools protocol, against `vfix run
# scripts/demo.vfx --view`. Release preset only: the checks are the page's
# and the server's behaviour, not memory or races (the server's own tests
# run under the sanitizers), and a sanitized vfix would stretch the browser's
# waits. Skipped (77) only where no Chromium binary exists; needs the view
# server (room engine/view) and the built page (vfix_web).
if(TARGET vfix_view AND TARGET vfix AND TARGET vfix_web AND NOT VFIX_SANITIZE)
  add_test(NAME view_browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/view_browser_test.py
      --vfix $<TARGET_FILE:vfix> --web ${PROJECT_BINARY_DIR}/share/vfix/web
      --script ${PROJECT_SOURCE_DIR}/scripts/demo.vfx
      --warn-script ${CMAKE_CURRENT_SOURCE_DIR}/starve_live.vfx
      --warn-plugins ${VFIX_TEST_PLUGIN_DIR}/starve/inert
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/work)
  # The browser's GPU process and renderer beside vfix: two slots (a core).
  set_tests_properties(view_browser PROPERTIES LABELS "browser" SKIP_RETURN_CODE 77
    TIMEOUT 60 PROCESSORS 2)
endif()
