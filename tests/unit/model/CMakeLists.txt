# tests: unit/model (the scene's models as fixtures query them)
vfix_add_test(vfix_model_tests SOURCES model_test.cpp LABELS unit)
