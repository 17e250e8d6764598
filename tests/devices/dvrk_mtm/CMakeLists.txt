# tests: the dVRK MTM over the sawSocketStreamer. The JSON codec and the
# impedance law alone; the plugin (the built .so, dlopen'ed as the engine
# does) against the in-process emulator on loopback, faults included; its
# read/write under the rtguard interposer; the fuzz corpus replayed.
# The dVRK's own datagrams (issue 18): golden/dvrk-wire, read by the codec
# and the plugin tests.
set(_wire_dir VFIX_DVRK_WIRE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden/dvrk-wire")
set(_mtm_defs VFIX_DVRK_MTM_SO="$<TARGET_FILE:dvrk_mtm>" ${_wire_dir})

vfix_add_test(vfix_dvrk_mtm_codec_tests SOURCES codec_test.cpp impedance_test.cpp golden_wire_test.cpp
  LIBRARIES vfix_devio LABELS devices)
vfix_test_paths(vfix_dvrk_mtm_codec_tests ${_wire_dir})

# The streamer configs shipped for the dVRK console (assets/dvrk/).
vfix_add_test(vfix_dvrk_mtm_config_tests SOURCES streamer_config_test.cpp
  LIBRARIES nlohmann_json::nlohmann_json LABELS devices)
vfix_test_paths(vfix_dvrk_mtm_config_tests VFIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  VFIX_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

# The plugin has a watchdog thread of its own: the TSan preset runs these
# (label concurrency).
vfix_add_test(vfix_dvrk_mtm_plugin_tests SOURCES plugin_test.cpp faults_test.cpp emulator_test.cpp
  attacks_test.cpp golden_link_test.cpp
  LIBRARIES vfix_emulate vfix_sim_test_harness LABELS devices concurrency WAITS)
vfix_test_paths(vfix_dvrk_mtm_plugin_tests ${_mtm_defs})
add_dependencies(vfix_dvrk_mtm_plugin_tests dvrk_mtm)

if(TARGET vfix_rtguard)
  vfix_add_test(vfix_dvrk_mtm_noalloc_tests SOURCES noalloc_test.cpp
    LIBRARIES vfix_emulate vfix_sim_test_harness "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>"
    LABELS devices)
  vfix_test_paths(vfix_dvrk_mtm_noalloc_tests ${_mtm_defs})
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

# Link 2 (ROS 1): a rosmaster of the test's own, the emulator taking the
# topic in-process and as a `vfix emulate mtm --ros` child (the TCP wire),
# read/write under the rtguard interposer on the ROS stream. ros_probe.cpp
# asks roscpp about its sockets, as C++17 (ROS 1's messages are not C++20).
if(TARGET vfix_ros1)
  add_library(vfix_dvrk_mtm_ros_probe STATIC ros_probe.cpp)
  set_target_properties(vfix_dvrk_mtm_ros_probe PROPERTIES CXX_STANDARD 17 UNITY_BUILD OFF)
  target_link_libraries(vfix_dvrk_mtm_ros_probe PUBLIC vfix_ros1)
  set(_ros_libs vfix_emulate vfix_sim_test_harness vfix_dvrk_mtm_ros_probe)
  if(TARGET vfix_rtguard)
    list(APPEND _ros_libs "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>")
  endif()
  vfix_add_test(vfix_dvrk_mtm_ros_tests SOURCES ros_link_test.cpp ros_console_test.cpp
    LIBRARIES ${_ros_libs} LABELS devices WAITS)
  vfix_test_paths(vfix_dvrk_mtm_ros_tests ${_mtm_defs} VFIX_EXE="$<TARGET_FILE:vfix>")
  target_include_directories(vfix_dvrk_mtm_ros_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(TARGET vfix_rtguard)
    target_compile_definitions(vfix_dvrk_mtm_ros_tests PRIVATE VFIX_TEST_RTGUARD=1)
    set_target_properties(vfix_dvrk_mtm_ros_tests PROPERTIES ENABLE_EXPORTS ON)
  endif()
  add_dependencies(vfix_dvrk_mtm_ros_tests dvrk_mtm vfix)
endif()

# The crtk_msgs types carried by hand (engine/devio/ros1_crtk_msgs.hpp)
# against genmsg's MD5 sums of their .msg files (skipped, 77, without
# python3-genmsg; /usr/bin/python3: Debian's, where genmsg is installed).
if(TARGET vfix_ros1)
  add_test(NAME vfix_crtk_msgs_md5
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/crtk_md5_check.py
      ${PROJECT_SOURCE_DIR}/engine/devio/ros1_msgs/crtk_msgs ${CMAKE_CURRENT_SOURCE_DIR}/ros1_msgs/std_msgs
      ${PROJECT_SOURCE_DIR}/engine/devio/ros1_crtk_msgs.hpp ${VFIX_STD_MSGS_INCLUDE}/std_msgs/Header.h)
  set_tests_properties(vfix_crtk_msgs_md5 PROPERTIES LABELS "devices;unit" SKIP_RETURN_CODE 77 TIMEOUT 60)
endif()

# The engine's loop (`vfix run`) against a `vfix emulate mtm` process that
# falls silent or faults, and (with ROS 1) over the ROS link against a
# rosmaster of the test's own.
set(_loop_sources loop_silence_test.cpp loop_fault_test.cpp)
if(TARGET vfix_ros1)
  list(APPEND _loop_sources loop_ros_test.cpp)
endif()
vfix_add_test(vfix_dvrk_mtm_loop_tests SOURCES ${_loop_sources} LABELS devices integration WAITS)
target_include_directories(vfix_dvrk_mtm_loop_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration
  ${PROJECT_SOURCE_DIR}/tests)
vfix_test_paths(vfix_dvrk_mtm_loop_tests VFIX_BINARY="$<TARGET_FILE:vfix>")
add_dependencies(vfix_dvrk_mtm_loop_tests vfix dvrk_mtm wall)
