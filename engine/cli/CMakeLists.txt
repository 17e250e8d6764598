# The `vfix` command.
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(_cli_sources)
  add_executable(vfix ${_cli_sources})
  target_link_libraries(vfix PRIVATE vfix_engine)
  if(TARGET vfix_rtguard)
    # Whole archive: the interposed malloc must win even if nothing names it.
    target_link_libraries(vfix PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>")
  endif()
  set_target_properties(vfix PROPERTIES
    BUILD_RPATH "${PROJECT_BINARY_DIR}/lib"
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
