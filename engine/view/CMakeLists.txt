# The live view (docs/view.md): a static library that vfix_cli links, not a
# room of libvfix, so that the Boost.Beast translation unit (view_server.cpp,
# ~5 s and 400 MB to compile) is built only for the vfix command and the
# view's tests. Its links: engine/layers.cmake.
file(GLOB _view_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_view STATIC ${_view_sources})
target_include_directories(vfix_view PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine>)
target_link_libraries(vfix_view PUBLIC vfix_sdk Threads::Threads
  PRIVATE Boost::headers nlohmann_json::nlohmann_json)
# Alone in a unity build: Beast's headers are the cost to keep in one place.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/view_server.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# GCC 12 at -O3 flags Asio's scheduler (scheduler.ipp:325, a thread_info
# cast it knows is non-null) through inlining into this file: Asio's code,
# not ours, so the one warning is off for the one file.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/view_server.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-null-dereference")
