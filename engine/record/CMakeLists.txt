# Sources of this room join libvfix; one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(vfix_engine PRIVATE ${_room_sources})
# Compiled alone, not merged into a unity batch: adding a file here then
# leaves the other rooms' batches (and their object files) untouched.
set_source_files_properties(${_room_sources} DIRECTORY ${PROJECT_SOURCE_DIR}/engine
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
