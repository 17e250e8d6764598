# tests: unit/control (the slave's mid-level controller, Fig. 3 of the paper)
vfix_add_test(vfix_control_tests SOURCES projection_test.cpp slave_controller_test.cpp
  LIBRARIES vfix_control "$<LINK_LIBRARY:WHOLE_ARCHIVE,vfix_rtguard>" LABELS unit)
set_target_properties(vfix_control_tests PROPERTIES ENABLE_EXPORTS ON)
