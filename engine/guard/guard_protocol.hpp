// The messages between an engine and its guardian, over a UNIX
// SOCK_SEQPACKET socket (one message per send, with at most one file
// descriptor passed by SCM_RIGHTS). The engine sends; the guardian answers
// each with kAck. Only the main thread speaks it, at setup and teardown;
// the haptic thread never does (it beats in the shared block).
//
// The connection itself is the death detector: when the engine's process
// ends for any reason, the kernel closes its end and the guardian sees a
// hang-up at once.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vfix::guard {

enum class MessageType : uint32_t {
  kHello = 1,      // fd: the block's memfd. Answered once mapped and checked.
  kOpenSlot = 2,   // fd: the device's socket; slot: its index in the block.
  kCloseSlot = 3,  // slot: the guardian closes its copy of the socket.
  kClose = 4,      // a normal end: nothing to send any more; the guardian lets go.
  kAck = 5,        // guardian -> engine; status 0 or an errno-like code.
};

struct Message {
  MessageType type{};
  uint32_t slot = 0;
  int32_t status = 0;
  uint32_t reserved = 0;
};

// [main] Send one message, with `fd` passed when fd >= 0. False on error
// (errno set).
bool send_message(int socket, const Message& m, int fd = -1) noexcept;
// [main] Receive one message; `fd` gets a passed descriptor or -1. Returns
// 1 for a message, 0 for the peer's hang-up, -1 on error or a malformed
// message (a wrong size: this is not the peer it should be).
int receive_message(int socket, Message& m, int& fd) noexcept;

}  // namespace vfix::guard
