# tests: unit/regbench, the registration benchmark (engine/regbench): the
# families, the scans and the truth metrics; the summary, goals and figures
# on made-up results; the runner's parallel cases (also under TSan).
vfix_add_test(vfix_regbench_tests SOURCES cases_test.cpp report_test.cpp LIBRARIES vfix_regbench vfix_sim LABELS unit SHARDS 2)
vfix_add_test(vfix_regbench_runner_tests SOURCES runner_test.cpp LIBRARIES vfix_regbench vfix_sim
              LABELS unit concurrency)
