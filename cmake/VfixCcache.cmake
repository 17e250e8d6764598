# Compiler cache. A clean clone in another folder (CI clones afresh) still
# hits the cache: ccache rewrites absolute paths under base_dir on the
# command line and in the preprocessor's line markers, and
# -ffile-prefix-map makes __FILE__ and debug info relative to the source
# root, so an object does not depend on where the tree was checked out.
# What still misses: a translation unit whose flags carry a path of this
# checkout (a -D with an absolute path), which is why tests find their
# files at run time (tests/support/test_paths.hpp) rather than from -D.
option(VFIX_CCACHE "Compile through ccache when it is installed" ON)
add_compile_options("-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=")
if(VFIX_CCACHE)
  find_program(VFIX_CCACHE_PROGRAM ccache)
  if(VFIX_CCACHE_PROGRAM)
    set(_launcher ${CMAKE_COMMAND} -E env
        CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=true
        CCACHE_SLOPPINESS=pch_defines,time_macros
        ${VFIX_CCACHE_PROGRAM})
    set(CMAKE_C_COMPILER_LAUNCHER ${_launcher})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${_launcher})
    message(STATUS "vfix: compiling through ${VFIX_CCACHE_PROGRAM}")
  endif()
endif()
