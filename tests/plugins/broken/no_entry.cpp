// Refused: "no entry point 'vfix_plugin_entry'" (the entry is misspelt).
#include "handmade.hpp"

extern "C" VFIX_EXPORT const vfix_plugin_descriptor* vfix_plugin_entry_point(void) {
  static const vfix_plugin_descriptor d = handmade::fixture("no_entry");
  return &d;
}
