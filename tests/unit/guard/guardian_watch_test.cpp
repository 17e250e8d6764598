// The guardian's watch (guard/guardian.hpp) and the engine's client
// (guard/guard_client.hpp) in one process, over a real socket pair, a real
// memfd and real UDP sockets: when it sends, what it sends, from where, and
// when it must not.
#include "guard/guard_client.hpp"
#include "guard/guard_protocol.hpp"
#include "guard/guardian.hpp"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>

namespace {

using namespace vfix::guard;

struct Udp {
  int fd = -1;
  uint16_t port = 0;
  Udp() {
    fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~Udp() { ::close(fd); }
  // Datagrams pending: their count, the last one's text and sender port.
  int drain(std::string* last = nullptr, uint16_t* from = nullptr) const {
    int n = 0;
    char buf[2048];
    sockaddr_in a{};
    socklen_t len = sizeof a;
    for (ssize_t r; (r = ::recvfrom(fd, buf, sizeof buf, MSG_DONTWAIT,
                                    reinterpret_cast<sockaddr*>(&a), &len)) >= 0;) {
      ++n;
      if (last) last->assign(buf, static_cast<std::size_t>(r));
      if (from) *from = ntohs(a.sin_port);
    }
    return n;
  }
};

// A guardian on its own thread, stepping until told to stop.
struct Watch {
  Guardian g{GuardianOptions{200'000, 3, nullptr}};
  std::atomic<bool> stop{false};
  std::thread t;
  explicit Watch(int connection) {
    g.add_session(connection);
    t = std::thread([this] {
      while (!stop.load()) g.step();
    });
  }
  ~Watch() {
    stop.store(true);
    t.join();
  }
};

// A client connected to a Watch over a socket pair (what spawn does, in
// one process).
struct Pair {
  int engine = -1, guardian = -1;
  Pair() {
    int fds[2];
    ::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds);
    engine = fds[0];
    guardian = fds[1];
  }
};

template <class F>
bool eventually(F f, double seconds = 5.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!f()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

TEST(GuardBlock, ASlotReadsBackWhatWasWrittenAndRefusesASecondWriter) {
  Block b;
  const char text[] = "{\"servo_ci\":{}}";
  ASSERT_TRUE(write_slot(b.slots[0], 0x7f000001u, 4242, text, sizeof text - 1));
  unsigned char out[kMaxDatagram];
  uint32_t address = 0;
  uint16_t port = 0;
  std::size_t n = 0;
  ASSERT_TRUE(read_slot(b.slots[0], address, port, out, n));
  EXPECT_EQ(address, 0x7f000001u);
  EXPECT_EQ(port, 4242);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), n), text);
  // A writer in the middle (odd version): the next writer is told busy,
  // the reader finds no consistent copy; nobody waits.
  b.slots[0].version.fetch_add(1);
  EXPECT_FALSE(write_slot(b.slots[0], 1, 2, text, 3));
  EXPECT_FALSE(read_slot(b.slots[0], address, port, out, n));
  b.slots[0].version.fetch_add(1);
  EXPECT_TRUE(write_slot(b.slots[0], 1, 2, text, 3));
  EXPECT_FALSE(write_slot(b.slots[0], 1, 2, text, kMaxDatagram + 1));
}

TEST(GuardianWatch, SendsTheSlotsDatagramFromTheDevicesSocketWhenTheBeatStops) {
  Pair p;
  Watch w(p.guardian);
  GuardClient c;
  std::string why;
  ASSERT_TRUE(c.adopt(p.engine, why)) << why;
  Udp device, hardware;
  // 50 ms: beats 1 ms apart never look silent, even on a loaded machine.
  const int slot = c.open_slot(device.fd, "arm", 0.050, why);
  ASSERT_GE(slot, 0) << why;
  const char zero[] = "zero";
  ASSERT_TRUE(c.arm(slot, 0x7f000001u, hardware.port, zero, 4));
  // Beating: nothing goes out.
  for (int i = 0; i < 50; ++i) {
    c.heartbeat()->store(monotonic_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(hardware.drain(), 0);
  EXPECT_EQ(c.trips()->load(), 0u);
  // Silent past the timeout: one burst, from the device's own port.
  ASSERT_TRUE(eventually([&] { return c.trips()->load() == 1; }));
  std::string got;
  uint16_t from = 0;
  ASSERT_TRUE(eventually([&] { return hardware.drain(&got, &from) > 0; }));
  EXPECT_EQ(got, "zero");
  EXPECT_EQ(from, device.port);
  // Once per silence: still silent, no second burst.
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_EQ(c.trips()->load(), 1u);
  // Beating again, then silent again: a second one.
  c.heartbeat()->store(monotonic_ns());
  ASSERT_TRUE(eventually([&] { return c.trips()->load() == 2; }));
  const Block* b = c.block();
  EXPECT_GE(b->trip_ns.load() - b->trip_beat_ns.load(), 50'000'000);
  c.close();
}

TEST(GuardianWatch, SendsNothingWhenTheLoopIsNotRunningOrTheSlotIsDisarmed) {
  Pair p;
  Watch w(p.guardian);
  GuardClient c;
  std::string why;
  ASSERT_TRUE(c.adopt(p.engine, why)) << why;
  Udp device, hardware;
  const int slot = c.open_slot(device.fd, "arm", 0.005, why);
  ASSERT_GE(slot, 0) << why;
  ASSERT_TRUE(c.arm(slot, 0x7f000001u, hardware.port, "z", 1));
  // beat 0: the loop has not started (or has sent its final zero).
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_EQ(c.trips()->load(), 0u);
  // Disarmed: a silence is none of its business.
  c.disarm(slot);
  c.heartbeat()->store(monotonic_ns());
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_EQ(c.trips()->load(), 0u);
  EXPECT_EQ(hardware.drain(), 0);
  c.close();
}

TEST(GuardianWatch, ADeathSendsAtOnceAndAgainAndAGoodbyeSendsNothing) {
  Udp device, hardware;
  {
    Pair p;
    Watch w(p.guardian);
    {
      GuardClient c;
      std::string why;
      ASSERT_TRUE(c.adopt(p.engine, why)) << why;
      const int slot = c.open_slot(device.fd, "arm", 10.0, why);
      ASSERT_GE(slot, 0) << why;
      ASSERT_TRUE(c.arm(slot, 0x7f000001u, hardware.port, "z", 1));
      c.heartbeat()->store(monotonic_ns());
      // A goodbye: disarmed, closing, the guardian lets go.
      c.close();
    }
    EXPECT_TRUE(eventually([&] { return w.g.sessions() == 0; }));
    EXPECT_EQ(hardware.drain(), 0);
  }
  {
    Pair p;
    Watch w(p.guardian);
    GuardClient c0;
    GuardClient* c = &c0;
    std::string why;
    ASSERT_TRUE(c->adopt(p.engine, why)) << why;
    const int slot = c->open_slot(device.fd, "arm", 10.0, why);
    ASSERT_GE(slot, 0) << why;
    ASSERT_TRUE(c->arm(slot, 0x7f000001u, hardware.port, "z", 1));
    c->heartbeat()->store(monotonic_ns());
    // The engine's end closes with no goodbye, as in a kill -9: long
    // before the 10 s timeout, a burst of 3, then 2 more bursts.
    ::shutdown(p.engine, SHUT_RDWR);
    int got = 0;
    ASSERT_TRUE(eventually([&] { return (got += hardware.drain()) >= 3; }, 2.0));
    EXPECT_TRUE(eventually([&] { return (got += hardware.drain()) >= 9; }, 2.0)) << got;
    EXPECT_TRUE(eventually([&] { return w.g.sessions() == 0; }));
  }
}

TEST(GuardianWatch, AMessageThatIsNotTheProtocolEndsTheSession) {
  Pair p;
  Watch w(p.guardian);
  const char junk[3] = {1, 2, 3};
  ASSERT_EQ(::send(p.engine, junk, sizeof junk, 0), 3);
  EXPECT_TRUE(eventually([&] { return w.g.sessions() == 0; }));
  ::close(p.engine);
}

}  // namespace
