# A room of libvfix (engine/CMakeLists.txt; its links: engine/layers.cmake);
# one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vfix_engine_room(core ${_room_sources})
target_compile_definitions(vfix_core PRIVATE VFIX_VERSION_STRING="${PROJECT_VERSION}")
# dlsym: the rt guard finds rtguard's interposer in the executable at run time.
target_link_libraries(vfix_core PRIVATE ${CMAKE_DL_LIBS})
# nlohmann::json (header-only) behind core/json_writer.cpp alone: the
# writer's header does not include it.
target_link_libraries(vfix_core PRIVATE nlohmann_json::nlohmann_json)
