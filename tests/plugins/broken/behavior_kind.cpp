// Refused: a descriptor of kind behavior whose get_interface offers only the
// fixture table, so "vfix.behavior/1" is missing.
#include "handmade.hpp"

HANDMADE_ENTRY([] {
  handmade::Plugin d = handmade::fixture("early_behavior");
  d.desc.kind = VFIX_KIND_BEHAVIOR;
  return d;
}())
