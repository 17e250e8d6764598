if(VFIX_SANITIZE)
  set(_vfix_san "")
  foreach(s IN LISTS VFIX_SANITIZE)
    list(APPEND _vfix_san "-fsanitize=${s}")
  endforeach()
  list(JOIN _vfix_san " " _vfix_san_flags)
  add_compile_options(${_vfix_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(${_vfix_san})
  # Executables not position-independent under ASan+UBSan: a PIE's start
  # applies a relative relocation for every pointer in its data, and the
  # sanitizers' per-global and per-check data made that 650 000 of them in
  # `vfix` alone; the suite starts `vfix` and its test executables some
  # thousands of times (vfix --help: 0.29 -> 0.24 s of CPU, the special-
  # files test 35 -> 29 s). Not under TSan, whose memory layout wants a PIE.
  if(NOT "thread" IN_LIST VFIX_SANITIZE)
    add_link_options("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>")
  endif()
  message(STATUS "vfix: sanitizers ${_vfix_san_flags}")
endif()
