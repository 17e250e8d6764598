#include "plugin/host.hpp"

#include "model/model_api.hpp"
#include "model/model_library.hpp"

namespace vfix::plugin {

Host::Host(std::size_t log_capacity)
    : host_{sizeof(vfix_host), VFIX_ABI_VERSION, this,        &Host::log_thunk,
            &Host::now_thunk,  &Host::find_model_thunk, model::model_api()},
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

}  // namespace vfix::plugin
