# Section 4's pipeline on the simulated phantom, whose deformation is known:
# the digitised curve (T1), the registration to an exploration (T2), the
# live update of a model and its curve, and its refusal when the result is
# untrustworthy (the report line is cli's).
vfix_add_test(vfix_pipeline_tests SOURCES pipeline_test.cpp LIBRARIES vfix_sim vfix_cli SHARDS 2)
