// The device link on loopback: binding, the peer filter and the pinned
// port, oversize datagrams, replies to the last sender, the counters, and
// the kernel's drops (SO_RXQ_OVFL).
#include "devio/udp_link.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>

namespace vfix::devio {
namespace {

std::span<const std::byte> bytes(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

// Loopback delivery is immediate in practice; poll a little so a loaded
// machine does not fail the test.
UdpLink::Received receive_soon(UdpLink& link, std::span<std::byte> buf, std::size_t& n,
                               std::size_t spare = 0) {
  for (int i = 0; i < 2000; ++i) {
    const UdpLink::Received r = link.receive(buf, n, spare);
    if (r != UdpLink::Received::kNothing) return r;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return UdpLink::Received::kNothing;
}

TEST(UdpLink, RefusesANetworkAddressUnlessAllowed) {
  UdpLink link;
  std::string error;
  Endpoint any{0, 0};  // 0.0.0.0: every interface
  EXPECT_FALSE(link.open(any, false, error));
  EXPECT_NE(error.find("not a loopback address"), std::string::npos) << error;
  EXPECT_TRUE(link.open(any, true, error)) << error;
}

TEST(UdpLink, ParsesAddresses) {
  uint32_t a = 0;
  std::string error;
  ASSERT_TRUE(parse_address("localhost", a, error));
  EXPECT_EQ(a, 0x7f000001u);
  ASSERT_TRUE(parse_address("192.168.1.20", a, error));
  EXPECT_EQ(a, 0xc0a80114u);
  EXPECT_FALSE(parse_address("dvrk.lab", a, error));
  EXPECT_NE(error.find("'dvrk.lab' is not an IPv4 address"), std::string::npos) << error;
  EXPECT_FALSE(parse_address("1.2.3.4.5", a, error));
  EXPECT_FALSE(parse_address(std::string(100, '1'), a, error));
}

TEST(UdpLink, AcceptsOnlyThePeerAndRepliesToTheLastSender) {
  std::string error;
  UdpLink device, peer, stranger;
  ASSERT_TRUE(device.open(Endpoint{}, false, error)) << error;
  ASSERT_TRUE(peer.open(Endpoint{}, false, error)) << error;
  ASSERT_TRUE(stranger.open(Endpoint{}, false, error)) << error;
  device.set_peer(Endpoint{0x7f000001u, peer.local().port}, /*reply_to_sender=*/true);
  EXPECT_FALSE(device.send(bytes("early")));  // nobody has spoken yet

  std::array<std::byte, 64> buf{};
  std::size_t n = 0;
  ASSERT_TRUE(stranger.send_to(device.local(), bytes("intruder")));
  EXPECT_EQ(receive_soon(device, buf, n), UdpLink::Received::kRejected);
  EXPECT_EQ(device.counters().count_of(Reject::kForeignSender), 1u);

  ASSERT_TRUE(peer.send_to(device.local(), bytes("hello")));
  ASSERT_EQ(receive_soon(device, buf, n), UdpLink::Received::kDatagram);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(buf.data()), n), "hello");
  EXPECT_EQ(device.last_sender(), peer.local());

  ASSERT_TRUE(device.send(bytes("reply")));
  ASSERT_EQ(receive_soon(peer, buf, n), UdpLink::Received::kDatagram);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(buf.data()), n), "reply");
  EXPECT_EQ(device.counters().received.load(), 1u);
  EXPECT_EQ(device.counters().sent.load(), 1u);
}

TEST(UdpLink, CountsOversizeDatagramsAndKeepsTheSpareByte) {
  std::string error;
  UdpLink device, peer;
  ASSERT_TRUE(device.open(Endpoint{}, false, error)) << error;
  ASSERT_TRUE(peer.open(Endpoint{}, false, error)) << error;
  device.set_peer(Endpoint{0x7f000001u, 0});  // any port of the loopback host
  std::array<std::byte, 8> buf{};
  std::size_t n = 0;
  ASSERT_TRUE(peer.send_to(device.local(), bytes("12345678")));  // fills it: no room for a NUL
  EXPECT_EQ(receive_soon(device, buf, n, 1), UdpLink::Received::kRejected);
  ASSERT_TRUE(peer.send_to(device.local(), bytes(std::string(300, 'x'))));
  EXPECT_EQ(receive_soon(device, buf, n, 1), UdpLink::Received::kRejected);
  EXPECT_EQ(device.counters().count_of(Reject::kOversize), 2u);
  ASSERT_TRUE(peer.send_to(device.local(), bytes("1234567")));
  ASSERT_EQ(receive_soon(device, buf, n, 1), UdpLink::Received::kDatagram);
  EXPECT_EQ(n, 7u);
  EXPECT_EQ(device.receive(buf, n), UdpLink::Received::kNothing);

  vfix_device_link_stats s{};
  device.counters().store(s);
  EXPECT_EQ(s.rejected[VFIX_REJECT_OVERSIZE], 2u);
  EXPECT_EQ(s.received, 1u);
}


TEST(UdpLink, APinnedPortRefusesTheHostsOtherPortsAndNamesThem) {
  std::string error;
  UdpLink device, peer, other;
  ASSERT_TRUE(device.open(Endpoint{}, false, error)) << error;
  ASSERT_TRUE(peer.open(Endpoint{}, false, error)) << error;
  ASSERT_TRUE(other.open(Endpoint{}, false, error)) << error;
  device.set_peer(Endpoint{0x7f000001u, 0});  // any port: learning
  std::array<std::byte, 64> buf{};
  std::size_t n = 0;
  ASSERT_TRUE(other.send_to(device.local(), bytes("before the pin")));
  EXPECT_EQ(receive_soon(device, buf, n), UdpLink::Received::kDatagram);
  device.pin_port(peer.local().port);
  EXPECT_EQ(device.peer(), peer.local());
  ASSERT_TRUE(other.send_to(device.local(), bytes("after the pin")));
  EXPECT_EQ(receive_soon(device, buf, n), UdpLink::Received::kRejected);
  EXPECT_EQ(device.counters().count_of(Reject::kForeignSender), 1u);
  EXPECT_EQ(device.last_foreign(), other.local());
  ASSERT_TRUE(peer.send_to(device.local(), bytes("the peer")));
  EXPECT_EQ(receive_soon(device, buf, n), UdpLink::Received::kDatagram);
  EXPECT_EQ(device.last_sender(), peer.local());

  char text[24];
  EXPECT_EQ(format_endpoint(Endpoint{0xc0a80114u, 48055}, text, sizeof text), 18u);
  EXPECT_STREQ(text, "192.168.1.20:48055");
  EXPECT_EQ(format_endpoint(Endpoint{0, 0}, text, 5), 4u);  // truncated, terminated
  EXPECT_STREQ(text, "0.0.");
}

TEST(UdpLink, CountsWhatTheKernelDroppedBesideItsOwnRejects) {
  std::string error;
  UdpLink device, flood;
  ASSERT_TRUE(device.open(Endpoint{}, false, error)) << error;
  ASSERT_TRUE(flood.open(Endpoint{}, false, error)) << error;
  device.set_peer(Endpoint{0x7f000001u, 0});
  vfix_device_link_stats s{};
  device.counters().store(s);
  ASSERT_EQ(s.kernel_dropped, 0u) << "SO_RXQ_OVFL refused: the drops would not be counted";

  // Far more than the socket's receive buffer holds, none read meanwhile.
  const std::string datagram(400, 'x');
  uint64_t sent = 0;
  for (int i = 0; i < 5000; ++i) sent += flood.send_to(device.local(), bytes(datagram)) ? 1 : 0;
  std::array<std::byte, 512> buf{};
  std::size_t n = 0;
  // Everything that was queued is there now (loopback delivers within the
  // send); whatever the machine did meanwhile, the marker below ends it.
  while (device.receive(buf, n) == UdpLink::Received::kDatagram) {
  }
  // The drops after the last queued datagram come with the next one.
  ASSERT_TRUE(flood.send_to(device.local(), bytes("marker")));
  ++sent;
  while (receive_soon(device, buf, n) == UdpLink::Received::kDatagram &&
         std::string(reinterpret_cast<const char*>(buf.data()), n) != "marker") {
  }
  device.counters().store(s);
  EXPECT_GT(s.kernel_dropped, 0u);
  EXPECT_EQ(s.received + s.kernel_dropped, sent) << s.received << " read";
  EXPECT_EQ(s.rejected[VFIX_REJECT_FOREIGN_SENDER], 0u);
}

}  // namespace
}  // namespace vfix::devio
