// Refused: built against an ABI version this vfix does not speak.
#include "handmade.hpp"

HANDMADE_ENTRY([] {
  vfix_plugin_descriptor d = handmade::fixture("abi_seven");
  d.abi_version = 7;
  return d;
}())
