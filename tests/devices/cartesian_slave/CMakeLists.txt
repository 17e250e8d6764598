# tests: the Cartesian slave (its wire codec, the plugin through its .so,
# the emulator, every fault of issue 8, the attacks of issue 17, the
# no-allocation rule, and the same behaviour as sim_slave). The plugin harness and the slab/phantom
# scene come from tests/sim.
set(_cs_defs VFIX_CARTESIAN_SLAVE_SO="$<TARGET_FILE:cartesian_slave>")

vfix_add_test(vfix_slave_packet_tests SOURCES slave_packet_test.cpp LIBRARIES vfix_devio
  LABELS unit)
vfix_test_paths(vfix_slave_packet_tests
  VFIX_SLAVE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/slave_packet")

vfix_add_test(vfix_cartesian_slave_tests
  SOURCES slave_rig.cpp plugin_link_test.cpp emulator_test.cpp equivalence_test.cpp attacks_test.cpp
  LIBRARIES vfix_sim_test_harness vfix_emulate LABELS devices concurrency WAITS)
vfix_test_paths(vfix_cartesian_slave_tests ${_cs_defs})
add_dependencies(vfix_cartesian_slave_tests cartesian_slave sim_slave)

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_cartesian_slave_noalloc_tests SOURCES slave_rig.cpp noalloc_test.cpp
    LIBRARIES vfix_sim_test_harness vfix_devio "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>"
    LABELS devices)
  vfix_test_paths(vfix_cartesian_slave_noalloc_tests ${_cs_defs})
  set_target_properties(vfix_cartesian_slave_noalloc_tests PROPERTIES ENABLE_EXPORTS ON)
  add_dependencies(vfix_cartesian_slave_noalloc_tests cartesian_slave)
endif()

vfix_add_test(vfix_emulate_slave_cli_tests SOURCES slave_rig.cpp cli_test.cpp
  LIBRARIES vfix_sim_test_harness vfix_devio LABELS integration WAITS)
vfix_test_paths(vfix_emulate_slave_cli_tests ${_cs_defs}
  VFIX_BINARY="$<TARGET_FILE:vfix>" VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
add_dependencies(vfix_emulate_slave_cli_tests cartesian_slave sim_master vfix)

# The fuzz target's checks over its corpus, with a plain main (g++ builds
# have no libFuzzer): every committed input once.
set(_fuzz ${PROJECT_SOURCE_DIR}/tests/fuzz)
add_executable(vfix_slave_packet_corpus_replay ${_fuzz}/fuzz_slave_packet.cpp ${_fuzz}/replay_main.cpp)
target_link_libraries(vfix_slave_packet_corpus_replay PRIVATE vfix_devio)
set_target_properties(vfix_slave_packet_corpus_replay PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_test(NAME vfix_slave_packet_corpus_replay
  COMMAND vfix_slave_packet_corpus_replay ${_fuzz}/corpus/slave_packet)
set_tests_properties(vfix_slave_packet_corpus_replay PROPERTIES LABELS unit TIMEOUT 120)

# Unity builds: the tests share helper names in their anonymous namespaces.
set_source_files_properties(plugin_link_test.cpp emulator_test.cpp equivalence_test.cpp cli_test.cpp
  attacks_test.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
