// <vfix/sdk/plugin_base.hpp>: what every plugin class derives from: its
// host and its parameters.
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/sdk/params.hpp>

#include <cstdint>

namespace vfix::sdk {

// What a constructor receives.
struct Context {
  const vfix_host* host;
  const vfix_param_desc* params;
  uint32_t param_count;
  const vfix_param_value* values;
};

// [thread-safe] Logging through the host (copied into a lock-free queue;
// dropped and counted when it is full, never blocks).
inline void log(const vfix_host* host, vfix_log_level level, const char* text) noexcept {
  if (host != nullptr && host->log != nullptr) host->log(host, level, text);
}

class PluginBase {
 public:
  explicit PluginBase(const Context& ctx)
      : host_(ctx.host), params_(ctx.params, ctx.param_count, ctx.values) {}
  virtual ~PluginBase() = default;
  PluginBase(const PluginBase&) = delete;
  PluginBase& operator=(const PluginBase&) = delete;

  Params& params() noexcept { return params_; }
  const Params& params() const noexcept { return params_; }
  const vfix_host* host() const noexcept { return host_; }

 private:
  const vfix_host* host_;
  Params params_;
};

}  // namespace vfix::sdk
