# vfix_rtguard: a static library linked (WHOLE_ARCHIVE) into executables
# (vfix, tests) that interposes malloc/operator new, pthread locks and
# __cxa_throw to count what a thread does while it is armed. See rtguard.h
# and core/rt_guard.hpp.
file(GLOB _rtguard_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(_rtguard_sources)
  add_library(vfix_rtguard STATIC ${_rtguard_sources})
  target_include_directories(vfix_rtguard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(vfix_rtguard PRIVATE ${CMAKE_DL_LIBS})
  # Our malloc must not be "optimised" into a call to itself.
  target_compile_options(vfix_rtguard PRIVATE -fno-builtin)
  # ASan, TSan (and MSan, LSan) own malloc: count through their hooks instead.
  set(_owns_malloc address thread memory leak hwaddress)
  set(_hooks OFF)
  foreach(s IN LISTS VFIX_SANITIZE)
    if(s IN_LIST _owns_malloc)
      set(_hooks ON)
    endif()
  endforeach()
  if(_hooks)
    target_compile_definitions(vfix_rtguard PRIVATE VFIX_RTGUARD_HOOKS=1)
  endif()
  # The executable exports the interposed and API symbols (a plugin loaded
  # later must bind to our malloc, libvfix to vfix_rtguard_*).
  target_link_options(vfix_rtguard INTERFACE
    "LINKER:--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/exports.list")
endif()
