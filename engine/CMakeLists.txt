# The public SDK: what a plugin author includes, and nothing else.
add_library(vfix_sdk INTERFACE)
add_library(vfix::sdk ALIAS vfix_sdk)
target_include_directories(vfix_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vfix_sdk INTERFACE Eigen3::Eigen)
target_compile_features(vfix_sdk INTERFACE cxx_std_20)
set_target_properties(vfix_sdk PROPERTIES EXPORT_NAME sdk)

# libvfix: every room adds its sources with target_sources().
add_library(vfix_engine SHARED)
add_library(vfix::engine ALIAS vfix_engine)
set_target_properties(vfix_engine PROPERTIES OUTPUT_NAME vfix
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# The engine's internal headers are not installed: the SDK is the contract.
target_include_directories(vfix_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
set_target_properties(vfix_engine PROPERTIES EXPORT_NAME engine)
target_compile_definitions(vfix_engine PRIVATE VFIX_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(vfix_engine PUBLIC vfix_sdk Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS} embree CGAL::CGAL NLopt::nlopt)

add_subdirectory(rtguard)
add_subdirectory(core)
add_subdirectory(plugin)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(devio)
add_subdirectory(emulate)
add_subdirectory(model)
add_subdirectory(explore)
add_subdirectory(register)
add_subdirectory(record)
add_subdirectory(bench)
add_subdirectory(loop)
add_subdirectory(scene)
add_subdirectory(dsl)
add_subdirectory(conform)
add_subdirectory(cli)

# Unity builds (CMAKE_UNITY_BUILD, the presets' default) merge a room's
# sources into a few translation units; these define helpers of the same
# name in their anonymous namespaces, or give a class a member of an
# anonymous-namespace type (-Wsubobject-linkage), so they compile alone.
set_source_files_properties(
  conform/check_force_limit_behavior.cpp conform/check_continuous_behavior.cpp
  conform/check_realtime_evaluate_behavior.cpp
  geometry/shape_generators.cpp geometry/cgal_aabb_closest.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
