# tests: unit/guard. Label "concurrency": a guardian thread and the client
# share the block, so TSan runs these too.
vfix_add_test(vfix_guard_tests SOURCES guardian_watch_test.cpp LABELS concurrency)
