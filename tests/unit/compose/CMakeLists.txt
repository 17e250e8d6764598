# tests: unit/compose (fixture composition: sum, gate, priority, scale)
vfix_add_test(vfix_composition_tests SOURCES composition_test.cpp priority_probe_test.cpp
  LIBRARIES "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>" LABELS unit)
set_target_properties(vfix_composition_tests PROPERTIES ENABLE_EXPORTS ON)
# The live readers of the priority counters and the rt tally (the live
# view's warnings) against a thread that evaluates: TSan's business.
vfix_add_test(vfix_composition_live_tests SOURCES composition_live_test.cpp LABELS concurrency)
