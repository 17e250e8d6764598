// A minimal, valid fixture library written by hand against <vfix/abi.h>
// (no SDK): an entry, a one-plugin factory and a fixture table, so that
// each deliberately broken plugin differs from a good one in exactly one
// way.
#pragma once

#include <vfix/abi.h>

#include <cstring>

namespace handmade {

inline void* create(const vfix_host*, const vfix_param_value*, char*, size_t) {
  static int instance;
  return &instance;
}
inline uint32_t evaluate(void*, const vfix_fixture_input*, vfix_vf_element*, uint32_t) {
  return 0;
}
inline int32_t set_param(void*, uint32_t, const vfix_param_value*, char*, size_t) { return 0; }
inline void get_info(void*, vfix_fixture_info* out) {
  *out = vfix_fixture_info{};
  out->struct_size = sizeof(vfix_fixture_info);
}
inline const void* fixture_interface(const char* id) {
  static const vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &evaluate, &set_param, &get_info};
  return std::strcmp(id, VFIX_FIXTURE_INTERFACE) == 0 ? &api : nullptr;
}

// One plugin and what its library says around it.
struct Plugin {
  vfix_plugin_descriptor desc;
  vfix_version abi = VFIX_VERSION_INIT;
  void* (*create)(const vfix_host*, const vfix_param_value*, char*, size_t) = &handmade::create;
  const void* (*get_interface)(const char* id) = &fixture_interface;
};

inline vfix_plugin_descriptor descriptor(const char* name, const vfix_param_desc* params = nullptr,
                                         uint32_t param_count = 0) {
  return vfix_plugin_descriptor{sizeof(vfix_plugin_descriptor),
                                VFIX_KIND_FIXTURE,
                                param_count,
                                0,
                                name,
                                "1.0.0",
                                "A deliberately broken plugin for the loader tests.",
                                params};
}

inline Plugin fixture(const char* name, const vfix_param_desc* params = nullptr,
                      uint32_t param_count = 0) {
  Plugin p;
  p.desc = descriptor(name, params, param_count);
  return p;
}

inline vfix_param_desc real(const char* name, const char* unit, double def, double min,
                            double max) {
  return vfix_param_desc{name, VFIX_PARAM_REAL, 0, unit, def, {0, 0, 0}, min, max, "", "A value."};
}

// The library around one Plugin, which `the_plugin` returns.
template <const Plugin& (*ThePlugin)()>
struct Library {
  static uint32_t count(const vfix_plugin_factory*) { return 1; }
  static const vfix_plugin_descriptor* descriptor(const vfix_plugin_factory*, uint32_t i) {
    return i == 0 ? &ThePlugin().desc : nullptr;
  }
  static void* create(const vfix_plugin_factory*, uint32_t, const vfix_host* h,
                      const vfix_param_value* v, char* e, size_t n) {
    return ThePlugin().create(h, v, e, n);
  }
  static void destroy(const vfix_plugin_factory*, uint32_t, void*) {}
  static const void* get_interface(const vfix_plugin_factory*, uint32_t, const char* id) {
    return ThePlugin().get_interface(id);
  }
  static bool init(const char*) { return true; }
  static void deinit() {}
  static const void* get_factory(const char* id) {
    static const vfix_plugin_factory f{sizeof(vfix_plugin_factory), 0, &count, &descriptor,
                                       &create, &destroy, &get_interface};
    return std::strcmp(id, VFIX_PLUGIN_FACTORY_ID) == 0 ? &f : nullptr;
  }
  static const vfix_entry* entry() {
    static const vfix_entry e{ThePlugin().abi, &init, &deinit, &get_factory};
    return &e;
  }
};

}  // namespace handmade

// Each broken plugin defines its one plugin with this.
#define HANDMADE_ENTRY(...)                                              \
  namespace {                                                            \
  const handmade::Plugin& handmade_plugin() {                            \
    static const handmade::Plugin p = __VA_ARGS__;                       \
    return p;                                                            \
  }                                                                      \
  }                                                                      \
  extern "C" VFIX_EXPORT const vfix_entry* vfix_get_entry(void) {        \
    return handmade::Library<&handmade_plugin>::entry();                 \
  }
