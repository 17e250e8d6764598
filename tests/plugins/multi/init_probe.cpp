// An ABI 2 library written by hand that counts its init and deinit calls
// (readable through vfixtest_init_calls and vfixtest_deinit_calls), and
// refuses init when its file name contains "refuse".
#include <vfix/abi.h>

#include <cstring>

namespace {

int g_init = 0, g_deinit = 0;
char g_path[512];

void* create(const vfix_host*, const vfix_param_value*, char*, size_t) {
  static int instance;
  return &instance;
}
uint32_t evaluate(void*, const vfix_fixture_input*, vfix_vf_element*, uint32_t) { return 0; }
int32_t set_param(void*, uint32_t, const vfix_param_value*, char*, size_t) { return 0; }
void get_info(void*, vfix_fixture_info* out) {
  *out = vfix_fixture_info{};
  out->struct_size = sizeof(vfix_fixture_info);
}

const vfix_plugin_descriptor kDesc{sizeof(vfix_plugin_descriptor), VFIX_KIND_FIXTURE, 0, 0,
                                   "init_probe", "1.0.0", "Counts init and deinit.", nullptr};

uint32_t count(const vfix_plugin_factory*) { return 1; }
const vfix_plugin_descriptor* descriptor(const vfix_plugin_factory*, uint32_t i) {
  return i == 0 ? &kDesc : nullptr;
}
void* create_plugin(const vfix_plugin_factory*, uint32_t, const vfix_host* h,
                    const vfix_param_value* v, char* e, size_t n) {
  return create(h, v, e, n);
}
void destroy_plugin(const vfix_plugin_factory*, uint32_t, void*) {}
const void* get_interface(const vfix_plugin_factory*, uint32_t i, const char* id) {
  static const vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &evaluate, &set_param, &get_info};
  return i == 0 && std::strcmp(id, VFIX_FIXTURE_INTERFACE) == 0 ? &api : nullptr;
}
const vfix_plugin_factory kFactory{sizeof(vfix_plugin_factory), 0, &count, &descriptor,
                                   &create_plugin, &destroy_plugin, &get_interface};

bool init(const char* path) {
  ++g_init;
  std::strncpy(g_path, path, sizeof g_path - 1);
  return std::strstr(path, "refuse") == nullptr;
}
void deinit() { ++g_deinit; }
const void* get_factory(const char* id) {
  return std::strcmp(id, VFIX_PLUGIN_FACTORY_ID) == 0 ? &kFactory : nullptr;
}

}  // namespace

extern "C" VFIX_EXPORT int vfixtest_init_calls(void) { return g_init; }
extern "C" VFIX_EXPORT int vfixtest_deinit_calls(void) { return g_deinit; }
extern "C" VFIX_EXPORT const char* vfixtest_init_path(void) { return g_path; }

extern "C" VFIX_EXPORT const vfix_entry* vfix_get_entry(void) {
  static const vfix_entry e{VFIX_VERSION_INIT, &init, &deinit, &get_factory};
  return &e;
}
