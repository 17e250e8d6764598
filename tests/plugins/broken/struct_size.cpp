// Refused: declares a descriptor smaller than ABI 1's.
#include "handmade.hpp"

HANDMADE_ENTRY([] {
  vfix_plugin_descriptor d = handmade::fixture("small_struct");
  d.struct_size = 16;
  return d;
}())
