# cmake -P: copy the page (PAGE, relative to SRC) and the library files
# (VENDOR, relative to SRC/node_modules, flattened into OUT/vendor/; the
# licences keep their package's name) into OUT. A missing library file stops
# the build naming the command that installs it (HINT).
foreach(_f IN LISTS VENDOR)
  if(NOT EXISTS ${SRC}/node_modules/${_f})
    message(FATAL_ERROR "vfix: the view page needs node_modules/${_f}, which is missing: ${HINT}")
  endif()
endforeach()
file(MAKE_DIRECTORY ${OUT}/vendor)
foreach(_f IN LISTS PAGE)
  file(COPY_FILE ${SRC}/${_f} ${OUT}/${_f} ONLY_IF_DIFFERENT)
endforeach()
foreach(_f IN LISTS VENDOR)
  get_filename_component(_name ${_f} NAME)
  if(_name STREQUAL "LICENSE")
    string(REGEX REPLACE "/.*" "" _pkg ${_f})
    set(_name LICENSE-${_pkg})
  endif()
  file(COPY_FILE ${SRC}/node_modules/${_f} ${OUT}/vendor/${_name} ONLY_IF_DIFFERENT)
endforeach()
