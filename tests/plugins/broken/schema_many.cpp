// Refused with every problem at once, joined with "; ".
#include "handmade.hpp"

namespace {
const vfix_param_desc kParams[] = {
    handmade::real("stiffness", "N/mm", 1, 0, 10),
    handmade::real("stiffness", "N/m", 1, 5, 0),
};
}

HANDMADE_ENTRY([] {
  handmade::Plugin d = handmade::fixture("Bad-Name", kParams, 2);
  d.desc.version = "1.0";
  return d;
}())
