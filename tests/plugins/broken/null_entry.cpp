// Refused: the entry point returns NULL.
#include <vfix/abi.h>

extern "C" VFIX_EXPORT const vfix_entry* vfix_get_entry(void) { return nullptr; }
