// The guardian's watch: the sessions of the engines it guards, each a
// connection, a mapped block and the device sockets' copies; one pass
// (step) every poll interval looks at each session's heartbeat and sends a
// slot's datagram when the engine has been silent past the slot's timeout,
// or at once when the engine's process is gone.
//
// Once per silence: after a burst, a slot fires again only when the
// heartbeat has moved on and stopped again. After a death, the zeros are
// sent again 20 ms and 200 ms later (UDP may lose one), then the session
// is let go (its sockets closed, its block unmapped).
//
// No heap allocation after construction: sessions and slots are fixed
// arrays; a session's block is an mmap made when it says hello.
//
// Thread: one (the guardian's main thread); sessions() from any.
#pragma once

#include "guard/guard_block.hpp"

#include <atomic>
#include <cstdint>
#include <cstdio>

namespace vfix::guard {

struct GuardianOptions {
  int64_t poll_ns = 500'000;  // between passes
  int repeats = 3;            // sends per burst (UDP may lose one)
  FILE* log = stderr;         // one line per event; nullptr: quiet
};

class Guardian {
 public:
  static constexpr int kMaxSessions = 8;

  explicit Guardian(GuardianOptions options = {}) noexcept;
  ~Guardian();
  Guardian(const Guardian&) = delete;
  Guardian& operator=(const Guardian&) = delete;

  // Take a connected SOCK_SEQPACKET socket as a new session (it will say
  // hello). False when every session is taken (the socket is closed).
  bool add_session(int connection) noexcept;
  // [any thread] Sessions still open.
  int sessions() const noexcept { return open_.load(std::memory_order_acquire); }
  // One pass: wait up to poll_ns for messages and hang-ups, then check
  // every heartbeat. `listen` (or -1): a listening socket whose
  // connections become sessions.
  void step(int listen = -1) noexcept;
  // A last burst for every armed slot of every session, as after a death
  // (the guardian itself is asked to stop while engines still run).
  void fire_all(const char* why) noexcept;

 private:
  struct Session {
    int connection = -1;
    Block* block = nullptr;
    int fds[kMaxSlots];
    bool fired[kMaxSlots];
    int64_t fired_beat[kMaxSlots];
    bool dead = false;       // the engine is gone: repeats pending
    int64_t dead_ns = 0;
    int repeats_done = 0;
    uint32_t id = 0;
  };

  void handle_message(Session& s) noexcept;
  void check(Session& s, int64_t now) noexcept;
  void burst(Session& s, uint32_t slot, int64_t now, int64_t beat, const char* why) noexcept;
  void end(Session& s) noexcept;
  void log_line(const Session& s, const char* what, uint32_t slot, int64_t beat,
                int64_t now) noexcept;

  GuardianOptions o_;
  Session sessions_[kMaxSessions];
  uint32_t next_id_ = 1;
  std::atomic<int> open_{0};
};

}  // namespace vfix::guard
