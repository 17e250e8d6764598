# vfix_rtguard: a static library linked into executables (vfix, tests) that
# interposes malloc/free/operator new to count allocations made by a thread
# while it is armed. See rt_guard.hpp.
file(GLOB _rtguard_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(_rtguard_sources)
  add_library(vfix_rtguard STATIC ${_rtguard_sources})
  target_include_directories(vfix_rtguard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
endif()
