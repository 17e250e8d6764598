# A room of libvfix (engine/CMakeLists.txt; its links: engine/layers.cmake);
# one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vfix_engine_room(record ${_room_sources})
# Compiled alone, not merged into a unity batch: adding a file here then
# leaves the room's other objects untouched.
set_source_files_properties(${_room_sources} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
