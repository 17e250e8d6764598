#include "devio/udp_link.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/uio.h>
#include <sys/socket.h>
#include <unistd.h>

namespace vfix::devio {

namespace {

sockaddr_in to_sockaddr(const Endpoint& e) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

Endpoint from_sockaddr(const sockaddr_in& a) noexcept {
  return Endpoint{ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

}  // namespace

bool parse_address(std::string_view text, uint32_t& address, std::string& error) {
  if (text == "localhost") {
    address = 0x7f000001u;
    return true;
  }
  char buf[INET_ADDRSTRLEN + 1];
  in_addr a{};
  if (text.size() < sizeof buf) {
    std::memcpy(buf, text.data(), text.size());
    buf[text.size()] = '\0';
    if (inet_pton(AF_INET, buf, &a) == 1) {
      address = ntohl(a.s_addr);
      return true;
    }
  }
  // Appended piecewise: GCC 12's -Wrestrict misfires on "'" + std::string(...).
  error.assign(1, '\'');
  error.append(text);
  error.append("' is not an IPv4 address (dotted quad such as 127.0.0.1, or localhost)");
  return false;
}

bool parse_endpoint(std::string_view text, Endpoint& out, std::string& error,
                    bool allow_any_port) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) {
    error.assign(1, '\'');
    error.append(text);
    error.append("' is not HOST:PORT");
    return false;
  }
  uint32_t address = 0;
  if (!parse_address(text.substr(0, colon), address, error)) return false;
  const std::string_view port = text.substr(colon + 1);
  long p = -1;
  if (!port.empty() && port.size() <= 5 &&
      port.find_first_not_of("0123456789") == std::string_view::npos)
    p = std::stol(std::string(port));
  const long lowest = allow_any_port ? 0 : 1;
  if (p < lowest || p > 65535) {
    error.assign(1, '\'');
    error.append(port);
    error.append(allow_any_port ? "' is not a port (0 for any, or 1 to 65535)"
                                : "' is not a port (1 to 65535)");
    return false;
  }
  out = Endpoint{address, static_cast<uint16_t>(p)};
  return true;
}

std::string to_string(const Endpoint& e) {
  char buf[INET_ADDRSTRLEN] = {};
  const in_addr a{htonl(e.address)};
  inet_ntop(AF_INET, &a, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(e.port);
}

std::size_t format_endpoint(const Endpoint& e, char* out, std::size_t size) noexcept {
  if (size == 0) return 0;
  std::size_t n = 0;
  auto put = [&](char c) {
    if (n + 1 < size) out[n++] = c;
  };
  auto number = [&](uint32_t v) {
    char digits[10];
    int k = 0;
    do {
      digits[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0);
    while (k > 0) put(digits[--k]);
  };
  for (int shift = 24; shift >= 0; shift -= 8) {
    number((e.address >> shift) & 0xffu);
    put(shift > 0 ? '.' : ':');
  }
  number(e.port);
  out[n] = '\0';
  return n;
}

const char* reject_name(Reject r) noexcept {
  switch (r) {
    case Reject::kForeignSender: return "foreign sender";
    case Reject::kOversize: return "oversize";
    case Reject::kLength: return "wrong length";
    case Reject::kMalformed: return "malformed";
    case Reject::kChecksum: return "bad checksum";
    case Reject::kSequence: return "stale or repeated sequence";
    case Reject::kValue: return "bad value";
    case Reject::kSocketError: return "socket error";
    case Reject::kCount: break;
  }
  return "unknown";
}

void LinkCounters::store(vfix_device_link_stats& out) const noexcept {
  out.received = received.load(std::memory_order_relaxed);
  out.sent = sent.load(std::memory_order_relaxed);
  out.send_dropped = send_dropped.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < static_cast<std::size_t>(Reject::kCount); ++i)
    out.rejected[i] = rejected[i].load(std::memory_order_relaxed);
  out.kernel_dropped = kernel_drops_counted.load(std::memory_order_relaxed)
                           ? kernel_dropped.load(std::memory_order_relaxed)
                           : VFIX_LINK_NOT_COUNTED;
}

UdpLink::~UdpLink() { close(); }

bool UdpLink::open(const Endpoint& local, bool allow_network, std::string& error) {
  close();
  if (!local.is_loopback() && !allow_network) {
    error = "refusing to bind " + to_string(local) +
            ": not a loopback address (name the address in the script to listen on a network)";
    return false;
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  const sockaddr_in a = to_sockaddr(local);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    error = "bind " + to_string(local) + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len) != 0) {
    error = std::string("getsockname: ") + std::strerror(errno);
    ::close(fd);
    return false;
  }
  // The kernel's count of datagrams it dropped on this socket, with each
  // datagram read: what the flood of issue 17 hid (Linux 2.6.33 and later).
  const int on = 1;
  counters_.kernel_drops_counted.store(
      ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) == 0, std::memory_order_relaxed);
  fd_ = fd;
  local_ = from_sockaddr(bound);
  has_sender_ = false;
  kernel_drops_seen_ = 0;  // a new socket counts from zero
  return true;
}

void UdpLink::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void UdpLink::set_peer(const Endpoint& peer, bool reply_to_sender) noexcept {
  peer_ = peer;
  have_peer_ = true;
  reply_to_sender_ = reply_to_sender;
  has_sender_ = false;
}

UdpLink::Received UdpLink::receive(std::span<std::byte> buffer, std::size_t& length,
                                   std::size_t keep_spare) noexcept {
  length = 0;
  if (fd_ < 0) return Received::kNothing;
  sockaddr_in from{};
  iovec iov{buffer.data(), buffer.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(uint32_t))];
  msghdr msg{};
  msg.msg_name = &from;
  msg.msg_namelen = sizeof from;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  // MSG_TRUNC: Linux returns the datagram's real length even when it did
  // not fit, so an oversize datagram is told from one that fits exactly.
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT | MSG_TRUNC);
  if (n >= 0) {
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SO_RXQ_OVFL ||
          c->cmsg_len < CMSG_LEN(sizeof(uint32_t)))
        continue;
      // The socket's total when this datagram was queued (only sent when
      // non-zero): the difference is what was lost since the last one.
      uint32_t total = 0;
      std::memcpy(&total, CMSG_DATA(c), sizeof total);
      const uint32_t fresh = total - kernel_drops_seen_;
      if (fresh < 0x80000000u) {  // a datagram queued earlier may carry an older total
        kernel_drops_seen_ = total;
        counters_.kernel_dropped.fetch_add(fresh, std::memory_order_relaxed);
      }
    }
  }
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Received::kNothing;
    // ECONNREFUSED and friends: an ICMP error from an earlier send. Count
    // it and go on; the datagram queue is not lost.
    counters_.count(Reject::kSocketError);
    return Received::kRejected;
  }
  const Endpoint sender = from_sockaddr(from);
  if (have_peer_ && (sender.address != peer_.address ||
                     (peer_.port != 0 && sender.port != peer_.port))) {
    foreign_ = sender;
    counters_.count(Reject::kForeignSender);
    return Received::kRejected;
  }
  const std::size_t got = static_cast<std::size_t>(n);
  if (got + keep_spare > buffer.size()) {
    counters_.count(Reject::kOversize);
    return Received::kRejected;
  }
  sender_ = sender;
  has_sender_ = true;
  length = got;
  counters_.received.fetch_add(1, std::memory_order_relaxed);
  return Received::kDatagram;
}

bool UdpLink::send(std::span<const std::byte> datagram) noexcept {
  if (!have_peer_) return false;
  if (reply_to_sender_) {
    if (!has_sender_) return false;
    return send_to(sender_, datagram);
  }
  if (peer_.port == 0) return false;
  return send_to(peer_, datagram);
}

bool UdpLink::send_to(const Endpoint& to, std::span<const std::byte> datagram) noexcept {
  if (fd_ < 0) return false;
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (n == static_cast<ssize_t>(datagram.size())) {
    counters_.sent.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
    counters_.send_dropped.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  counters_.count(Reject::kSocketError);
  return false;
}

}  // namespace vfix::devio
