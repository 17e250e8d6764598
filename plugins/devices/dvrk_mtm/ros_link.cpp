#include "ros_link.hpp"

#include "devio/ros1_init.hpp"

#include <vfix/abi.h>

#include <chrono>
#include <thread>

#if VFIX_HAVE_ROSCPP
#include <ros/callback_queue.h>
#include <ros/connection_manager.h>
#include <ros/master.h>
#include <ros/ros.h>
#include "devio/ros1_crtk_msgs.hpp"

#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/Joy.h>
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
#include <vector>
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
  // The receiver: subscriptions and the health check, on a queue of their
  // own so that the sender's 100 ms wait never delays a pedal.
  std::thread rx_thread;
  std::atomic<bool> rx_running{false};
  ros::CallbackQueue rx_queue;
  std::unique_ptr<ros::NodeHandle> rx_nh;
  ros::Publisher state_command;
  ros::Subscriber operating_state;
  std::vector<ros::Subscriber> buttons;
  std::mutex state_mutex;  // main-thread publishers of state_command (one message object)
  devio::crtk::StringStamped command;
  double health_interval = 0.01;

  // [main] Every publisher and subscriber gone (the threads are stopped).
  void shutdown() {
    buttons.clear();
    operating_state.shutdown();
    state_command.shutdown();
    wrench.shutdown();
    flag.shutdown();
    rx_nh.reset();
    nh.reset();
  }
};

namespace {

// The console's button topics, as dvrk-ros 2.2.1 (dvrk_robot/src/
// dvrk_console.cpp) bridges them: the console's own events under
// /<console>/, the foot pedals' digital inputs under /<footpedals>/.
struct ButtonTopic {
  bool console;  // else footpedals
  const char* name;
  uint32_t bit;
};
constexpr ButtonTopic kButtonTopics[] = {
    {true, "clutch", VFIX_BUTTON_CLUTCH},
    {true, "camera", VFIX_BUTTON_CAMERA},
    {true, "operator_present", VFIX_BUTTON_OPERATOR},
    {false, "coag", VFIX_BUTTON_COAG},
    {false, "bicoag", VFIX_BUTTON_BICOAG},
};

uint8_t state_code(const std::string& s) {
  if (s == "DISABLED") return 1;
  if (s == "ENABLED") return 2;
  if (s == "PAUSED") return 3;
  if (s == "FAULT") return 4;
  return 0;
}

}  // namespace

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
  arm_ = o.arm;
  console_ = o.console;
  footpedals_ = o.footpedals;
  force_ = o.force;
  lost_message_ = "dvrk_mtm: link 2 (ROS 1) lost: the master at " + uri +
                  " does not answer (the console's pedals and operator_present can no longer be "
                  "seen): zero force sent";
  lost_.store(false, std::memory_order_release);
  op_state_.store(0, std::memory_order_relaxed);
  buttons_level_.store(0, std::memory_order_relaxed);
  buttons_latch_.store(0, std::memory_order_relaxed);
  Impl& m = *impl_;
  m.health_interval = o.health_interval;
  try {
    m.nh = std::make_unique<ros::NodeHandle>("/" + o.arm);
    m.nh->setCallbackQueue(&m.queue);
    if (o.force) {
      ros::SubscriberStatusCallback on_connect = [](const ros::SingleSubscriberPublisher&) {
        nodelay_on_tcpros_sockets();
      };
      // Queue of one: a slow connection drops the older wrench, never the newest.
      m.wrench = m.nh->advertise<geometry_msgs::WrenchStamped>("body/servo_cf", 1, on_connect);
      m.flag = m.nh->advertise<std_msgs::Bool>("body/set_cf_orientation_absolute", 1, on_connect,
                                               ros::SubscriberStatusCallback(), ros::VoidConstPtr(), true);
    }
    m.rx_nh = std::make_unique<ros::NodeHandle>();
    m.rx_nh->setCallbackQueue(&m.rx_queue);
    if (o.state) {
      // On the receiver's queue, which always runs: its connect callback
      // sets TCP_NODELAY on the bridge's connection too (as the wrench's).
      const ros::SubscriberStatusCallback on_connect = [](const ros::SingleSubscriberPublisher&) {
        nodelay_on_tcpros_sockets();
      };
      m.state_command =
          m.rx_nh->advertise<devio::crtk::StringStamped>("/" + o.arm + "/state_command", 10, on_connect);
      // Every change, in order: a queue long enough for a burst of them.
      m.operating_state = m.rx_nh->subscribe<devio::crtk::OperatingState>(
          "/" + o.arm + "/operating_state", 20,
          [this](const devio::crtk::OperatingState::ConstPtr& msg) {
            const uint32_t packed = 0x80u | state_code(msg->state) | (msg->is_homed ? 0x08u : 0u) |
                                    (msg->is_busy ? 0x10u : 0u);
            op_state_.store(packed, std::memory_order_release);
            counters_.operating_states.fetch_add(1, std::memory_order_relaxed);
          },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    }
    m.buttons.clear();
    if (o.pedals) {
      for (const ButtonTopic& b : kButtonTopics) {
        const std::string topic = "/" + (b.console ? o.console : o.footpedals) + "/" + b.name;
        const uint32_t bit = b.bit;
        // cisst-ros's prmEventButton -> Joy: buttons = [1] pressed, [0]
        // released, [2] clicked (cisst_ros_bridge mtsCISSTToROS.cpp).
        m.buttons.push_back(m.rx_nh->subscribe<sensor_msgs::Joy>(
            topic, 20,
            [this, bit](const sensor_msgs::Joy::ConstPtr& j) {
              if (j->buttons.empty() || j->buttons[0] < 0 || j->buttons[0] > 2) {
                counters_.button_malformed.fetch_add(1, std::memory_order_relaxed);
                return;
              }
              counters_.button_events.fetch_add(1, std::memory_order_relaxed);
              switch (j->buttons[0]) {
                case 1:
                  buttons_latch_.fetch_or(bit, std::memory_order_acq_rel);
                  buttons_level_.fetch_or(bit, std::memory_order_acq_rel);
                  break;
                case 0: buttons_level_.fetch_and(~bit, std::memory_order_acq_rel); break;
                default: buttons_latch_.fetch_or(bit, std::memory_order_acq_rel); break;
              }
            },
            ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
      }
    }
  } catch (const std::exception& e) {
    error = std::string("cannot advertise or subscribe on ROS: ") + e.what();
    m.shutdown();
    return false;
  }
  topic_ = o.force ? m.wrench.getTopic() : std::string();
  m.command.header.frame_id = "";
  m.msg.header.frame_id = o.arm + "_base";
  m.absolute.data = true;
  if (o.force) m.flag.publish(m.absolute);
  m.flag_at = wall_s();
  m.streaming = false;
  m.posted_seen = posted_.load(std::memory_order_acquire);
  m.running.store(true, std::memory_order_release);
  m.rx_running.store(true, std::memory_order_release);
  open_.store(true, std::memory_order_release);
  if (o.force) m.thread = std::thread([this] { run(); });
  m.rx_thread = std::thread([this] { receive(); });
  return true;
}

void RosLink::close() {
  if (!open_.exchange(false, std::memory_order_acq_rel)) return;
  Impl& m = *impl_;
  m.running.store(false, std::memory_order_release);
  sem_post(&m.sem);
  if (m.thread.joinable()) m.thread.join();
  m.rx_running.store(false, std::memory_order_release);
  if (m.rx_thread.joinable()) m.rx_thread.join();
  // roscpp has no flush: give its poll thread time to write what the last
  // pass published before the publisher goes.
  if (wall_s() - m.published_at < 0.2) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  m.shutdown();
}

bool RosLink::send_state_command(const char* name) {
  if (!is_open() || !impl_->state_command) return false;
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  impl_->command.header.stamp = ros::Time::now();
  impl_->command.string = name;
  impl_->state_command.publish(impl_->command);
  counters_.state_commands.fetch_add(1, std::memory_order_relaxed);
  return true;
}

uint32_t RosLink::state_command_subscribers() const {
  return is_open() && impl_->state_command ? impl_->state_command.getNumSubscribers() : 0u;
}

RosOperatingState RosLink::operating_state() const noexcept {
  const uint32_t p = op_state_.load(std::memory_order_acquire);
  RosOperatingState s;
  s.have = (p & 0x80u) != 0;
  s.state = static_cast<uint8_t>(p & 0x07u);
  s.is_homed = (p & 0x08u) != 0;
  s.is_busy = (p & 0x10u) != 0;
  return s;
}

uint32_t RosLink::take_buttons() noexcept {
  const uint32_t latched = buttons_latch_.exchange(0, std::memory_order_acq_rel);
  return latched | buttons_level_.load(std::memory_order_acquire);
}

std::string RosLink::pedal_topics() const {
  std::string out;
  for (const ButtonTopic& b : kButtonTopics) {
    if (!out.empty()) out += ", ";
    out += "/" + (b.console ? console_ : footpedals_) + "/" + b.name;
  }
  return out;
}

// The receiver thread: the subscriptions' callbacks, and the master's
// health. ros::master::check() does not wait for the master (no retry):
// a master that is gone refuses the connection at once.
void RosLink::receive() {
  Impl& m = *impl_;
  double next_check = wall_s() + m.health_interval;
  while (m.rx_running.load(std::memory_order_acquire)) {
    m.rx_queue.callAvailable(ros::WallDuration(0.002));
    const double now = wall_s();
    if (now < next_check || lost_.load(std::memory_order_relaxed)) continue;
    next_check = now + m.health_interval;
    if (!ros::master::check()) lost_.store(true, std::memory_order_release);
  }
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
  if (!force_) return true;  // no wrench was ever published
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
  error = "this dvrk_mtm was built without ROS 1: install libroscpp-dev, libgeometry-msgs-dev, "
          "libstd-msgs-dev and libsensor-msgs-dev, reconfigure and rebuild";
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
bool RosLink::send_state_command(const char*) { return false; }
uint32_t RosLink::state_command_subscribers() const { return 0; }
RosOperatingState RosLink::operating_state() const noexcept { return {}; }
uint32_t RosLink::take_buttons() noexcept { return 0; }
std::string RosLink::pedal_topics() const { return {}; }
void RosLink::run() { (void)wall_s; }
void RosLink::receive() {}

#endif

}  // namespace vfix::dvrk
