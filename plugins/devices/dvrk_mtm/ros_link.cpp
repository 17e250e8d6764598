#include "ros_link.hpp"

#include "devio/ros1_init.hpp"

#include <chrono>
#include <thread>

#if VFIX_HAVE_ROSCPP
#include <ros/callback_queue.h>
#include <ros/connection_manager.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <geometry_msgs/WrenchStamped.h>
#include <std_msgs/Bool.h>

#include <dirent.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <semaphore.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#endif

namespace vfix::dvrk {

namespace {

double wall_s() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

#if VFIX_HAVE_ROSCPP

namespace {

// roscpp negotiates TCP_NODELAY from the subscriber's side only: a
// subscriber that does not ask for it (cisst-ros's mtsROSBridge takes no
// transport hints for its subscribers) gets Nagle, and
// Nagle behind a delayed ACK stalls a 1 kHz stream by tens of ms. The
// publisher's end of every accepted TCPROS connection of this process is a
// socket whose local port is roscpp's TCPROS port: set it there.
void nodelay_on_tcpros_sockets() {
  const uint32_t port = ros::ConnectionManager::instance()->getTCPPort();
  DIR* d = opendir("/proc/self/fd");
  if (d == nullptr) return;
  while (dirent* e = readdir(d)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0' || fd == dirfd(d)) continue;
    sockaddr_storage local{}, peer{};
    socklen_t n = sizeof local, m = sizeof peer;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&local), &n) != 0) continue;
    if (getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &m) != 0) continue;
    uint16_t p = 0;
    if (local.ss_family == AF_INET) p = ntohs(reinterpret_cast<sockaddr_in*>(&local)->sin_port);
    else if (local.ss_family == AF_INET6) p = ntohs(reinterpret_cast<sockaddr_in6*>(&local)->sin6_port);
    else continue;
    if (p != port) continue;
    int type = 0;
    socklen_t tl = sizeof type;
    if (getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_TYPE, &type, &tl) != 0 || type != SOCK_STREAM) continue;
    const int one = 1;
    setsockopt(static_cast<int>(fd), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  closedir(d);
}

}  // namespace

struct RosLink::Impl {
  sem_t sem{};
  bool sem_ok = false;
  std::thread thread;
  std::atomic<bool> running{false};
  // The publishers' connect callbacks run here, on the sender thread
  // (nobody spins the global queue in a plugin).
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Publisher wrench, flag;
  geometry_msgs::WrenchStamped msg;
  std_msgs::Bool absolute;
  double flag_at = -1e300, published_at = -1e300;
  bool streaming = false;
  uint64_t posted_seen = 0;
};

bool RosLink::available() noexcept { return true; }

RosLink::RosLink() : impl_(std::make_unique<Impl>()) {
  for (auto& f : slot_f_) f.store(0.0, std::memory_order_relaxed);
  impl_->sem_ok = sem_init(&impl_->sem, 0, 0) == 0;
}

RosLink::~RosLink() {
  close();
  if (impl_->sem_ok) sem_destroy(&impl_->sem);
}

bool RosLink::open(const RosLinkOptions& o, std::string& error) {
  if (is_open()) return true;
  if (!impl_->sem_ok) {
    error = "cannot create the sender's semaphore";
    return false;
  }
  std::string uri;
  if (!devio::ros1_ensure_init(o.master_uri, o.node_name, "vfix_dvrk_mtm", o.connect_timeout,
                               "start roscore (or the dVRK's ROS console) there, or set "
                               "ROS_MASTER_URI or ros_master",
                               uri, error)) {
    master_uri_ = uri;
    return false;
  }
  master_uri_ = uri;
  try {
    impl_->nh = std::make_unique<ros::NodeHandle>("/" + o.arm);
    impl_->nh->setCallbackQueue(&impl_->queue);
    ros::SubscriberStatusCallback on_connect = [](const ros::SingleSubscriberPublisher&) {
      nodelay_on_tcpros_sockets();
    };
    // Queue of one: a slow connection drops the older wrench, never the newest.
    impl_->wrench = impl_->nh->advertise<geometry_msgs::WrenchStamped>("body/servo_cf", 1, on_connect);
    impl_->flag = impl_->nh->advertise<std_msgs::Bool>("body/set_cf_orientation_absolute", 1, on_connect,
                                                       ros::SubscriberStatusCallback(), ros::VoidConstPtr(),
                                                       true);
  } catch (const std::exception& e) {
    error = std::string("cannot advertise on ROS: ") + e.what();
    impl_->nh.reset();
    return false;
  }
  topic_ = impl_->wrench.getTopic();
  impl_->msg.header.frame_id = o.arm + "_base";
  impl_->absolute.data = true;
  impl_->flag.publish(impl_->absolute);
  impl_->flag_at = wall_s();
  impl_->streaming = false;
  impl_->posted_seen = posted_.load(std::memory_order_acquire);
  impl_->running.store(true, std::memory_order_release);
  open_.store(true, std::memory_order_release);
  impl_->thread = std::thread([this] { run(); });
  return true;
}

void RosLink::close() {
  if (!open_.exchange(false, std::memory_order_acq_rel)) return;
  impl_->running.store(false, std::memory_order_release);
  sem_post(&impl_->sem);
  if (impl_->thread.joinable()) impl_->thread.join();
  // roscpp has no flush: give its poll thread time to write what the last
  // pass published before the publisher goes.
  if (wall_s() - impl_->published_at < 0.2) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  impl_->wrench.shutdown();
  impl_->flag.shutdown();
  impl_->nh.reset();
}

// A seqlock without fences (TSan has no model of them, and GCC refuses
// atomic_thread_fence under -fsanitize=thread), as sdk::Params' vectors:
// the data are stored with release and loaded with acquire, so a reader
// that sees any value of a write also sees that write's opening increment
// when it re-reads seq_, and a reader that sees a write's closing seq_ sees
// its data.
void RosLink::write_slot(bool wrench, const double* f) noexcept {
  const uint64_t t = tickets_.fetch_add(1, std::memory_order_acq_rel) + 1;
  const uint64_t s = seq_.fetch_add(1, std::memory_order_acq_rel);  // odd: writing
  slot_ticket_.store(t, std::memory_order_release);
  slot_wrench_.store(wrench, std::memory_order_release);
  for (int i = 0; i < 3; ++i) slot_f_[i].store(f[i], std::memory_order_release);
  seq_.store(s + 2, std::memory_order_release);
}

bool RosLink::read_slot(Slot& out) const noexcept {
  for (int tries = 0; tries < 1000; ++tries) {
    const uint64_t s1 = seq_.load(std::memory_order_acquire);
    if ((s1 & 1u) != 0) continue;
    out.ticket = slot_ticket_.load(std::memory_order_acquire);
    out.wrench = slot_wrench_.load(std::memory_order_acquire);
    for (int i = 0; i < 3; ++i) out.f[i] = slot_f_[i].load(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) == s1) return true;
  }
  return false;
}

void RosLink::wake() noexcept {
  if (open_.load(std::memory_order_acquire)) sem_post(&impl_->sem);
}

void RosLink::post(const double f_W[3]) noexcept {
  write_slot(true, f_W);
  posted_.fetch_add(1, std::memory_order_acq_rel);
  wake();
}

void RosLink::withdraw() noexcept {
  const double zero[3] = {0, 0, 0};
  write_slot(false, zero);
}

void RosLink::post_zero() noexcept {
  const uint64_t t = tickets_.fetch_add(1, std::memory_order_acq_rel) + 1;
  uint64_t z = zero_ticket_.load(std::memory_order_acquire);
  while (z < t && !zero_ticket_.compare_exchange_weak(z, t, std::memory_order_acq_rel)) {
  }
  posted_.fetch_add(1, std::memory_order_acq_rel);
  wake();
}

bool RosLink::zero_and_wait(double timeout) noexcept {
  if (!is_open()) return false;
  post_zero();
  const uint64_t want = zero_ticket_.load(std::memory_order_acquire);
  const double until = wall_s() + timeout;
  while (published_.load(std::memory_order_acquire) < want) {
    if (wall_s() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

void RosLink::run() {
  Impl& m = *impl_;
  auto publish = [&](const double* f) {
    const uint32_t subs = m.wrench.getNumSubscribers();
    subscribers_.store(subs, std::memory_order_relaxed);
    m.msg.header.stamp = ros::Time::now();
    m.msg.wrench.force.x = f[0];
    m.msg.wrench.force.y = f[1];
    m.msg.wrench.force.z = f[2];
    m.msg.wrench.torque.x = m.msg.wrench.torque.y = m.msg.wrench.torque.z = 0.0;
    m.wrench.publish(m.msg);
    m.published_at = wall_s();
    (subs > 0 ? counters_.sent : counters_.dropped).fetch_add(1, std::memory_order_relaxed);
  };
  bool last = false;
  while (true) {
    if (!m.running.load(std::memory_order_acquire)) last = true;
    if (!last) {
      timespec ts{};
      clock_gettime(CLOCK_REALTIME, &ts);
      ts.tv_nsec += 100'000'000;
      if (ts.tv_nsec >= 1'000'000'000) {
        ts.tv_sec += 1;
        ts.tv_nsec -= 1'000'000'000;
      }
      while (sem_timedwait(&m.sem, &ts) != 0 && errno == EINTR) {
      }
      while (sem_trywait(&m.sem) == 0) {
      }
    }
    m.queue.callAvailable(ros::WallDuration(0));
    subscribers_.store(m.wrench.getNumSubscribers(), std::memory_order_relaxed);
    Slot s;
    const bool have_slot = read_slot(s);
    const uint64_t z = zero_ticket_.load(std::memory_order_acquire);
    const uint64_t newest = std::max(have_slot ? s.ticket : 0, z);
    const double now = wall_s();
    if (newest > published_.load(std::memory_order_acquire)) {
      const uint64_t posted = posted_.load(std::memory_order_acquire);
      uint64_t fresh = posted - m.posted_seen;
      m.posted_seen = posted;
      const double zero[3] = {0, 0, 0};
      if (z >= (have_slot ? s.ticket : 0)) {
        publish(zero);
        counters_.zeros.fetch_add(1, std::memory_order_relaxed);
        m.streaming = false;
        if (fresh > 0) --fresh;
      } else if (s.wrench) {
        // The arm's flag may have been changed by another client while
        // vfix was not streaming: set it again before the first wrench.
        if (!m.streaming) {
          m.flag.publish(m.absolute);
          m.flag_at = now;
        }
        publish(s.f);
        m.streaming = true;
        if (fresh > 0) --fresh;
      } else {
        m.streaming = false;
      }
      counters_.dropped.fetch_add(fresh, std::memory_order_relaxed);
      published_.store(newest, std::memory_order_release);
    }
    if (m.streaming && now - m.flag_at > 1.0) {
      m.flag.publish(m.absolute);
      m.flag_at = now;
    }
    if (last) break;
  }
}

#else  // no roscpp in this build

struct RosLink::Impl {};
bool RosLink::available() noexcept { return false; }
RosLink::RosLink() = default;
RosLink::~RosLink() = default;
bool RosLink::open(const RosLinkOptions&, std::string& error) {
  error = "this dvrk_mtm was built without roscpp: install libroscpp-dev, libgeometry-msgs-dev and "
          "libstd-msgs-dev, reconfigure and rebuild (or use force_link \"servo_ci\")";
  return false;
}
void RosLink::close() {}
void RosLink::write_slot(bool, const double*) noexcept {}
bool RosLink::read_slot(Slot&) const noexcept { return false; }
void RosLink::wake() noexcept {}
void RosLink::post(const double*) noexcept {}
void RosLink::withdraw() noexcept {}
void RosLink::post_zero() noexcept {}
bool RosLink::zero_and_wait(double) noexcept { return false; }
void RosLink::run() { (void)wall_s; }

#endif

}  // namespace vfix::dvrk
