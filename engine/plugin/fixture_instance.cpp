#include "plugin/fixture_instance.hpp"

namespace vfix::plugin {

std::optional<FixtureInstance> FixtureInstance::create(const PluginEntry& entry,
                                                       const ParamSet& params, const Host& host,
                                                       std::string* error) {
  std::optional<Instance> base = Instance::create(entry, VFIX_KIND_FIXTURE, params, host, error);
  if (!base) return std::nullopt;
  return FixtureInstance(std::move(*base), static_cast<const vfix_fixture_api*>(entry.api));
}

vfix_fixture_info FixtureInstance::info() const {
  // Zeroed first: an older plugin may fill only the fields it knows.
  vfix_fixture_info out{};
  out.struct_size = sizeof out;
  api_->get_info(base_.get(), &out);
  return out;
}

}  // namespace vfix::plugin
