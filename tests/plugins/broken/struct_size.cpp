// Refused: declares a descriptor smaller than ABI 2's.
#include "handmade.hpp"

HANDMADE_ENTRY([] {
  handmade::Plugin d = handmade::fixture("small_struct");
  d.desc.struct_size = 16;
  return d;
}())
