# tests: dsl. The front end (engine/dsl/) against the bundled plugins: the
# lexer, parser, units and compiler output (unit tests), the exact text of
# every error kind (errors/NAME.vfx -> errors/NAME.expected, one ctest each;
# VFIX_DSL_REGENERATE=1 rewrites the .expected files instead of comparing),
# and every example script in scripts/ (one ctest each).
get_property(_bundled GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
vfix_add_test(vfix_dsl_tests
  SOURCES lexer_test.cpp parser_test.cpp units_test.cpp render_test.cpp compiler_test.cpp
          include_test.cpp errors_test.cpp scripts_test.cpp support.cpp
  LABELS dsl)
target_compile_definitions(vfix_dsl_tests PRIVATE
  VFIX_BUILD_PLUGIN_DIR="${VFIX_PLUGIN_OUTPUT_DIR}"
  VFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(vfix_dsl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(_bundled)
  add_dependencies(vfix_dsl_tests ${_bundled})
endif()
