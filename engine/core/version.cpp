#include "core/version.hpp"

#ifndef VFIX_VERSION_STRING
#define VFIX_VERSION_STRING "0.0.0"
#endif

namespace vfix {
const char* version() noexcept { return VFIX_VERSION_STRING; }
}  // namespace vfix
