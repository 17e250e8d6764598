# The `vfix` command: main.cpp, and the subcommands in a static library that
# tests link too (the flags' SceneSpec, the spec summary, the run session).
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

add_library(vfix_cli STATIC ${_cli_sources})
# libvfix and vfix_emulate: by the layer table (engine/layers.cmake).
target_include_directories(vfix_cli PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_link_libraries(vfix_cli PUBLIC vfix_sdk)

add_executable(vfix ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# vfix run starts vfix-guardian from its own directory: built with it.
add_dependencies(vfix vfix-guardian)
target_link_libraries(vfix PRIVATE vfix_cli vfix_engine)
if(TARGET vfix_rtguard)
  # Whole archive: the interposed malloc must win even if nothing names it.
  target_link_libraries(vfix PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>")
endif()
set_target_properties(vfix PROPERTIES
  BUILD_RPATH "${PROJECT_BINARY_DIR}/lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# Alone, so that adding it left the other subcommands' unity batches as they were.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cmd_explore.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene_check.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cmd_view.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/script_models.cpp ${CMAKE_CURRENT_SOURCE_DIR}/live_warnings.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
