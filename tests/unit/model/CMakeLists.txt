# tests: unit/model (the scene's models as fixtures query them)
vfix_add_test(vfix_model_tests SOURCES model_test.cpp LABELS unit)
vfix_add_test(vfix_model_concurrency_tests SOURCES model_concurrency_test.cpp LABELS concurrency)
