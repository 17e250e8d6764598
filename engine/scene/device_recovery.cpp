#include "scene/device_recovery.hpp"

#include <algorithm>
#include <cstdio>

#include "plugin/device_instance.hpp"

namespace vfix {

DeviceRecovery::DeviceRecovery(
    std::vector<std::pair<std::string, plugin::DeviceInstance*>> devices, RecoveryPolicy policy,
    Log log)
    : policy_(policy), log_(std::move(log)) {
  for (auto& [role, d] : devices)
    if (d != nullptr) watches_.push_back(Watch{role, d});
}

bool DeviceRecovery::pending() const noexcept {
  for (const Watch& w : watches_)
    if (w.faulted) return true;
  return false;
}

void DeviceRecovery::note(RecoveryEvent e) {
  if (log_) {
    char when[32];
    std::snprintf(when, sizeof when, "%.3f s", e.t);
    std::string line = e.role + " " + e.device + ": ";
    switch (e.kind) {
      case RecoveryEvent::Kind::kFault:
        line += "faulted (" + e.detail + ") at " + when +
                ": zero force to the master, the slave holds; recovering";
        break;
      case RecoveryEvent::Kind::kAttemptFailed:
        line += "recovery attempt " + std::to_string(e.attempt) + " failed: " + e.detail;
        break;
      case RecoveryEvent::Kind::kRecovered:
        line += "recovered at " + std::string(when) + " (attempt " + std::to_string(e.attempt) +
                "); the force ramps back in";
        break;
      case RecoveryEvent::Kind::kGaveUp:
        line += "not recovered after " + std::to_string(e.attempt) +
                " attempts; it stays at zero force: " + e.detail;
        break;
    }
    log_(line);
  }
  events_.push_back(std::move(e));
}

void DeviceRecovery::poll(double now) {
  for (Watch& w : watches_) {
    plugin::DeviceInstance& d = *w.device;
    if (!w.faulted) {
      if (!d.faulted()) continue;
      w.faulted = true;
      w.since = now;
      w.delay = policy_.first_delay_s;
      w.next_attempt = now + w.delay;
      w.attempts = 0;
      w.gave_up = false;
      ++faults_;
      note({now, w.role, std::string(d.name()), RecoveryEvent::Kind::kFault,
            std::string(plugin::device_fault_name(d.fault_cause())), 0});
    }
    if (!policy_.enabled || w.gave_up || now < w.next_attempt) continue;
    ++w.attempts;
    std::string why;
    if (d.recover(&why)) {
      w.faulted = false;
      ++recovered_;
      note({now, w.role, std::string(d.name()), RecoveryEvent::Kind::kRecovered, {}, w.attempts});
      continue;
    }
    // Logged at the first failure and at every tenth: a device that stays
    // away for minutes should not fill the terminal.
    if (w.attempts == 1 || w.attempts % 10 == 0)
      note({now, w.role, std::string(d.name()), RecoveryEvent::Kind::kAttemptFailed, why,
            w.attempts});
    if (policy_.max_attempts > 0 && w.attempts >= policy_.max_attempts) {
      w.gave_up = true;
      note({now, w.role, std::string(d.name()), RecoveryEvent::Kind::kGaveUp, why, w.attempts});
      continue;
    }
    w.delay = std::min(policy_.max_delay_s, 2.0 * w.delay);
    w.next_attempt = now + w.delay;
  }
}

}  // namespace vfix
