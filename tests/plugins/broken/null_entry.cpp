// Refused: the entry point returns NULL.
#include <vfix/abi.h>

extern "C" VFIX_EXPORT const vfix_plugin_descriptor* vfix_plugin_entry(void) { return nullptr; }
