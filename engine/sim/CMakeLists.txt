# The simulator: the environment (a surface model touched by a ball probe,
# the known deformation of the phantom), the slave stage under control/, the
# force sensor, and the master arm under a scripted operator. A static
# library on the public SDK and control/ alone, so that the bundled sim_master
# and sim_slave plugins (which may not link libvfix) and the tests and asset
# generator (which do) all run the same code. Position-independent because it
# ends up in shared objects; hidden so that two plugins loaded in one process
# do not export clashing copies.
file(GLOB _sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_sim STATIC ${_sim_sources})
target_include_directories(vfix_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
# vfix_control: by the layer table (engine/layers.cmake).
target_link_libraries(vfix_sim PUBLIC vfix_sdk)
set_target_properties(vfix_sim PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
