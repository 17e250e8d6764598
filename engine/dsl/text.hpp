// Message assembly for the DSL: plugin::cat appends its parts in turn.
// Chains of operator+ with temporary strings insert at the front, which
// trips g++ 12's -Wrestrict false positive (and copies at every step).
#pragma once

#include "plugin/text.hpp"

namespace vfix::dsl {
using plugin::cat;
}
