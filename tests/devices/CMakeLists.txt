# tests: the networked devices. The shared link (engine/devio) here; each
# device's codec, plugin, emulator and fault tests in its own folder.
vfix_add_test(vfix_udp_link_tests SOURCES udp_link_test.cpp LIBRARIES vfix_devio)
foreach(_device cartesian_slave dvrk_mtm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_device}/CMakeLists.txt)
    add_subdirectory(${_device})
  endif()
endforeach()

# The attacks of issue 17 end to end: `vfix run` against attacking
# `vfix emulate mtm|slave` processes. Real time against 30 ms watchdogs:
# alone, label timing.
vfix_add_test(vfix_device_loop_attacks_tests SOURCES loop_attacks_test.cpp
  LABELS devices integration timing SERIAL)
target_include_directories(vfix_device_loop_attacks_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
vfix_test_paths(vfix_device_loop_attacks_tests VFIX_BINARY="$<TARGET_FILE:vfix>")
add_dependencies(vfix_device_loop_attacks_tests vfix dvrk_mtm cartesian_slave sim_master wall)
