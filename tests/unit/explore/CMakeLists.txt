vfix_add_test(vfix_explore_tests SOURCES
  contact_estimator_test.cpp scan_plan_test.cpp contact_cloud_test.cpp
  exploration_log_test.cpp
  LABELS concurrency)
