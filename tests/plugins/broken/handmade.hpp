// A minimal, valid fixture descriptor written by hand (no SDK), so that each
// deliberately broken plugin differs from a good one in exactly one way.
#pragma once

#include <vfix/abi.h>

#include <cstring>

namespace handmade {

inline void* create(const vfix_host*, const vfix_param_value*, char*, size_t) {
  static int instance;
  return &instance;
}
inline void destroy(void*) {}
inline uint32_t evaluate(void*, const vfix_fixture_input*, vfix_vf_element*, uint32_t) {
  return 0;
}
inline int32_t set_param(void*, uint32_t, const vfix_param_value*, char*, size_t) { return 0; }
inline void get_info(void*, vfix_fixture_info* out) {
  *out = vfix_fixture_info{};
  out->struct_size = sizeof(vfix_fixture_info);
}
inline const void* get_interface(const char* id) {
  static const vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &evaluate, &set_param, &get_info};
  return std::strcmp(id, VFIX_FIXTURE_INTERFACE) == 0 ? &api : nullptr;
}

inline vfix_plugin_descriptor fixture(const char* name, const vfix_param_desc* params = nullptr,
                                      uint32_t param_count = 0) {
  return vfix_plugin_descriptor{VFIX_ABI_VERSION,
                                sizeof(vfix_plugin_descriptor),
                                VFIX_KIND_FIXTURE,
                                param_count,
                                name,
                                "1.0.0",
                                "A deliberately broken plugin for the loader tests.",
                                params,
                                &create,
                                &destroy,
                                &get_interface};
}

inline vfix_param_desc real(const char* name, const char* unit, double def, double min,
                            double max) {
  return vfix_param_desc{name, VFIX_PARAM_REAL, 0, unit, def, {0, 0, 0}, min, max, "", "A value."};
}

}  // namespace handmade

// Each broken plugin defines its descriptor with this.
#define HANDMADE_ENTRY(...)                                                     \
  extern "C" VFIX_EXPORT const vfix_plugin_descriptor* vfix_plugin_entry(void) { \
    static const vfix_plugin_descriptor handmade_descriptor = __VA_ARGS__;       \
    return &handmade_descriptor;                                                \
  }
