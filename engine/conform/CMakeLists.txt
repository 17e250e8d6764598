# The conformance suite (`vfix conform`): the checks a plugin must pass, the
# child-process runner that isolates each one, and the reports. Sources join
# libvfix; one file per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(vfix_engine PRIVATE ${_room_sources})
