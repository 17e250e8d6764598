// Refused: a behavior, which this vfix cannot host yet ("vfix.behavior/1" is
// not defined by ABI 1).
#include "handmade.hpp"

HANDMADE_ENTRY([] {
  vfix_plugin_descriptor d = handmade::fixture("early_behavior");
  d.kind = VFIX_KIND_BEHAVIOR;
  return d;
}())
