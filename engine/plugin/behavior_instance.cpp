#include "plugin/behavior_instance.hpp"

namespace vfix::plugin {

std::optional<BehaviorInstance> BehaviorInstance::create(const PluginEntry& entry,
                                                         const ParamSet& params,
                                                         const Host& host, std::string* error) {
  std::optional<Instance> base = Instance::create(entry, VFIX_KIND_BEHAVIOR, params, host, error);
  if (!base) return std::nullopt;
  return BehaviorInstance(std::move(*base), static_cast<const vfix_behavior_api*>(entry.api));
}

vfix_behavior_info BehaviorInstance::info() const {
  vfix_behavior_info out{};
  out.struct_size = sizeof out;
  api_->get_info(base_.get(), &out);
  return out;
}

}  // namespace vfix::plugin
