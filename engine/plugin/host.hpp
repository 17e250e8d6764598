// The engine's side of vfix_host: what a plugin may call back into.
#pragma once

#include "plugin/log_queue.hpp"

#include <vfix/abi.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>

namespace vfix::model {
class ModelLibrary;
}
namespace vfix::guard {
class GuardClient;
}

namespace vfix::plugin {

// One per engine. Must outlive every instance created with it (a plugin may
// log from its destructor). Not movable: the C struct points back at it.
class Host {
 public:
  explicit Host(std::size_t log_capacity = 1024);
  Host(const Host&) = delete;
  Host& operator=(const Host&) = delete;

  // What create() receives.
  const vfix_host* c_host() const noexcept { return &host_; }

  // [main-thread] See LogQueue::drain.
  std::size_t drain(const std::function<void(int32_t level, std::string_view text)>& sink) {
    return log_.drain(sink);
  }
  LogQueue& log_queue() noexcept { return log_; }

  // [thread-safe] Seconds since the host was created, monotonic.
  double now() const noexcept;

  // [main-thread, before plugins are created] The models find_model
  // resolves (MODEL and CURVE parameters); null: none. The library must
  // outlive every instance created with this host.
  void set_models(const model::ModelLibrary* models) noexcept { models_ = models; }
  const model::ModelLibrary* models() const noexcept { return models_; }

  // [main-thread, before plugins are created] The guardian device plugins
  // get slots from (vfix_host.guard); null: none runs, and vfix_host.guard
  // is NULL. The client must outlive every instance created with this host.
  void set_guard(guard::GuardClient* guard) noexcept;
  guard::GuardClient* guard() const noexcept { return guard_; }

 private:
  static void log_thunk(const vfix_host* host, int32_t level, const char* text);
  static double now_thunk(const vfix_host* host);
  static const vfix_model* find_model_thunk(const vfix_host* host, const char* name);
  static int32_t guard_open_thunk(const vfix_host* host, int32_t fd, const char* name,
                                  double timeout_s, char* error, size_t error_size);
  static int32_t guard_arm_thunk(const vfix_host* host, int32_t slot, uint32_t ipv4,
                                 uint16_t port, const void* data, size_t length);
  static void guard_disarm_thunk(const vfix_host* host, int32_t slot);
  static void guard_close_thunk(const vfix_host* host, int32_t slot);
  static const vfix_guard_api kGuardApi;

  vfix_host host_;
  LogQueue log_;
  std::chrono::steady_clock::time_point epoch_;
  const model::ModelLibrary* models_ = nullptr;
  guard::GuardClient* guard_ = nullptr;
};

}  // namespace vfix::plugin
