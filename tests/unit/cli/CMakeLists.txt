# tests: unit/cli, the pieces of `vfix register` below the command: the
# point-file reader and writer, the PNG encoder (decoded by libpng) and the
# plot; the run report's links section; and the point-file fuzz target's
# checks over its corpus.
vfix_add_test(vfix_point_io_test SOURCES point_io_test.cpp LABELS geometry)
vfix_add_test(vfix_register_parts_test SOURCES png_writer_test.cpp nearest_points_test.cpp
  LIBRARIES vfix_cli PNG::PNG ZLIB::ZLIB LABELS cli)
# The run report's links section (the kernel's drops beside the rejects).
vfix_add_test(vfix_link_report_test SOURCES link_report_test.cpp LIBRARIES vfix_cli LABELS cli)

# Replayed by a plain main, as the mesh corpus is: in every build, under
# the sanitizers in debug.
set(_fuzz ${PROJECT_SOURCE_DIR}/tests/fuzz)
add_executable(vfix_points_corpus_replay ${_fuzz}/fuzz_points.cpp ${_fuzz}/replay_main.cpp)
target_link_libraries(vfix_points_corpus_replay PRIVATE vfix_engine)
set_target_properties(vfix_points_corpus_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_test(NAME vfix_points_corpus_replay COMMAND vfix_points_corpus_replay ${_fuzz}/corpus/points)
set_tests_properties(vfix_points_corpus_replay PROPERTIES LABELS geometry TIMEOUT 120)
# The run report's per-fixture activity and the priority warnings (issue 21).
vfix_add_test(vfix_fixture_report_test SOURCES fixture_report_test.cpp
  LIBRARIES vfix_cli nlohmann_json::nlohmann_json LABELS cli)
# The live view's warnings: once per episode, the report's words (issue 21).
vfix_add_test(vfix_live_warnings_test SOURCES live_warnings_test.cpp LIBRARIES vfix_cli LABELS cli)
