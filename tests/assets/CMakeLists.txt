vfix_add_test(vfix_assets_test SOURCES assets_test.cpp LIBRARIES vfix_sim LABELS unit)
vfix_test_paths(vfix_assets_test
  VFIX_MAKE_ASSETS="$<TARGET_FILE:vfix_make_assets>" VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
add_dependencies(vfix_assets_test vfix_make_assets)
