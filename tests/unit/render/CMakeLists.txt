# tests: unit/render
vfix_add_test(vfix_render_tests SOURCES algorithm1_test.cpp LABELS unit)
