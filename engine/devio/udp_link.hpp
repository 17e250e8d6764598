// A non-blocking UDP socket for device links: bound to loopback unless the
// script names another address, accepting datagrams only from one
// configured peer, with every rejection counted by reason, and the
// datagrams the kernel dropped before they could be read (SO_RXQ_OVFL)
// counted beside them.
//
// Threads: open/close on the main thread; receive/send on one thread at a
// time (the haptic thread, or an emulator's loop); counters() from any
// thread. receive and send make one non-blocking system call each and never
// allocate, lock or throw, so the haptic thread may call them every tick.
#pragma once

#include <vfix/abi.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace vfix::devio {

// An IPv4 address and port, host byte order. port 0 in a peer: any port of
// that address (a dVRK's streamer sends from an ephemeral port).
struct Endpoint {
  uint32_t address = 0x7f000001u;  // 127.0.0.1
  uint16_t port = 0;
  bool operator==(const Endpoint&) const = default;
  bool is_loopback() const noexcept { return (address >> 24) == 127u; }
};

// "127.0.0.1", "localhost", "0.0.0.0", "192.168.1.20". False with the
// reason in `error` for anything else (host names other than localhost are
// not resolved: a device link must not wait on DNS).
bool parse_address(std::string_view text, uint32_t& address, std::string& error);
std::string to_string(const Endpoint& e);
// "a.b.c.d:port" into out (NUL-terminated, truncated to size): for log
// lines written on the haptic thread. Returns the length written.
std::size_t format_endpoint(const Endpoint& e, char* out, std::size_t size) noexcept;
// "HOST:PORT" as parse_address takes HOST; PORT 1 to 65535, or 0 too when
// allow_any_port (a peer whose every port is accepted). False with the
// reason in `error`.
bool parse_endpoint(std::string_view text, Endpoint& out, std::string& error,
                    bool allow_any_port = false);

// Why a datagram was not handed over: the ABI's vfix_link_reject, slot for
// slot. UdpLink counts the first two and kSocketError itself; a protocol's
// parser counts the rest through LinkCounters::count.
enum class Reject : uint32_t {
  kForeignSender = VFIX_REJECT_FOREIGN_SENDER,
  kOversize = VFIX_REJECT_OVERSIZE,
  kLength = VFIX_REJECT_LENGTH,
  kMalformed = VFIX_REJECT_MALFORMED,
  kChecksum = VFIX_REJECT_CHECKSUM,
  kSequence = VFIX_REJECT_SEQUENCE,
  kValue = VFIX_REJECT_VALUE,
  kSocketError = VFIX_REJECT_SOCKET,
  kCount = VFIX_REJECT_COUNT
};
const char* reject_name(Reject r) noexcept;

struct LinkCounters {
  std::atomic<uint64_t> received{0};  // datagrams handed to the caller
  std::atomic<uint64_t> sent{0};
  std::atomic<uint64_t> send_dropped{0};  // the socket's buffer was full: not sent
  std::atomic<uint64_t> rejected[static_cast<std::size_t>(Reject::kCount)]{};
  // Datagrams the kernel dropped on arrival (the socket's receive buffer
  // was full), as SO_RXQ_OVFL reports them with the next datagram read:
  // drops after the last datagram read show with the next one.
  std::atomic<uint64_t> kernel_dropped{0};
  // False when the socket could not be asked to report them.
  std::atomic<bool> kernel_drops_counted{false};
  void count(Reject r) noexcept {
    rejected[static_cast<std::size_t>(r)].fetch_add(1, std::memory_order_relaxed);
  }
  uint64_t count_of(Reject r) const noexcept {
    return rejected[static_cast<std::size_t>(r)].load(std::memory_order_relaxed);
  }
  // Into the ABI's stats (received, sent, send_dropped, rejected[],
  // kernel_dropped: VFIX_LINK_NOT_COUNTED when not counted).
  void store(vfix_device_link_stats& out) const noexcept;
};

class UdpLink {
 public:
  UdpLink() = default;
  ~UdpLink();
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  // [main] Bind to `local` (port 0: an ephemeral port, see local()). A
  // non-loopback local address is refused unless allow_network: a device
  // link listens on the lab network only when the script says so.
  bool open(const Endpoint& local, bool allow_network, std::string& error);
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  // The socket (for the guardian, which sends on a copy of it), or -1.
  int fd() const noexcept { return fd_; }
  Endpoint local() const noexcept { return local_; }

  // [main, before the loop] Only datagrams from `peer` are accepted (its
  // port too, unless peer.port is 0); send() goes to it, or, with
  // reply_to_sender, to the address of the last accepted datagram (the
  // sawSocketStreamer replies to whoever spoke last, so do we).
  void set_peer(const Endpoint& peer, bool reply_to_sender = false) noexcept;
  Endpoint peer() const noexcept { return peer_; }
  // [the receiving thread] From now on only `port` of the peer's address is
  // accepted (a peer set with port 0 learns its port from its first valid
  // datagram, then never follows another: see the plugins).
  void pin_port(uint16_t port) noexcept { peer_.port = port; }
  // The last accepted sender (valid once has_sender()).
  bool has_sender() const noexcept { return has_sender_; }
  Endpoint last_sender() const noexcept { return sender_; }
  // [the receiving thread] The sender of the last datagram refused as
  // foreign (valid once counters().count_of(kForeignSender) > 0): what a
  // warning names.
  Endpoint last_foreign() const noexcept { return foreign_; }

  enum class Received { kNothing, kDatagram, kRejected };
  // [one thread] One datagram if any is pending (one recvmsg; the kernel's
  // drop count comes in its control message, in a buffer on the stack).
  // kDatagram: `length` bytes in `buffer`. kRejected: dropped and counted
  // (foreign sender, longer than buffer.size() - keep_spare bytes, or a
  // socket error); call again for the next. keep_spare leaves room the
  // caller may use (a NUL).
  Received receive(std::span<std::byte> buffer, std::size_t& length,
                   std::size_t keep_spare = 0) noexcept;
  // [one thread] Send one datagram to the peer (see set_peer). False when
  // there is no peer address yet, the socket's buffer is full (counted in
  // send_dropped) or sendto failed.
  bool send(std::span<const std::byte> datagram) noexcept;
  bool send_to(const Endpoint& to, std::span<const std::byte> datagram) noexcept;

  LinkCounters& counters() noexcept { return counters_; }
  const LinkCounters& counters() const noexcept { return counters_; }

 private:
  int fd_ = -1;
  Endpoint local_{};
  Endpoint peer_{};
  bool have_peer_ = false;
  bool reply_to_sender_ = false;
  bool has_sender_ = false;
  Endpoint sender_{};
  Endpoint foreign_{};
  // The socket's drop count (32 bits, wrapping) as last reported.
  uint32_t kernel_drops_seen_ = 0;
  LinkCounters counters_;
};

}  // namespace vfix::devio
