# The conformance suite (`vfix conform`): the checks a plugin must pass, the
# child-process runner that isolates each one, and the reports. A room of
# libvfix (engine/CMakeLists.txt; its links: engine/layers.cmake); one file
# per purpose, globbed.
file(GLOB _room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vfix_engine_room(conform ${_room_sources})
# Unity builds (CMAKE_UNITY_BUILD, the presets' default) merge a room's
# sources into a few translation units; these define helpers of the same
# name in their anonymous namespaces, or give a class a member of an
# anonymous-namespace type (-Wsubobject-linkage), so they compile alone.
set_source_files_properties(check_force_limit_behavior.cpp check_continuous_behavior.cpp
  check_realtime_evaluate_behavior.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
