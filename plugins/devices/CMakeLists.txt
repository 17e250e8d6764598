# bundled devices plugins: one add_subdirectory per plugin (the simulation
# models they run are engine/sim's vfix_sim; the networked ones' links and
# wire formats are engine/devio's vfix_devio)
add_subdirectory(sim_master)
add_subdirectory(sim_slave)
foreach(_device cartesian_slave dvrk_mtm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_device}/CMakeLists.txt)
    add_subdirectory(${_device})
  endif()
endforeach()
