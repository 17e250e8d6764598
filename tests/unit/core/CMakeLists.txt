# tests: unit/core, the parts of core no other room's tests reach directly.
vfix_add_test(vfix_core_tests SOURCES regular_file_test.cpp LABELS unit)
