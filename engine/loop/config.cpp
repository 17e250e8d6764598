#include "loop/config.hpp"

#include <sched.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace vfix {
namespace {

[[noreturn]] void reject(const char* field, const std::string& range, double got) {
  std::ostringstream msg;
  msg << "LoopConfig." << field << " must be " << range << ", got " << got;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void validate(const LoopConfig& c) {
  if (!(std::isfinite(c.rate_hz) && c.rate_hz >= LoopConfig::kMinRateHz &&
        c.rate_hz <= LoopConfig::kMaxRateHz))
    reject("rate_hz", "in [100, 20000] Hz", c.rate_hz);
  if (!(std::isfinite(c.seconds) && c.seconds >= 0))
    reject("seconds", "finite and >= 0 s (0 = no time limit)", c.seconds);
  if (!(std::isfinite(c.spin_s) && c.spin_s >= 0 && c.spin_s <= LoopConfig::kMaxSpinS))
    reject("spin_s", "in [0, 0.01] s", c.spin_s);
  if (c.rt.fifo_priority < 1 || c.rt.fifo_priority > 99)
    reject("rt.fifo_priority", "in [1, 99]", c.rt.fifo_priority);
  if (c.rt.cpu < -1 || c.rt.cpu >= CPU_SETSIZE)
    reject("rt.cpu", "-1 (any) or a CPU index in [0, " + std::to_string(CPU_SETSIZE - 1) + "]",
           c.rt.cpu);
}

}  // namespace vfix
