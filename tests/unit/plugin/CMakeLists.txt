# tests: unit/plugin (and core/units, which the plugin schemas are built on)
vfix_add_test(test_units SOURCES test_units.cpp LABELS plugin)
