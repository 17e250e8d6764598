# tests: the networked devices. The shared link (engine/devio) here; each
# device's codec, plugin, emulator and fault tests in its own folder.
vfix_add_test(vfix_udp_link_tests SOURCES udp_link_test.cpp LIBRARIES vfix_devio)
foreach(_device cartesian_slave dvrk_mtm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_device}/CMakeLists.txt)
    add_subdirectory(${_device})
  endif()
endforeach()
