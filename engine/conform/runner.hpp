// Running one check in a child process: a plugin that crashes, aborts or
// hangs becomes a FAIL ("crashed: signal 11 (SIGSEGV)", "timed out after
// 30 s") and the suite goes on. [main-thread] of a single-threaded parent:
// the child is forked (it inherits the reference models already built) and
// sends its CheckResult back through a pipe.
#pragma once

#include <functional>

#include "conform/result.hpp"

namespace vfix::conform {

// Runs `fn` in a forked child with stdout sent to stderr (so a plugin's
// prints cannot corrupt a --json report), waiting at most `timeout_s`.
// `seconds` of the result is the wall time, fork to reap.
CheckResult run_in_child(const std::function<CheckResult()>& fn, double timeout_s);

}  // namespace vfix::conform
