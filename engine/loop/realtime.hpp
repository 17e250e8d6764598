// Applying RealtimeOptions to the calling thread (the haptic thread).
#pragma once

#include <string>
#include <vector>

#include "loop/config.hpp"

namespace vfix {

struct RealtimeApplied {
  std::vector<std::string> notes;  // one line per option: applied or refused, and why
  bool memory_locked = false;      // undo with munlockall() at the end of the run
};

// [haptic-thread, before arming] Tries each requested option; never throws
// for a refusal. Allocates (the notes).
RealtimeApplied apply_realtime(const RealtimeOptions& options);

// [any] The process's locked memory (VmLck of /proc/self/status), KiB; -1
// if it cannot be read. Allocates.
long locked_kib();

}  // namespace vfix
