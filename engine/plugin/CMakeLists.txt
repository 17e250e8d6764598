# A room of libvfix (engine/CMakeLists.txt; its links: engine/layers.cmake);
# one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vfix_engine_room(plugin ${_room_sources})
# dlopen: the loader.
target_link_libraries(vfix_plugin PRIVATE ${CMAKE_DL_LIBS})
# The installed plugin directory relative to the prefix (lib/vfix/plugins, or
# lib/<triplet>/vfix/plugins on Debian), so an installed vfix finds its own.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/search_path.cpp
  PROPERTIES COMPILE_DEFINITIONS "VFIX_INSTALL_PLUGINDIR=\"${VFIX_INSTALL_PLUGINDIR}\"")
