# The live view (docs/view.md): a static library that vfix_cli links, not a
# room of libvfix, so that the Boost.Beast translation unit (view_server.cpp,
# ~5 s and 400 MB to compile) is built only for the vfix command and the
# view's tests. Its links: engine/layers.cmake.
file(GLOB _view_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vfix_view STATIC ${_view_sources})
target_include_directories(vfix_view PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine>)
target_link_libraries(vfix_view PUBLIC vfix_sdk Threads::Threads
  PRIVATE Boost::headers nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
# Alone in a unity build: Beast's headers are the cost to keep in one place.
# At -O1: a socket server at display rate needs no more, and the TU costs
# 25 s of CPU and 810 MB at -O3, 16.7 s at -O1, 13.5 s at -O0 (GCC 12,
# measured 2026-12-25; most of it is Beast's and Asio's templates).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/view_server.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS "-O1")
# GCC 12's flow-based -Wnull-dereference flags code of Asio's scheduler
# (scheduler.ipp:325, a thread_info cast it knows is non-null) and of
# libstdc++'s construct_at as inlined into this room at -O3 and under the
# sanitizers; and under -fsanitize=thread, -Wtsan flags Asio's
# atomic_thread_fence (TSan does not model fences). Library code, not
# ours: both warnings are off for this room.
target_compile_options(vfix_view PRIVATE -Wno-null-dereference
  $<$<CXX_COMPILER_ID:GNU>:-Wno-tsan>)
