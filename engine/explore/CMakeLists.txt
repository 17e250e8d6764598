# A room of libvfix (engine/CMakeLists.txt; its links: engine/layers.cmake);
# one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vfix_engine_room(explore ${_room_sources})
# NLopt: probe calibration and the shortest raster's direction.
target_link_libraries(vfix_explore PRIVATE NLopt::nlopt)
