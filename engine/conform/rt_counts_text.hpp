// "2 allocations, 1 lock": what the realtime checks say a call did.
#pragma once

#include <string>

#include "core/rt_guard.hpp"

namespace vfix::conform {

std::string describe(const rt::Counts& c);

}  // namespace vfix::conform
