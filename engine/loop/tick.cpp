#include "loop/tick.hpp"

namespace vfix {

// Out of line: one home for the vtable.
TickHandler::~TickHandler() = default;

}  // namespace vfix
