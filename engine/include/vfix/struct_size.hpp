// ABI hygiene for a device plugin that fills the host's structs itself:
// honour the struct_size a host declares, so that an older host's smaller
// struct is never written past its end and a newer command is read only as
// far as it goes. Part of the SDK because every device plugin needs it (the
// simulated ones and the networked ones alike), and a plugin sees only the
// SDK.
//
// Thread: [any thread, real-time safe] (no allocation, no lock, no throw).
#pragma once

#include <vfix/abi.h>

#include <cstddef>
#include <cstring>

namespace vfix::sdk {

// Copy `full` into the host's state, as much of it as the host's struct
// holds (out.struct_size, bytes), and keep the host's struct_size. False,
// and nothing written, when the host's struct cannot even hold the sample
// time t_sample.
inline bool deliver_state(const vfix_device_state& full, vfix_device_state& out) noexcept {
  const std::size_t size = out.struct_size;
  if (size < offsetof(vfix_device_state, t_sample) + sizeof(double)) return false;
  const std::size_t n = size < sizeof(vfix_device_state) ? size : sizeof(vfix_device_state);
  std::memcpy(&out, &full, n);
  out.struct_size = static_cast<uint32_t>(size);
  return true;
}

// The command is long enough to carry the field that ends at `end` (bytes
// from its start), e.g. offsetof(vfix_device_command, f_T_W) +
// sizeof(vfix_device_command::f_T_W).
inline bool command_covers(const vfix_device_command& cmd, std::size_t end) noexcept {
  return cmd.struct_size >= end;
}

}  // namespace vfix::sdk
