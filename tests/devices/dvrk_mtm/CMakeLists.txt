# tests: the dVRK MTM over the sawSocketStreamer. The JSON codec and the
# impedance law alone; the plugin (the built .so, dlopen'ed as the engine
# does) against the in-process emulator on loopback, faults included; its
# read/write under the rtguard interposer; the fuzz corpus replayed.
set(_mtm_defs VFIX_DVRK_MTM_SO="$<TARGET_FILE:dvrk_mtm>")

vfix_add_test(vfix_dvrk_mtm_codec_tests SOURCES codec_test.cpp impedance_test.cpp
  LIBRARIES vfix_devio LABELS devices)

vfix_add_test(vfix_dvrk_mtm_plugin_tests SOURCES plugin_test.cpp faults_test.cpp emulator_test.cpp
  LIBRARIES vfix_emulate vfix_sim_test_harness LABELS devices)
target_compile_definitions(vfix_dvrk_mtm_plugin_tests PRIVATE ${_mtm_defs})
add_dependencies(vfix_dvrk_mtm_plugin_tests dvrk_mtm)

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_dvrk_mtm_noalloc_tests SOURCES noalloc_test.cpp
    LIBRARIES vfix_emulate vfix_sim_test_harness "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>"
    LABELS devices)
  target_compile_definitions(vfix_dvrk_mtm_noalloc_tests PRIVATE ${_mtm_defs})
  set_target_properties(vfix_dvrk_mtm_noalloc_tests PROPERTIES ENABLE_EXPORTS ON)
  add_dependencies(vfix_dvrk_mtm_noalloc_tests dvrk_mtm)
endif()

# The fuzz target's checks over its corpus, driven by a plain main (g++).
set(_fuzz ${PROJECT_SOURCE_DIR}/tests/fuzz)
add_executable(vfix_streamer_json_corpus_replay ${_fuzz}/fuzz_streamer_json.cpp ${_fuzz}/replay_main.cpp)
target_link_libraries(vfix_streamer_json_corpus_replay PRIVATE vfix_devio)
set_target_properties(vfix_streamer_json_corpus_replay PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_test(NAME vfix_streamer_json_corpus_replay
  COMMAND vfix_streamer_json_corpus_replay ${_fuzz}/corpus/streamer_json)
set_tests_properties(vfix_streamer_json_corpus_replay PROPERTIES LABELS unit TIMEOUT 120)
