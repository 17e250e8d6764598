#include "guard/guard_client.hpp"

#include "guard/guard_protocol.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <new>
#include <poll.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace vfix::guard {

namespace {

// The guardian answers within this; a wedged one is no guardian.
constexpr int kAnswerMs = 2000;

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

GuardClient::~GuardClient() { close(); }

bool GuardClient::spawn(const std::string& program, std::string& why) {
  close();
  int pair[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, pair) != 0) {
    why = errno_text("socketpair");
    return false;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  // dup2 onto 3 clears close-on-exec for the child's copy only.
  posix_spawn_file_actions_adddup2(&fa, pair[1], 3);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  // Its own session: a Ctrl-C meant for vfix (which then stops cleanly)
  // must not kill the process that covers vfix's dying.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSID | POSIX_SPAWN_SETSIGMASK |
                                      POSIX_SPAWN_SETSIGDEF);
  std::string arg0 = program, arg1 = "--fd", arg2 = "3";
  char* argv[] = {arg0.data(), arg1.data(), arg2.data(), nullptr};
  const int rc = ::posix_spawn(&pid_, program.c_str(), &fa, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  ::close(pair[1]);
  if (rc != 0) {
    ::close(pair[0]);
    pid_ = -1;
    why = "cannot start " + program + ": " + std::strerror(rc);
    return false;
  }
  connection_ = pair[0];
  if (!hello(why)) {
    why = program + ": " + why;
    close();
    return false;
  }
  return true;
}

bool GuardClient::connect(const std::string& path, std::string& why) {
  close();
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() + 1 > sizeof a.sun_path) {
    why = "guardian socket path '" + path + "' is longer than " +
          std::to_string(sizeof a.sun_path - 1) + " bytes";
    return false;
  }
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    why = errno_text("socket");
    return false;
  }
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    why = "cannot reach the guardian at " + path + ": " + std::strerror(errno) +
          " (is vfix-guardian --listen running?)";
    ::close(fd);
    return false;
  }
  connection_ = fd;
  if (!hello(why)) {
    why = "the guardian at " + path + ": " + why;
    close();
    return false;
  }
  return true;
}

bool GuardClient::adopt(int connection, std::string& why) {
  close();
  connection_ = connection;
  if (!hello(why)) {
    close();
    return false;
  }
  return true;
}

bool GuardClient::hello(std::string& why) {
  memfd_ = ::memfd_create("vfix-guard", MFD_CLOEXEC);
  if (memfd_ < 0 || ::ftruncate(memfd_, sizeof(Block)) != 0) {
    why = errno_text("memfd");
    return false;
  }
  void* p = ::mmap(nullptr, sizeof(Block), PROT_READ | PROT_WRITE, MAP_SHARED, memfd_, 0);
  if (p == MAP_FAILED) {
    why = errno_text("mmap");
    return false;
  }
  block_ = new (p) Block();
  return request(static_cast<uint32_t>(MessageType::kHello), 0, memfd_, why);
}

bool GuardClient::request(uint32_t type, uint32_t slot, int fd, std::string& why) {
  if (connection_ < 0) {
    why = "no guardian";
    return false;
  }
  if (!send_message(connection_, Message{static_cast<MessageType>(type), slot, 0, 0}, fd)) {
    why = errno_text("sending to the guardian");
    return false;
  }
  pollfd p{connection_, POLLIN, 0};
  int r;
  do r = ::poll(&p, 1, kAnswerMs);
  while (r < 0 && errno == EINTR);
  if (r <= 0) {
    why = r == 0 ? "no answer within 2 s" : errno_text("waiting for the guardian");
    return false;
  }
  Message ack{};
  int got = -1;
  const int n = receive_message(connection_, ack, got);
  if (got >= 0) ::close(got);
  if (n <= 0 || ack.type != MessageType::kAck) {
    why = n == 0 ? "it closed the connection" : "it answered something else";
    return false;
  }
  if (ack.status != 0) {
    why = std::string("it refused: ") + std::strerror(ack.status);
    return false;
  }
  return true;
}

std::string GuardClient::describe() const {
  if (!service_.empty()) return "the guardian service at " + service_;
  if (!program_.empty()) return program_;
  return running() ? "the guardian" : "no guardian";
}

int GuardClient::open_slot(int socket_fd, const char* name, double timeout_s, std::string& why) {
  if (!running()) {
    // Kept across a failed start, so that the next slot tries again.
    const std::string program = program_, service = service_;
    const bool ok = !service.empty()   ? connect(service, why)
                    : !program.empty() ? spawn(program, why)
                                       : (why = "no guardian runs", false);
    program_ = program;
    service_ = service;
    if (!ok) return -1;
  }
  if (block_ == nullptr || connection_ < 0) {
    why = "no guardian runs";
    return -1;
  }
  if (!(timeout_s > 0.0 && timeout_s <= 60.0)) {
    why = "a guard timeout must be within (0, 60] s";
    return -1;
  }
  for (uint32_t i = 0; i < kMaxSlots; ++i) {
    if (slot_used_[i]) continue;
    Slot& s = block_->slots[i];
    s.state.store(kDisarmed, std::memory_order_relaxed);
    s.timeout_ns.store(static_cast<int64_t>(timeout_s * 1e9), std::memory_order_relaxed);
    std::memset(s.name, 0, sizeof s.name);
    if (name != nullptr) std::strncpy(s.name, name, sizeof s.name - 1);
    if (!request(static_cast<uint32_t>(MessageType::kOpenSlot), i, socket_fd, why)) {
      s.state.store(kFree, std::memory_order_relaxed);
      return -1;
    }
    slot_used_[i] = true;
    return static_cast<int>(i);
  }
  why = "every guard slot is taken (" + std::to_string(kMaxSlots) + ")";
  return -1;
}

bool GuardClient::arm(int slot, uint32_t address, uint16_t port, const void* data,
                      std::size_t length) noexcept {
  if (block_ == nullptr || slot < 0 || slot >= static_cast<int>(kMaxSlots) || length == 0 ||
      port == 0)
    return false;
  Slot& s = block_->slots[slot];
  if (!write_slot(s, address, port, data, length)) return false;
  s.state.store(kArmed, std::memory_order_release);
  return true;
}

void GuardClient::disarm(int slot) noexcept {
  if (block_ == nullptr || slot < 0 || slot >= static_cast<int>(kMaxSlots)) return;
  uint32_t armed = kArmed;
  block_->slots[slot].state.compare_exchange_strong(armed, kDisarmed, std::memory_order_release,
                                                    std::memory_order_relaxed);
}

void GuardClient::close_slot(int slot) {
  if (block_ == nullptr || slot < 0 || slot >= static_cast<int>(kMaxSlots) || !slot_used_[slot])
    return;
  disarm(slot);
  std::string why;
  request(static_cast<uint32_t>(MessageType::kCloseSlot), static_cast<uint32_t>(slot), -1, why);
  block_->slots[slot].state.store(kFree, std::memory_order_release);
  slot_used_[slot] = false;
}

void GuardClient::close() {
  if (block_ != nullptr) {
    for (uint32_t i = 0; i < kMaxSlots; ++i) disarm(static_cast<int>(i));
    block_->beat_ns.store(0, std::memory_order_release);
    block_->closing.store(1, std::memory_order_release);
  }
  if (connection_ >= 0) {
    std::string why;
    request(static_cast<uint32_t>(MessageType::kClose), 0, -1, why);
    ::close(connection_);
    connection_ = -1;
  }
  reap();
  if (block_ != nullptr) ::munmap(block_, sizeof(Block));
  block_ = nullptr;
  if (memfd_ >= 0) ::close(memfd_);
  memfd_ = -1;
  for (bool& u : slot_used_) u = false;
}

void GuardClient::reap() {
  if (pid_ <= 0) return;
  // The spawned guardian exits once its only session ends; give it a
  // second, then make sure (it has nothing left to guard).
  for (int i = 0; i < 100; ++i) {
    if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = -1;
      return;
    }
    ::usleep(10'000);
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

}  // namespace vfix::guard
