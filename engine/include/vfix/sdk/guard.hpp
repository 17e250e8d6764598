// <vfix/sdk/guard.hpp>: a device's slot with the guardian (abi.h,
// vfix_guard_api; docs/devices.md, "The guardian"): what is sent to the
// hardware when the engine dies or stops beating. Part of the vfix C++
// plugin SDK (<vfix/sdk.hpp> includes every part).
#pragma once

#include <vfix/abi.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace vfix::sdk {

class GuardSlot {
 public:
  GuardSlot() = default;
  ~GuardSlot() { close(); }
  GuardSlot(const GuardSlot&) = delete;
  GuardSlot& operator=(const GuardSlot&) = delete;

  // The slot timeout for a device whose watchdog time is `watchdog_s`:
  // 80 % of it, so that the guardian's zero (sent on its next pass, every
  // 0.5 ms) is on the wire within the watchdog time, not just after it.
  static constexpr double timeout_for(double watchdog_s) noexcept { return 0.8 * watchdog_s; }

  // [main-thread] The host runs a guardian (ABI 2.1 and one is running).
  static bool offered(const vfix_host* host) noexcept {
    return host != nullptr &&
           host->struct_size >= offsetof(vfix_host, guard) + sizeof(host->guard) &&
           host->guard != nullptr && host->guard->open != nullptr;
  }
  // [main-thread] Open a slot for `socket_fd`. False with the reason (no
  // guardian, or it refused); the device then runs unguarded.
  bool open(const vfix_host* host, int socket_fd, const char* name, double timeout_s,
            std::string& why) {
    close();
    if (!offered(host)) {
      why = "the host runs no guardian";
      return false;
    }
    char error[256] = {};
    const int32_t s = host->guard->open(host, socket_fd, name, timeout_s, error, sizeof error);
    if (s < 0) {
      why = error;
      return false;
    }
    host_ = host;
    slot_ = s;
    return true;
  }
  bool is_open() const noexcept { return slot_ >= 0; }
  // [thread-safe, real-time safe] See vfix_guard_api.arm. False when not
  // open, busy (call again), or refused.
  bool arm(uint32_t ipv4, uint16_t port, const void* datagram, std::size_t length) noexcept {
    return slot_ >= 0 && host_->guard->arm(host_, slot_, ipv4, port, datagram, length) == 0;
  }
  // [thread-safe, real-time safe]
  void disarm() noexcept {
    if (slot_ >= 0) host_->guard->disarm(host_, slot_);
  }
  // [main-thread] Before the socket closes.
  void close() noexcept {
    if (slot_ >= 0) host_->guard->close(host_, slot_);
    slot_ = -1;
    host_ = nullptr;
  }

 private:
  const vfix_host* host_ = nullptr;
  int32_t slot_ = -1;
};

}  // namespace vfix::sdk
