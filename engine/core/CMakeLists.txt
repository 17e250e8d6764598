# Sources of this room join libvfix; one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(vfix_engine PRIVATE ${_room_sources})
# nlohmann::json (header-only) behind core/json_writer.cpp alone: the
# writer's header does not include it.
target_link_libraries(vfix_engine PRIVATE nlohmann_json::nlohmann_json)
