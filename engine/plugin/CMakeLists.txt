# Sources of this room join libvfix; one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(vfix_engine PRIVATE ${_room_sources})
# The installed plugin directory relative to the prefix (lib/vfix/plugins, or
# lib/<triplet>/vfix/plugins on Debian), so an installed vfix finds its own.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/search_path.cpp
  TARGET_DIRECTORY vfix_engine
  PROPERTIES COMPILE_DEFINITIONS "VFIX_INSTALL_PLUGINDIR=\"${VFIX_INSTALL_PLUGINDIR}\"")
