# `cmake --install` lays out: bin/vfix, lib/libvfix.so, lib/vfix/plugins/*.so,
# include/vfix/*, share/vfix/scripts/*.vfx (the example scripts; their paths
# to ../assets hold in the installed tree too), and lib/cmake/vfix/ so that find_package(vfix) gives
# vfix::sdk (headers for plugin authors), vfix::engine and vfix_add_plugin().
include(CMakePackageConfigHelpers)
set(VFIX_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/vfix)

install(DIRECTORY engine/include/vfix DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS vfix_sdk EXPORT vfixTargets)
install(TARGETS vfix_engine EXPORT vfixTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET vfix)
  install(TARGETS vfix RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS vfix-guardian RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
get_property(_vfix_plugins GLOBAL PROPERTY VFIX_BUNDLED_PLUGINS)
if(_vfix_plugins)
  install(TARGETS ${_vfix_plugins} LIBRARY DESTINATION ${VFIX_INSTALL_PLUGINDIR})
endif()
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vfix/scripts
        FILES_MATCHING PATTERN "*.vfx")
install(EXPORT vfixTargets NAMESPACE vfix:: DESTINATION ${VFIX_CMAKEDIR})
configure_package_config_file(cmake/vfixConfig.cmake.in
  ${PROJECT_BINARY_DIR}/vfixConfig.cmake INSTALL_DESTINATION ${VFIX_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vfixConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vfixConfig.cmake ${PROJECT_BINARY_DIR}/vfixConfigVersion.cmake
        cmake/VfixPlugin.cmake DESTINATION ${VFIX_CMAKEDIR})
