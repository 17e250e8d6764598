# A room of libvfix (engine/CMakeLists.txt; its links: engine/layers.cmake);
# one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vfix_engine_room(model ${_room_sources})
