// Refused: "no entry point 'vfix_get_entry' (nor ABI 1's 'vfix_plugin_entry')" (misspelt).
#include "handmade.hpp"

extern "C" VFIX_EXPORT const vfix_entry* vfix_get_entry_point(void) {
  return nullptr;
}
