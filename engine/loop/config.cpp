#include "loop/config.hpp"

#include <sched.h>

#include <cmath>

#include "core/check.hpp"

namespace vfix {

// Every field is the user's (a script's rate, --seconds, --rt-cpu): the
// message names it, the range and the value.
void validate(const LoopConfig& c) {
  VFIX_THROW_UNLESS(std::isfinite(c.rate_hz) && c.rate_hz >= LoopConfig::kMinRateHz &&
                        c.rate_hz <= LoopConfig::kMaxRateHz,
                    "LoopConfig.rate_hz must be in [100, 20000] Hz, got ", c.rate_hz);
  VFIX_THROW_UNLESS(std::isfinite(c.seconds) && c.seconds >= 0,
                    "LoopConfig.seconds must be finite and >= 0 s (0 = no time limit), got ",
                    c.seconds);
  VFIX_THROW_UNLESS(std::isfinite(c.spin_s) && c.spin_s >= 0 && c.spin_s <= LoopConfig::kMaxSpinS,
                    "LoopConfig.spin_s must be in [0, 0.01] s, got ", c.spin_s);
  VFIX_THROW_UNLESS(c.rt.fifo_priority >= 1 && c.rt.fifo_priority <= 99,
                    "LoopConfig.rt.fifo_priority must be in [1, 99], got ", c.rt.fifo_priority);
  VFIX_THROW_UNLESS(c.rt.cpu >= -1 && c.rt.cpu < CPU_SETSIZE,
                    "LoopConfig.rt.cpu must be -1 (any) or a CPU index in [0, ", CPU_SETSIZE - 1,
                    "], got ", c.rt.cpu);
}

}  // namespace vfix
