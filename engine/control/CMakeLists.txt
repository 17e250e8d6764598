# The slave's controller: a static library on the public SDK alone (Eigen
# through frames.hpp), not sources of libvfix, so that the bundled sim_slave
# plugin (which may not link libvfix) runs the very code the engine and the
# tests run. Position-independent because it ends up in shared objects;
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
# Engine code keeps using control::; the symbols stay hidden inside libvfix,
# so tests of control/ link vfix_control themselves.
target_link_libraries(vfix_engine PRIVATE vfix_control)
