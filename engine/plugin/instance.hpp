// What fixture and device instances share: one plugin instance created from
// a registry entry, its library reference, and its parameter values.
// Main thread, except get().
#pragma once

#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace vfix::plugin {

// Where a plugin writes the reason for a refusal (create, configure,
// set_param ...): terminated by us whatever the plugin wrote.
class ErrorBuffer {
 public:
  char* data() { return buf_.data(); }
  std::size_t size() const { return buf_.size(); }
  std::string reason() {
    buf_.back() = '\0';
    return buf_[0] != '\0' ? std::string(buf_.data()) : std::string("the plugin gave no reason");
  }

 private:
  std::array<char, 512> buf_{};
};

class Instance {
 public:
  using SetParamFn = int32_t (*)(void* instance, uint32_t index, const vfix_param_value* value,
                                 char* error, size_t error_size);

  // Calls the plugin's create with `params` (which must be the entry's).
  // `host` must outlive the instance. nullopt and a reason naming the plugin
  // when the entry is not of `kind` or the plugin refuses.
  static std::optional<Instance> create(const PluginEntry& entry, vfix_kind kind,
                                        const ParamSet& params, const Host& host,
                                        std::string* error);

  Instance(Instance&& other) noexcept;
  Instance& operator=(Instance&& other) noexcept;
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  ~Instance();  // the plugin's destroy, then the library reference goes

  // [thread-safe] The plugin's instance pointer; null once moved from.
  void* get() const noexcept { return instance_; }
  const vfix_plugin_descriptor& descriptor() const { return *desc_; }
  std::string_view name() const { return desc_->name; }
  const ParamSet& params() const { return params_; }

  // Checks `assignment` ("stiffness=0.8 N/mm") against the schema, refuses a
  // parameter not flagged runtime, and passes the value to the plugin through
  // `fn`; the stored values change only when the plugin accepts.
  bool set_param(SetParamFn fn, std::string_view assignment, std::string* error);
  bool set_param(SetParamFn fn, std::string_view name, double value, std::string* error);

 private:
  Instance(std::shared_ptr<const Library> library, const vfix_plugin_descriptor* desc,
           const vfix_plugin_factory* factory, uint32_t index, void* instance, ParamSet params);
  void destroy() noexcept;
  bool commit(SetParamFn fn, std::string_view name, ParamSet candidate, std::string* error);

  std::shared_ptr<const Library> library_;  // declared first: released last
  const vfix_plugin_descriptor* desc_;
  const vfix_plugin_factory* factory_;
  uint32_t index_;
  void* instance_;
  ParamSet params_;
};

}  // namespace vfix::plugin
