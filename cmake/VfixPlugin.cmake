# vfix_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>] [OUTPUT_DIRECTORY <dir>])
#
# Builds a vfix plugin: a MODULE library named <name>.so that exports only
# `vfix_plugin_entry`. Used by the bundled plugins and, through
# find_package(vfix), by out-of-tree plugin projects.
function(vfix_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  if(TARGET vfix::sdk)
    target_link_libraries(${name} PRIVATE vfix::sdk)
  else()
    target_link_libraries(${name} PRIVATE vfix_sdk)
  endif()
  if(ARG_LIBRARIES)
    target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES})
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  elseif(DEFINED VFIX_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VFIX_PLUGIN_OUTPUT_DIR})
  endif()
  # A plugin must resolve everything at load time, so a missing symbol is
  # found by the linker and not by the haptic thread.
  # (Sanitizer runtimes live in the host executable, so not under them.)
  if(NOT VFIX_SANITIZE)
    target_link_options(${name} PRIVATE -Wl,--no-undefined)
  endif()
endfunction()
