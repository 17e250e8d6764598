# The live view's page (docs/view-page.md): its own files and the library
# files it imports, copied into <build>/share/vfix/web/ where `vfix run
# --view` serves them from, and installed to <prefix>/share/vfix/web/. The
# libraries come from node_modules/ beside this file, which `npm ci` makes
# from the committed package-lock.json (./build.sh does it); nothing is
# bundled or vendored in git.
set(VFIX_WEB_PAGE index.html app.js scene3d.js plots.js view.css)
set(VFIX_WEB_VENDOR
  three/build/three.module.js three/build/three.core.js
  three/examples/jsm/controls/OrbitControls.js
  uplot/dist/uPlot.esm.js uplot/dist/uPlot.min.css
  three/LICENSE uplot/LICENSE)
set(VFIX_WEB_OUT ${PROJECT_BINARY_DIR}/share/vfix/web)
set(_node_modules ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
set(_npm_hint "run 'npm ci --prefix ${CMAKE_CURRENT_SOURCE_DIR}' (or ./build.sh deps)")
if(NOT EXISTS ${_node_modules}/three/build/three.module.js OR NOT EXISTS ${_node_modules}/uplot/dist/uPlot.esm.js)
  message(WARNING "vfix: the view page's libraries are missing (${_node_modules}): ${_npm_hint}; "
                  "until then the vfix_web target fails and `vfix run --view` has no page to serve")
endif()

# Checked and copied at build time, not configure time, so that `npm ci`
# after configuring needs no re-configure; copy_if_different keeps the step
# cheap (~20 ms) on repeated builds.
add_custom_target(vfix_web ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${VFIX_WEB_OUT}
          "-DPAGE=${VFIX_WEB_PAGE}" "-DVENDOR=${VFIX_WEB_VENDOR}" "-DHINT=${_npm_hint}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/copy_web.cmake
  COMMENT "view page -> share/vfix/web"
  VERBATIM)

install(FILES ${VFIX_WEB_PAGE} DESTINATION ${CMAKE_INSTALL_DATADIR}/vfix/web)
install(DIRECTORY ${VFIX_WEB_OUT}/vendor DESTINATION ${CMAKE_INSTALL_DATADIR}/vfix/web)
