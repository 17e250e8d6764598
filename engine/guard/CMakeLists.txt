# The guardian (docs/devices.md, "The guardian"): the block an engine and
# its guardian share, their messages, the engine's client (which the plugin
# room's host hands to device plugins) and the guardian's watch; and the
# vfix-guardian executable, which links this room alone: no plugins, no
# scene, nothing of libvfix but these objects.
vfix_engine_room(guard
  ${CMAKE_CURRENT_SOURCE_DIR}/guard_block.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/guard_protocol.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/guard_client.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/guardian.cpp)

add_executable(vfix-guardian ${CMAKE_CURRENT_SOURCE_DIR}/guardian_main.cpp
  $<TARGET_OBJECTS:vfix_guard>)
target_include_directories(vfix-guardian PRIVATE ${PROJECT_SOURCE_DIR}/engine)
