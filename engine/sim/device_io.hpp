// ABI hygiene shared by the simulated devices: honour the struct_size a
// host declares, so that an older host's smaller struct is never written
// past its end and a newer command is read only as far as it goes.
#pragma once

#include <vfix/abi.h>

#include <cstddef>
#include <cstring>

namespace vfix::sim {

// Copy `full` into the host's state, as much of it as the host's struct
// holds. False (nothing written) when the host's struct cannot even hold
// the sample time.
inline bool deliver_state(const vfix_device_state& full, vfix_device_state& out) noexcept {
  const std::size_t size = out.struct_size;
  if (size < offsetof(vfix_device_state, t_sample) + sizeof(double)) return false;
  const std::size_t n = size < sizeof(vfix_device_state) ? size : sizeof(vfix_device_state);
  std::memcpy(&out, &full, n);
  out.struct_size = static_cast<uint32_t>(size);
  return true;
}

// The command is long enough to carry the field that ends at `end`, e.g.
// offsetof(vfix_device_command, f_T_W) + sizeof(vfix_device_command::f_T_W).
inline bool command_covers(const vfix_device_command& cmd, std::size_t end) noexcept {
  return cmd.struct_size >= end;
}

}  // namespace vfix::sim
