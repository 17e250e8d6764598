#include "plugin/host.hpp"

#include <cstring>
#include <exception>
#include <string>

#include "guard/guard_client.hpp"
#include "model/model_api.hpp"
#include "model/model_library.hpp"

namespace vfix::plugin {

Host::Host(std::size_t log_capacity)
    : host_{sizeof(vfix_host), VFIX_ABI_VERSION, this,        &Host::log_thunk,
            &Host::now_thunk,  &Host::find_model_thunk, model::model_api(), nullptr},
      log_(log_capacity),
      epoch_(std::chrono::steady_clock::now()) {}

double Host::now() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

// These run on plugin threads, the haptic one included: no allocation, no
// locks; a null host or text from a careless plugin is tolerated.
void Host::log_thunk(const vfix_host* host, int32_t level, const char* text) {
  if (host == nullptr || host->host_data == nullptr) return;
  if (level < VFIX_LOG_DEBUG) level = VFIX_LOG_DEBUG;
  if (level > VFIX_LOG_ERROR) level = VFIX_LOG_ERROR;
  static_cast<Host*>(host->host_data)->log_.push(level, text);
}

double Host::now_thunk(const vfix_host* host) {
  if (host == nullptr || host->host_data == nullptr) return 0.0;
  return static_cast<const Host*>(host->host_data)->now();
}

const vfix_model* Host::find_model_thunk(const vfix_host* host, const char* name) {
  if (host == nullptr || host->host_data == nullptr || name == nullptr) return nullptr;
  const model::ModelLibrary* lib = static_cast<const Host*>(host->host_data)->models_;
  return lib != nullptr ? lib->find(name) : nullptr;
}

const vfix_guard_api Host::kGuardApi = {sizeof(vfix_guard_api), 0, &Host::guard_open_thunk,
                                         &Host::guard_arm_thunk, &Host::guard_disarm_thunk,
                                         &Host::guard_close_thunk};

void Host::set_guard(guard::GuardClient* guard) noexcept {
  guard_ = guard;
  host_.guard = guard != nullptr && guard->offered() ? &kGuardApi : nullptr;
}

namespace {

guard::GuardClient* client_of(const vfix_host* host) noexcept {
  if (host == nullptr || host->host_data == nullptr) return nullptr;
  return static_cast<const Host*>(host->host_data)->guard();
}

void copy_error(const std::string& why, char* error, size_t size) noexcept {
  if (error == nullptr || size == 0) return;
  const size_t n = why.size() < size - 1 ? why.size() : size - 1;
  std::memcpy(error, why.data(), n);
  error[n] = '\0';
}

}  // namespace

int32_t Host::guard_open_thunk(const vfix_host* host, int32_t fd, const char* name,
                               double timeout_s, char* error, size_t error_size) {
  guard::GuardClient* g = client_of(host);
  std::string why = "the host runs no guardian";
  int slot = -1;
  if (g != nullptr) {
    try {
      slot = g->open_slot(fd, name, timeout_s, why);
    } catch (const std::exception& e) {  // a C caller: nothing may escape
      why = e.what();
    }
  }
  if (slot < 0) copy_error(why, error, error_size);
  return slot;
}

int32_t Host::guard_arm_thunk(const vfix_host* host, int32_t slot, uint32_t ipv4, uint16_t port,
                              const void* data, size_t length) {
  guard::GuardClient* g = client_of(host);
  if (g == nullptr || length == 0 || length > guard::kMaxDatagram || data == nullptr || port == 0)
    return -2;
  return g->arm(slot, ipv4, port, data, length) ? 0 : -1;
}

void Host::guard_disarm_thunk(const vfix_host* host, int32_t slot) {
  if (guard::GuardClient* g = client_of(host)) g->disarm(slot);
}

void Host::guard_close_thunk(const vfix_host* host, int32_t slot) {
  if (guard::GuardClient* g = client_of(host)) {
    try {
      g->close_slot(slot);
    } catch (const std::exception&) {  // a C caller: nothing may escape
    }
  }
}

}  // namespace vfix::plugin
