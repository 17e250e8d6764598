// Refused: an ABI 1 entry ('vfix_plugin_entry') whose descriptor declares
// ABI version 0, a pre-release layout vfix 2 cannot adapt. The loader must
// say how to rebuild.
#include <vfix/abi.h>

#include <cstring>

namespace {
void* create(const vfix_host*, const vfix_param_value*, char*, size_t) {
  static int instance;
  return &instance;
}
void destroy(void*) {}
const void* get_interface(const char*) { return nullptr; }
}  // namespace

extern "C" VFIX_EXPORT const vfix_plugin_descriptor* vfix_plugin_entry(void) {
  static const vfix_plugin_descriptor d{0,        sizeof(vfix_plugin_descriptor),
                                        VFIX_KIND_FIXTURE,
                                        0,        "abi_zero",
                                        "0.1.0",  "A plugin from before ABI 1.",
                                        nullptr,  &create,
                                        &destroy, &get_interface};
  return &d;
}
