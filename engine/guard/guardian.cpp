#include "guard/guardian.hpp"

#include "guard/guard_protocol.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <netinet/in.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vfix::guard {

namespace {

constexpr int64_t kRepeatAfterNs[] = {20'000'000, 200'000'000};  // after a death

void reset(int* fds, bool* fired, int64_t* fired_beat) noexcept {
  for (uint32_t i = 0; i < kMaxSlots; ++i) {
    fds[i] = -1;
    fired[i] = false;
    fired_beat[i] = -1;
  }
}

}  // namespace

Guardian::Guardian(GuardianOptions options) noexcept : o_(options) {
  for (Session& s : sessions_) reset(s.fds, s.fired, s.fired_beat);
}

Guardian::~Guardian() {
  for (Session& s : sessions_)
    if (s.connection >= 0) end(s);
}

bool Guardian::add_session(int connection) noexcept {
  for (Session& s : sessions_) {
    if (s.connection >= 0) continue;
    s = Session{};
    reset(s.fds, s.fired, s.fired_beat);
    s.connection = connection;
    s.id = next_id_++;
    open_.fetch_add(1, std::memory_order_release);
    return true;
  }
  ::close(connection);
  if (o_.log != nullptr)
    std::fprintf(o_.log, "vfix-guardian: refused a session: %d already guarded\n", kMaxSessions);
  return false;
}

void Guardian::step(int listen) noexcept {
  pollfd fds[kMaxSessions + 1];
  int which[kMaxSessions + 1];
  nfds_t n = 0;
  if (listen >= 0) {
    fds[n] = pollfd{listen, POLLIN, 0};
    which[n++] = -1;
  }
  for (int i = 0; i < kMaxSessions; ++i) {
    if (sessions_[i].connection < 0 || sessions_[i].dead) continue;
    fds[n] = pollfd{sessions_[i].connection, POLLIN, 0};
    which[n++] = i;
  }
  const timespec wait{0, static_cast<long>(o_.poll_ns)};
  const int ready = ::ppoll(fds, n, &wait, nullptr);
  for (nfds_t k = 0; ready > 0 && k < n; ++k) {
    if (fds[k].revents == 0) continue;
    if (which[k] < 0) {
      const int c = ::accept4(listen, nullptr, nullptr, SOCK_CLOEXEC);
      if (c >= 0) add_session(c);
      continue;
    }
    handle_message(sessions_[which[k]]);
  }
  const int64_t now = monotonic_ns();
  for (Session& s : sessions_)
    if (s.connection >= 0) check(s, now);
}

void Guardian::handle_message(Session& s) noexcept {
  for (;;) {
    Message m{};
    int fd = -1;
    const int r = receive_message(s.connection, m, fd);
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (r <= 0) {
      // The engine's end closed: its process is gone (or it broke the
      // protocol, which is no better). Unless it said goodbye, every armed
      // slot gets its zero now.
      if (s.block == nullptr || s.block->closing.load(std::memory_order_acquire) != 0) {
        end(s);
        return;
      }
      const int64_t now = monotonic_ns();
      s.dead = true;
      s.dead_ns = now;
      const int64_t beat = s.block->beat_ns.load(std::memory_order_acquire);
      for (uint32_t i = 0; i < kMaxSlots; ++i)
        if (s.fds[i] >= 0 && s.block->slots[i].state.load(std::memory_order_acquire) == kArmed)
          burst(s, i, now, beat, "the engine's process is gone");
      return;
    }
    Message ack{MessageType::kAck, m.slot, 0, 0};
    switch (m.type) {
      case MessageType::kHello: {
        struct stat st {};
        void* p = MAP_FAILED;
        if (s.block == nullptr && fd >= 0 && ::fstat(fd, &st) == 0 &&
            st.st_size >= static_cast<off_t>(sizeof(Block)))
          p = ::mmap(nullptr, sizeof(Block), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
        if (p != MAP_FAILED) {
          auto* b = static_cast<Block*>(p);
          if (b->magic == kMagic && b->layout == kLayout && b->slot_count == kMaxSlots) {
            s.block = b;
          } else {
            ::munmap(p, sizeof(Block));
          }
        }
        if (s.block == nullptr) ack.status = EINVAL;
        break;
      }
      case MessageType::kOpenSlot:
        if (s.block == nullptr || m.slot >= kMaxSlots || fd < 0) {
          ack.status = EINVAL;
          break;
        }
        if (s.fds[m.slot] >= 0) ::close(s.fds[m.slot]);
        s.fds[m.slot] = fd;
        fd = -1;
        s.fired[m.slot] = false;
        s.fired_beat[m.slot] = -1;
        break;
      case MessageType::kCloseSlot:
        if (m.slot >= kMaxSlots) {
          ack.status = EINVAL;
          break;
        }
        if (s.fds[m.slot] >= 0) ::close(s.fds[m.slot]);
        s.fds[m.slot] = -1;
        break;
      case MessageType::kClose:
        send_message(s.connection, ack);
        if (fd >= 0) ::close(fd);
        end(s);
        return;
      default:
        ack.status = EINVAL;
        break;
    }
    if (fd >= 0) ::close(fd);
    send_message(s.connection, ack);
  }
}

void Guardian::check(Session& s, int64_t now) noexcept {
  if (s.block == nullptr) return;
  if (s.dead) {
    if (s.repeats_done < 2 && now - s.dead_ns >= kRepeatAfterNs[s.repeats_done]) {
      const int64_t beat = s.block->beat_ns.load(std::memory_order_acquire);
      for (uint32_t i = 0; i < kMaxSlots; ++i)
        if (s.fds[i] >= 0 && s.block->slots[i].state.load(std::memory_order_acquire) == kArmed)
          burst(s, i, now, beat, nullptr);
      ++s.repeats_done;
    }
    if (s.repeats_done >= 2) end(s);
    return;
  }
  if (s.block->closing.load(std::memory_order_acquire) != 0) return;
  const int64_t beat = s.block->beat_ns.load(std::memory_order_acquire);
  if (beat == 0) return;  // the loop is not running: only a death counts
  for (uint32_t i = 0; i < kMaxSlots; ++i) {
    Slot& slot = s.block->slots[i];
    if (s.fds[i] < 0 || slot.state.load(std::memory_order_acquire) != kArmed) continue;
    if (now - beat <= slot.timeout_ns.load(std::memory_order_relaxed)) continue;
    if (s.fired[i] && s.fired_beat[i] == beat) continue;  // once per silence
    burst(s, i, now, beat, "no heartbeat within the slot's timeout");
    s.fired[i] = true;
    s.fired_beat[i] = beat;
  }
}

void Guardian::burst(Session& s, uint32_t i, int64_t now, int64_t beat, const char* why) noexcept {
  Slot& slot = s.block->slots[i];
  unsigned char data[kMaxDatagram];
  uint32_t address = 0;
  uint16_t port = 0;
  std::size_t length = 0;
  if (!read_slot(slot, address, port, data, length) || length == 0 || port == 0) {
    if (why != nullptr) log_line(s, "nothing to send (no datagram yet)", i, beat, now);
    return;
  }
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(address);
  to.sin_port = htons(port);
  int64_t first = 0;
  for (int k = 0; k < o_.repeats; ++k) {
    const ssize_t n = ::sendto(s.fds[i], data, length, MSG_DONTWAIT | MSG_NOSIGNAL,
                               reinterpret_cast<const sockaddr*>(&to), sizeof to);
    if (n == static_cast<ssize_t>(length) && first == 0) first = monotonic_ns();
  }
  slot.fired.fetch_add(1, std::memory_order_relaxed);
  slot.fired_ns.store(first, std::memory_order_relaxed);
  s.block->trip_beat_ns.store(beat, std::memory_order_relaxed);
  s.block->trip_ns.store(first, std::memory_order_relaxed);
  s.block->trips.fetch_add(1, std::memory_order_release);
  if (why != nullptr) log_line(s, why, i, beat, first != 0 ? first : now);
}

void Guardian::fire_all(const char* why) noexcept {
  const int64_t now = monotonic_ns();
  for (Session& s : sessions_) {
    if (s.connection < 0 || s.block == nullptr ||
        s.block->closing.load(std::memory_order_acquire) != 0)
      continue;
    const int64_t beat = s.block->beat_ns.load(std::memory_order_acquire);
    for (uint32_t i = 0; i < kMaxSlots; ++i)
      if (s.fds[i] >= 0 && s.block->slots[i].state.load(std::memory_order_acquire) == kArmed)
        burst(s, i, now, beat, why);
  }
}

void Guardian::end(Session& s) noexcept {
  for (uint32_t i = 0; i < kMaxSlots; ++i)
    if (s.fds[i] >= 0) ::close(s.fds[i]);
  if (s.block != nullptr) ::munmap(s.block, sizeof(Block));
  if (s.connection >= 0) {
    ::close(s.connection);
    open_.fetch_sub(1, std::memory_order_release);
  }
  s = Session{};
  reset(s.fds, s.fired, s.fired_beat);
}

void Guardian::log_line(const Session& s, const char* what, uint32_t i, int64_t beat,
                        int64_t now) noexcept {
  if (o_.log == nullptr) return;
  const Slot& slot = s.block->slots[i];
  const uint64_t d = slot.destination.load(std::memory_order_relaxed);
  char name[kNameBytes + 1] = {};
  for (std::size_t k = 0; k < kNameBytes && slot.name[k] != '\0'; ++k) name[k] = slot.name[k];
  const uint32_t a = static_cast<uint32_t>(d >> 16);
  // After the zero is on the wire: a line on stderr may block, the send may not.
  if (beat != 0)
    std::fprintf(o_.log,
                 "vfix-guardian: session %u: %s: zero sent to %s at %u.%u.%u.%u:%u, %.3f ms after "
                 "the last heartbeat (heartbeat_ns %lld, sent_ns %lld)\n",
                 s.id, what, name, a >> 24, (a >> 16) & 255u, (a >> 8) & 255u, a & 255u,
                 static_cast<unsigned>(d & 0xffffu), static_cast<double>(now - beat) * 1e-6,
                 static_cast<long long>(beat), static_cast<long long>(now));
  else
    std::fprintf(o_.log,
                 "vfix-guardian: session %u: %s: zero sent to %s at %u.%u.%u.%u:%u (the loop was "
                 "not running; sent_ns %lld)\n",
                 s.id, what, name, a >> 24, (a >> 16) & 255u, (a >> 8) & 255u, a & 255u,
                 static_cast<unsigned>(d & 0xffffu), static_cast<long long>(now));
  std::fflush(o_.log);
}

}  // namespace vfix::guard
