// Refused: built against an ABI this vfix does not speak (a future 3.0).
#include "handmade.hpp"

HANDMADE_ENTRY([] {
  handmade::Plugin d = handmade::fixture("abi_three");
  d.abi = vfix_version{3, 0, 0};
  return d;
}())
