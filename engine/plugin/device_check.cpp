#include "plugin/device_check.hpp"

#include "plugin/registry.hpp"
#include "plugin/text.hpp"

#include <array>
#include <cstddef>
#include <cstring>

namespace vfix::plugin {

namespace {
// A table this short has no check_scene: struct_size must reach past it.
constexpr std::size_t kMinSize =
    offsetof(vfix_device_check_api, check_scene) + sizeof(vfix_device_check_api::check_scene);
}  // namespace

const void* query_device_check(const vfix_plugin_factory& factory, uint32_t index, uint32_t kind,
                               uint32_t abi_major) {
  if (kind != VFIX_KIND_DEVICE || abi_major < 2 || factory.get_interface == nullptr) return nullptr;
  return factory.get_interface(&factory, index, VFIX_DEVICE_CHECK_INTERFACE);
}

std::optional<std::string> device_check_problem(const void* table) {
  if (table == nullptr) return std::nullopt;
  const auto* t = static_cast<const vfix_device_check_api*>(table);
  if (t->struct_size < kMinSize)
    return cat(VFIX_DEVICE_CHECK_INTERFACE, ": struct_size ", std::to_string(t->struct_size),
               " is smaller than the ", std::to_string(kMinSize), " bytes that hold check_scene");
  if (t->check_scene == nullptr) return cat(VFIX_DEVICE_CHECK_INTERFACE, ": check_scene is null");
  return std::nullopt;
}

const vfix_device_check_api* device_check_of(const PluginEntry& entry) {
  const void* t = query_device_check(*entry.factory, entry.index, entry.kind, entry.abi.major);
  // The loader refused a library whose table is unusable; a table that
  // changed since (it must be static) is not trusted either.
  if (t == nullptr || device_check_problem(t)) return nullptr;
  return static_cast<const vfix_device_check_api*>(t);
}

std::optional<std::string> check_device_scene(const PluginEntry& entry,
                                              const vfix_param_value* values,
                                              uint32_t buttons_used) {
  const vfix_device_check_api* api = device_check_of(entry);
  if (api == nullptr) return std::nullopt;
  // Room for a sentence or three; a longer reason is cut, not overrun.
  std::array<char, 1024> error{};
  const int32_t r = api->check_scene(values, entry.desc->param_count, buttons_used, error.data(),
                                     error.size());
  if (r == 0) return std::nullopt;
  error.back() = '\0';  // whatever the plugin did with the last byte
  std::string why(error.data(), strnlen(error.data(), error.size()));
  if (why.empty()) why = "it gave no reason";
  return why;
}

}  // namespace vfix::plugin
