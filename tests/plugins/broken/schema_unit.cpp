// Refused: a unit that is not one.
#include "handmade.hpp"

namespace {
const vfix_param_desc kParams[] = {handmade::real("x", "furlong", 1, 0, 10)};
}

HANDMADE_ENTRY(handmade::fixture("schema_unit", kParams, 1))
