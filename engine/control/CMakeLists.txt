# The slave's controller: a static library on the public SDK alone (Eigen
# through frames.hpp), not sources of libvfix, so that the bundled sim_slave
# plugin (which may not link libvfix) runs the very code the engine and the
# tests run (its links: engine/layers.cmake). Position-independent because it ends up in shared objects;
# hidden so that libvfix and each plugin keep private copies that never
# interpose on each other when loaded into one process.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_control STATIC ${_room_sources})
target_include_directories(vfix_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_link_libraries(vfix_control PUBLIC vfix_sdk)
set_target_properties(vfix_control PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# No room of libvfix stands on control/ (engine/layers.cmake): sim/ and the
# emulators link it, and tests of control/ link vfix_control themselves.
