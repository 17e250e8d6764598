// Refused: a default outside its own range.
#include "handmade.hpp"

namespace {
const vfix_param_desc kParams[] = {handmade::real("stiffness", "N/m", 9000, 0, 5000)};
}

HANDMADE_ENTRY(handmade::fixture("schema_range", kParams, 1))
