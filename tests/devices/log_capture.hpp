// A host for device plugins under test that keeps their log lines, so
// that a test can look for a warning. Its log takes a mutex: not for the
// rtguard (no-allocation) tests.
#pragma once

#include <vfix/abi.h>

#include <mutex>
#include <string>
#include <vector>

namespace vfix::devtest {

class LogCapture {
 public:
  LogCapture() {
    host_.struct_size = sizeof host_;
    host_.abi_version = VFIX_ABI_VERSION_MAJOR;
    host_.host_data = this;
    host_.log = [](const vfix_host* h, int32_t, const char* text) {
      auto* self = static_cast<LogCapture*>(h->host_data);
      std::lock_guard<std::mutex> lock(self->m_);
      self->lines_.emplace_back(text);
    };
  }
  const vfix_host* host() const { return &host_; }
  // The lines that contain `needle`.
  std::vector<std::string> find(const std::string& needle) const {
    std::lock_guard<std::mutex> lock(m_);
    std::vector<std::string> out;
    for (const std::string& l : lines_)
      if (l.find(needle) != std::string::npos) out.push_back(l);
    return out;
  }
  std::string all() const {
    std::lock_guard<std::mutex> lock(m_);
    std::string out;
    for (const std::string& l : lines_) out += l + "\n";
    return out;
  }

 private:
  vfix_host host_{};
  mutable std::mutex m_;
  std::vector<std::string> lines_;
};

}  // namespace vfix::devtest
