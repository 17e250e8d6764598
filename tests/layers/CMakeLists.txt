# tests: the layer check (cmake/VfixLayerCheck.cmake, engine/layers.cmake).
# The build runs it on the tree already; these show that it passes there,
# that it fails on planted violations with the file, line, include and edge
# of each, and that docs/architecture.md's graph is the table's.
set(_checker ${PROJECT_SOURCE_DIR}/cmake/VfixLayerCheck.cmake)
add_test(NAME vfix_layer_check_tree
  COMMAND ${CMAKE_COMMAND} -DVFIX_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${_checker})
add_test(NAME vfix_layer_check_planted
  COMMAND ${CMAKE_COMMAND} -DVFIX_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/planted_test.cmake)
add_test(NAME vfix_layer_doc
  COMMAND ${CMAKE_COMMAND} -DVFIX_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DVFIX_LAYER_MODE=check-doc
          -P ${_checker})
set_tests_properties(vfix_layer_check_tree vfix_layer_check_planted vfix_layer_doc
  PROPERTIES LABELS unit TIMEOUT 60)
