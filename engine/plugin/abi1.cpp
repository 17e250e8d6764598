#include "plugin/abi1.hpp"

#include "plugin/text.hpp"

namespace vfix::plugin::abi1 {

namespace {
constexpr const char* kRebuild =
    "rebuild the plugin against this vfix's <vfix/sdk.hpp> (an SDK plugin needs no source "
    "change; a hand-written one, see docs/plugin-guide.md, \"Plugins built for ABI 1\")";
}  // namespace

std::optional<std::string> check(const Descriptor& d) {
  if (d.abi_version != 1)
    return cat("built against ABI version ", std::to_string(d.abi_version),
               " (its entry is ABI 1's '", VFIX_ENTRY_SYMBOL_ABI1, "'); this vfix speaks ABI ",
               std::to_string(VFIX_ABI_VERSION_MAJOR), ".", std::to_string(VFIX_ABI_VERSION_MINOR),
               " and adapts ABI 1.x: ", kRebuild);
  if (d.struct_size < sizeof(Descriptor))
    return cat("ABI 1 descriptor struct_size ", std::to_string(d.struct_size),
               " is smaller than ABI 1's ", std::to_string(sizeof(Descriptor)), ": ", kRebuild);
  return std::nullopt;
}

Adapter::Adapter(const Descriptor* old)
    : factory_{sizeof(vfix_plugin_factory), 0, &count, &descriptor, &create, &destroy,
               &get_interface},
      old_(old),
      desc_{sizeof(vfix_plugin_descriptor), old->kind,    old->param_count, 0,
            old->name,                      old->version, old->description, old->params} {}

const Adapter& Adapter::self(const vfix_plugin_factory* f) noexcept {
  static_assert(offsetof(Adapter, factory_) == 0);
  return *reinterpret_cast<const Adapter*>(f);
}

uint32_t Adapter::count(const vfix_plugin_factory*) { return 1; }

const vfix_plugin_descriptor* Adapter::descriptor(const vfix_plugin_factory* f, uint32_t index) {
  return index == 0 ? &self(f).desc_ : nullptr;
}

void* Adapter::create(const vfix_plugin_factory* f, uint32_t index, const vfix_host* host,
                      const vfix_param_value* values, char* error, size_t error_size) {
  if (index != 0 || self(f).old_->create == nullptr) return nullptr;
  return self(f).old_->create(host, values, error, error_size);
}

void Adapter::destroy(const vfix_plugin_factory* f, uint32_t index, void* instance) {
  if (index == 0 && self(f).old_->destroy != nullptr) self(f).old_->destroy(instance);
}

const void* Adapter::get_interface(const vfix_plugin_factory* f, uint32_t index, const char* id) {
  if (index != 0 || self(f).old_->get_interface == nullptr) return nullptr;
  return self(f).old_->get_interface(id);
}

}  // namespace vfix::plugin::abi1
