// The engine's side of the guardian: the shared block, the connection to a
// guardian process (one spawned for this engine, or a lab's service), and
// the slots device plugins fill through vfix_host's guard calls.
//
// Threads: start/connect, open_slot, close_slot and close on the main
// thread; arm/disarm on any thread (real-time safe: a seqlock write into
// the shared block, never a wait); heartbeat() is the word the haptic
// loop stores each tick's time into (LoopConfig::heartbeat_ns).
#pragma once

#include "guard/guard_block.hpp"

#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

namespace vfix::guard {

class GuardClient {
 public:
  GuardClient() = default;
  ~GuardClient();
  GuardClient(const GuardClient&) = delete;
  GuardClient& operator=(const GuardClient&) = delete;

  // [main] Start `program` (the vfix-guardian executable) as a process of
  // its own session (Ctrl-C on the terminal does not reach it), connected
  // by a socket pair, and hand it the block. False with the reason.
  bool spawn(const std::string& program, std::string& why);
  // [main] Use a guardian already running as a service, listening on the
  // UNIX socket `path`. False with the reason.
  bool connect(const std::string& path, std::string& why);
  // [main] Use `connection`, a SOCK_SEQPACKET socket already connected to a
  // guardian (socket activation, a test); the client owns it from now on.
  bool adopt(int connection, std::string& why);
  bool running() const noexcept { return connection_ >= 0; }

  // [main] Offer a guardian without starting it yet: the first open_slot
  // spawns `program` (or connects to the service at `path`), so that a
  // scene of simulated devices, which opens no slot, starts no process.
  void offer_spawn(std::string program) { program_ = std::move(program), service_.clear(); }
  void offer_service(std::string path) { service_ = std::move(path), program_.clear(); }
  bool offered() const noexcept { return running() || !program_.empty() || !service_.empty(); }
  // What the offer names ("vfix-guardian at PATH" / "the service at PATH").
  std::string describe() const;
  pid_t pid() const noexcept { return pid_; }

  // [main] A slot for a device commanded through `socket_fd` (a UDP
  // socket; the guardian gets a copy and sends on it, so the device sees
  // the engine's own address). `timeout_s`: heartbeat silence after which
  // the guardian sends. -1 with the reason when none is free or the
  // guardian does not answer.
  int open_slot(int socket_fd, const char* name, double timeout_s, std::string& why);
  // [any, real-time safe] What to send, and send it when the engine stops.
  // False: busy (another thread is writing the slot: try again) or bad.
  bool arm(int slot, uint32_t address, uint16_t port, const void* data,
           std::size_t length) noexcept;
  // [any, real-time safe] Nothing to send for this slot.
  void disarm(int slot) noexcept;
  // [main] The guardian closes its copy of the slot's socket.
  void close_slot(int slot);

  // [haptic] Where the loop stores CLOCK_MONOTONIC ns after each tick; 0
  // means "not ticking". Null when no guardian runs.
  std::atomic<int64_t>* heartbeat() noexcept { return block_ ? &block_->beat_ns : nullptr; }
  // [any] Bursts the guardian sent for this engine (silences it acted on).
  const std::atomic<uint64_t>* trips() const noexcept { return block_ ? &block_->trips : nullptr; }
  const Block* block() const noexcept { return block_; }

  // [main] A normal end: every slot disarmed, closing marked, the guardian
  // told and (spawned) waited for, up to a second.
  void close();

 private:
  bool hello(std::string& why);
  bool request(uint32_t type, uint32_t slot, int fd, std::string& why);
  void reap();

  Block* block_ = nullptr;
  int memfd_ = -1;
  int connection_ = -1;
  pid_t pid_ = -1;
  bool slot_used_[kMaxSlots] = {};
  std::string program_, service_;
};

}  // namespace vfix::guard
