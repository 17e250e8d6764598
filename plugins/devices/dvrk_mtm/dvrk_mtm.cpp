// dvrk_mtm: a dVRK master tool manipulator (MTM) over the sawSocketStreamer
// (link 1: UDP JSON, see docs/devices.md). It reads measured_cp,
// measured_cv and operating_state, and sends the
// renderer's fixture element as servo_ci, so that the dVRK renders it in
// its own 1.5 kHz loop; what one impedance cannot express goes out as a
// constant-force servo_ci updated every tick (the force stream over link
// 1: servo_cf's JSON is empty in cisst), or, with force_link "ros", as
// WrenchStamped on /<arm>/body/servo_cf over ROS 1 (link 2, ros_link.hpp).
// Zero on stop, on error, on either watchdog, and whenever the engine
// sends no command: a zero impedance on link 1, and a zero wrench on link
// 2 when it carried the last force (on the dVRK the last command kind wins,
// so whatever was commanded last must be zeroed).
//
// A stock streamer can neither enable the arm (state_command arrives as
// '') nor tell a pedal's press from its release ({"Button":null}): link 1
// sends no state_command, activate waits for the operator's Power On and
// Home at the dVRK console, and a button event changes no pedal. Both
// come over the dVRK's ROS 1 bridge instead with enable_link and
// pedal_link "ros" (ros_link.hpp).
#include "dvrk_mtm_check.hpp"
#include "ros_link.hpp"
#include "streamer_link.hpp"

#include "devio/cartesian_impedance.hpp"
#include "devio/streamer_json_writer.hpp"
#include "devio/write_watchdog.hpp"

#include <vfix/sdk.hpp>

#include <atomic>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

namespace {

namespace sdk = vfix::sdk;
namespace devio = vfix::devio;
using vfix::Vec3;

int64_t steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class DvrkMtm final : public sdk::Device {
 public:
  static constexpr const char* kName = "dvrk_mtm";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "A dVRK MTM through the sawSocketStreamer: fixture elements rendered by the arm as servo_ci.";
  static constexpr auto kParams = sdk::schema(
      sdk::text("arm", "MTMR", "The arm's name in the dVRK console (MTML, MTMR)."),
      sdk::text("host", "127.0.0.1", "The streamer's address: the only sender accepted."),
      // The real streamer sends from an ephemeral port: 0 learns it, and a
      // fixed one (an emulator's --port) makes sure which one is commanded.
      sdk::integer("host_port", 0, 0, 65535,
                   "The streamer's own port, if fixed; 0: the sender of the first valid measured_cp. "
                   "The link never follows another sender."),
      sdk::boolean("pedal_streamers", true,
                   "Pedal events (and only those) are taken from other ports of host too: the "
                   "console's pedal streamers.", 0),
      // The arm's clock runs at ours: a sample leads our clock by what the
      // first ones did, less transit. 1 s is far beyond any jitter, and a
      // far-future Timestamp (1e9) beyond it cannot lock the streamer out.
      sdk::real("max_timestamp_jump", "s", 1.0, 0.01, 3600,
                "A measured_cp whose Timestamp leads this machine's clock by more than this beyond "
                "what earlier ones did is refused.", 0),
      // The dVRK's example streamer configs send MTML to 48054, MTMR to 48055.
      sdk::integer("port", 48055, 1, 65535, "Local UDP port vfix listens on (the streamer's \"port\")."),
      sdk::text("listen", "127.0.0.1",
                "Local address to listen on; a non-loopback one opens the link to the network."),
      // The dVRK's own PC-FPGA watchdog is 30 ms.
      sdk::real("watchdog", "s", 0.030, 0.002, 1.0,
                "Silence of the streamer, or of the engine's writes, after which zero force is sent.", 0),
      // The MTM's motors give a few newtons at the handle; 5 N is what the
      // simulated master declares too.
      sdk::real("max_force", "N", 5, 0, 15, "Limit on the force vfix asks of the arm.", 0),
      sdk::real("exact_headroom", "", 0.8, 0.1, 1.0,
                "The element goes out as is while its force stays within this fraction of max_force."),
      sdk::real("send_interval", "s", 0.001, 0, 0.1,
                "servo_ci is sent when it changed, at most this often (zero force: at once)."),
      // A change lost on the way would otherwise stay lost: the same
      // impedance goes out again at this interval.
      sdk::real("resend_interval", "s", 0.02, 0.001, 1.0,
                "An unchanged servo_ci is sent again this often (UDP may lose one)."),
      sdk::real("connect_timeout", "s", 2.0, 0.05, 60, "configure waits this long for measured_cp.", 0),
      sdk::real("enable_timeout", "s", 15.0, 0.05, 120,
                "activate waits this long for ENABLED and homed.", 0),
      sdk::boolean("home", true,
                   "activate waits for an arm that is not homed to be homed (false: refuses it at once).", 0),
      sdk::integer("zero_repeats", 3, 1, 20, "Zero impedance is sent this many times on stop (UDP may lose one)."),
      sdk::text("force_link", "servo_ci",
                "Where the force stream goes: \"servo_ci\" (link 1, a constant-force impedance) or \"ros\" "
                "(link 2, WrenchStamped on /<arm>/body/servo_cf through the dVRK's ROS 1 bridge)."),
      sdk::text("ros_master", "", "Any ROS link: the master's URI (\"\": ROS_MASTER_URI)."),
      sdk::text("ros_node", "", "Any ROS link: the node's name (\"\": vfix_dvrk_mtm, anonymous)."),
      // A stock sawSocketStreamer cannot carry state_command (cisst reads
      // no JSON into a std::string: the arm gets ''): vfix can enable and
      // home the arm only over the dVRK's ROS bridge.
      sdk::text("enable_link", "console",
                "Who enables and homes the arm: \"console\" (the operator, in the dVRK console; "
                "activate waits for it) or \"ros\" (vfix, on /<arm>/state_command over ROS 1)."),
      // cisst's prmEventButton has no JSON: the streamer sends
      // {"Button":null} for a press and a release alike.
      sdk::text("pedal_link", "none",
                "Where the console's pedals and buttons come from: \"none\" (a stock streamer "
                "carries none) or \"ros\" (the console's sensor_msgs/Joy topics over ROS 1)."),
      sdk::text("ros_console", "console",
                "pedal_link ros: the namespace of the console's clutch, camera and "
                "operator_present topics (dVRK 2.2: console)."),
      sdk::text("ros_footpedals", "footpedals",
                "pedal_link ros: the namespace of the coag and bicoag pedal topics."));
  static constexpr uint32_t kArm = sdk::index_of(kParams, "arm");
  static constexpr uint32_t kHost = sdk::index_of(kParams, "host");
  static constexpr uint32_t kHostPort = sdk::index_of(kParams, "host_port");
  static constexpr uint32_t kPedalStreamers = sdk::index_of(kParams, "pedal_streamers");
  static constexpr uint32_t kMaxStampJump = sdk::index_of(kParams, "max_timestamp_jump");
  static constexpr uint32_t kPort = sdk::index_of(kParams, "port");
  static constexpr uint32_t kListen = sdk::index_of(kParams, "listen");
  static constexpr uint32_t kWatchdog = sdk::index_of(kParams, "watchdog");
  static constexpr uint32_t kMaxForce = sdk::index_of(kParams, "max_force");
  static constexpr uint32_t kHeadroom = sdk::index_of(kParams, "exact_headroom");
  static constexpr uint32_t kSendInterval = sdk::index_of(kParams, "send_interval");
  static constexpr uint32_t kResendInterval = sdk::index_of(kParams, "resend_interval");
  static constexpr uint32_t kConnectTimeout = sdk::index_of(kParams, "connect_timeout");
  static constexpr uint32_t kEnableTimeout = sdk::index_of(kParams, "enable_timeout");
  static constexpr uint32_t kHome = sdk::index_of(kParams, "home");
  static constexpr uint32_t kZeroRepeats = sdk::index_of(kParams, "zero_repeats");
  static constexpr uint32_t kForceLink = sdk::index_of(kParams, "force_link");
  static constexpr uint32_t kRosMaster = sdk::index_of(kParams, "ros_master");
  static constexpr uint32_t kRosNode = sdk::index_of(kParams, "ros_node");
  static constexpr uint32_t kEnableLink = sdk::index_of(kParams, "enable_link");
  static constexpr uint32_t kPedalLink = sdk::index_of(kParams, "pedal_link");
  static constexpr uint32_t kRosConsole = sdk::index_of(kParams, "ros_console");
  static constexpr uint32_t kRosFootpedals = sdk::index_of(kParams, "ros_footpedals");
  // "vfix.device-check/1": a script whose pedal rules could never fire on
  // this pedal_link is refused when it is compiled (dvrk_mtm_check.cpp).
  static bool check_scene(const sdk::Params& p, uint32_t buttons_used, std::string& why) {
    return vfix::dvrk::check_pedals(p.string(kPedalLink), buttons_used, why);
  }
  // After link 2 stops carrying the force, a wrench already on its way may
  // land after link 1's servo_ci: the impedance goes out every
  // send_interval for this long.
  static constexpr double kSettle = 0.05;  // s

  // Datagrams one read() takes at most: a few periods' worth of the
  // streamer's three read-commands, so that a burst cannot stretch a tick.
  static constexpr uint32_t kMaxDatagramsPerRead = 32;
  // configure listens this long past the first measured_cp for a second
  // streamer (10 periods of the dVRK examples' 0.01 s) before it pins.
  static constexpr double kPinSettle = 0.1;  // s

  explicit DvrkMtm(const sdk::Context& ctx) : Device(ctx) {
    std::string error;
    if (!devio::parse_address(params().string(kHost), streamer_address_, error))
      throw sdk::Error("dvrk_mtm: host: " + error);
    uint32_t listen = 0;
    if (!devio::parse_address(params().string(kListen), listen, error))
      throw sdk::Error("dvrk_mtm: listen: " + error);
    listen_ = devio::Endpoint{listen, static_cast<uint16_t>(params().number(kPort))};
    if (!devio::Endpoint{streamer_address_, 0}.is_loopback() && listen_.is_loopback())
      throw sdk::Error("dvrk_mtm: host " + params().string(kHost) +
                       " is on the network but listen is loopback: name the local address to listen on");
    const std::string& fl = params().string(kForceLink);
    if (fl != "servo_ci" && fl != "ros")
      throw sdk::Error("dvrk_mtm: force_link: '" + fl + "': expected \"servo_ci\" or \"ros\"");
    use_ros_ = fl == "ros";
    const std::string& el = params().string(kEnableLink);
    if (el != "console" && el != "ros")
      throw sdk::Error("dvrk_mtm: enable_link: '" + el + "': expected \"console\" or \"ros\"");
    ros_enable_ = el == "ros";
    const std::string& pl = params().string(kPedalLink);
    if (pl != vfix::dvrk::kPedalLinkNone && pl != vfix::dvrk::kPedalLinkRos)
      throw sdk::Error("dvrk_mtm: pedal_link: '" + pl + "': expected \"none\" or \"ros\"");
    ros_pedals_ = pl == "ros";
    for (uint32_t k : {kRosConsole, kRosFootpedals})
      if (!ros_name_ok(params().string(k)))
        throw sdk::Error(std::string("dvrk_mtm: ") + (k == kRosConsole ? "ros_console" : "ros_footpedals") +
                         ": '" + params().string(k) + "': expected a ROS name (letters, digits, _ and /)");
    // The arm names its ROS namespace (/MTMR/...) and its guardian slot.
    if (!ros_name_ok(params().string(kArm)))
      throw sdk::Error("dvrk_mtm: arm: '" + params().string(kArm) +
                       "': expected the arm's name in the console (MTML, MTMR: letters, digits, _)");
    if (const std::string& node = params().string(kRosNode); !node.empty() && !ros_name_ok(node))
      throw sdk::Error("dvrk_mtm: ros_node: '" + node +
                       "': expected a ROS name (letters, digits, _ and /), or \"\" for the default");
    if (const std::string& uri = params().string(kRosMaster);
        !uri.empty() && uri.rfind("http://", 0) != 0)
      throw sdk::Error("dvrk_mtm: ros_master: '" + uri +
                       "': expected a ROS master URI (http://HOST:PORT), or \"\" for ROS_MASTER_URI");
    const char* which = use_ros_ ? "force_link" : ros_enable_ ? "enable_link" : "pedal_link";
    if ((use_ros_ || ros_enable_ || ros_pedals_) && !vfix::dvrk::RosLink::available())
      throw sdk::Error(std::string("dvrk_mtm: ") + which +
                       " \"ros\": this dvrk_mtm was built without ROS 1 (install libroscpp-dev, "
                       "libgeometry-msgs-dev, libstd-msgs-dev and libsensor-msgs-dev and rebuild)");
  }

  ~DvrkMtm() override {
    write_watchdog_.stop();
    if (configured_) send_zero_repeated();
    guard_.close();
    ros_.close();
    link_.close();
  }

  void configure() override {
    std::string error;
    // The script named a non-loopback address: that is the permission.
    vfix::dvrk::StreamerLinkOptions lo;
    lo.listen = listen_;
    lo.allow_network = !listen_.is_loopback();
    lo.streamer_address = streamer_address_;
    lo.streamer_port = static_cast<uint16_t>(params().number(kHostPort));
    lo.pedal_streamers = params().flag(kPedalStreamers);
    lo.max_timestamp_jump = params().number(kMaxStampJump);
    if (!link_.open(lo, error)) throw sdk::Error("dvrk_mtm: " + error);
    const double timeout = params().number(kConnectTimeout);
    link_.take();
    bool got = wait_for([&] { return link_.state().has_cp; }, timeout);
    // A pin learnt from the first speaker is only as good as the first
    // speaker: two streamers of this arm (a stale emulator, a second
    // console) are refused here rather than guessed between.
    const bool learnt = lo.streamer_port == 0;
    if (got && learnt) wait_for([&] { return link_.second_streamer_heard(); }, kPinSettle);
    const bool two = learnt && link_.second_streamer_heard();
    const devio::Endpoint pin = link_.pin(), second = link_.second_streamer();
    link_.give();
    if (got && two) {
      link_.close();
      throw sdk::Error("dvrk_mtm: two streamers send measured_cp to " + devio::to_string(listen_) +
                       ": " + devio::to_string(pin) + " and " + devio::to_string(second) +
                       "; stop the one that is not the arm's, or set host_port to the arm's "
                       "streamer's port");
    }
    if (!got) {
      link_.close();
      throw sdk::Error("dvrk_mtm: no measured_cp from the streamer at " + params().string(kHost) +
                       " on " + devio::to_string(listen_) + " within " + std::to_string(timeout) +
                       " s: check that its config sends to this address and port (\"ip\", \"port\") "
                       "and lists measured_cp in its read-commands, and that the component-manager file "
                       "connects it to the arm's \"Arm\" interface (dVRK 2.0 and later; \"Robot\" "
                       "before 2020)");
    }
    if (use_ros_ || ros_enable_ || ros_pedals_) {
      vfix::dvrk::RosLinkOptions o;
      o.arm = params().string(kArm);
      o.master_uri = params().string(kRosMaster);
      o.node_name = params().string(kRosNode);
      o.connect_timeout = timeout;
      o.force = use_ros_;
      o.state = ros_enable_;
      o.pedals = ros_pedals_;
      o.console = params().string(kRosConsole);
      o.footpedals = params().string(kRosFootpedals);
      // Three asks per watchdog: the loss is seen well within it.
      o.health_interval = params().number(kWatchdog) / 3;
      if (!ros_.open(o, error)) {
        link_.close();
        std::string who;
        for (const char* n : {use_ros_ ? "force_link" : "", ros_enable_ ? "enable_link" : "",
                              ros_pedals_ ? "pedal_link" : ""})
          if (*n != '\0') who += std::string(who.empty() ? "" : ", ") + n + " \"ros\"";
        throw sdk::Error("dvrk_mtm: link 2 (ROS 1, for " + who + "): " + error);
      }
      ros_lost_seen_ = false;
      std::string what;
      if (use_ros_) what += "the force stream as WrenchStamped on " + ros_.topic();
      if (ros_enable_) what += std::string(what.empty() ? "" : "; ") + "enable and home on " + ros_.state_topic();
      if (ros_pedals_) what += std::string(what.empty() ? "" : "; ") + "pedals from " + ros_.pedal_topics();
      sdk::log(host(), VFIX_LOG_INFO,
               ("dvrk_mtm: link 2 (ROS master " + ros_.master_uri() + "): " + what).c_str());
    }
    sdk::log(host(), VFIX_LOG_INFO,
             ("dvrk_mtm: link 1 pinned to the streamer at " + devio::to_string(pin) +
              (lo.streamer_port != 0 ? " (host_port)" : " (the first measured_cp)") +
              ": no other sender is followed")
                 .c_str());
    open_guard();
    configured_ = true;
    // Armed while a non-zero command is out: after a zero (the loop's
    // final one, on stop) the arm is safe and a silence is no fault.
    write_watchdog_.start(
        params().number(kWatchdog), [this] { on_write_silence(); },
        [this] {
          return lifecycle() == sdk::Lifecycle::kActive &&
                 commanding_.load(std::memory_order_acquire);
        });
  }

  // Undo configure (ABI 2): also what on_error ends with after a FAULT, so
  // that the next configure opens the links afresh.
  void cleanup() override {
    write_watchdog_.stop();
    if (configured_) send_zero_repeated();
    configured_ = false;
    guard_.close();
    ros_.close();
    link_.close();
  }

  void activate() override {
    const double timeout = params().number(kEnableTimeout);
    link_.take();
    std::string why;
    const bool ok = ros_enable_ ? enable_over_ros(timeout, why) : enable(timeout, why);
    link_.give();
    if (!ok) throw sdk::Error("dvrk_mtm: cannot activate " + params().string(kArm) + ": " + why);
    // The arm may hold an impedance from an earlier client: start from zero.
    send_zero_repeated();
    epoch_.fetch_add(1, std::memory_order_acq_rel);
    write_watchdog_.forget();
    restart_cp_clock_.store(true, std::memory_order_release);
    guard_armed_.store(0, std::memory_order_relaxed);
    arm_guard();
  }

  void deactivate() override {
    // The glue has already refused further writes.
    epoch_.fetch_add(1, std::memory_order_acq_rel);
    write_watchdog_.forget();
    send_zero_repeated();
    // The arm is at zero and nothing follows: nothing for the guardian.
    guard_.disarm();
    note_repeats();
    guard_armed_.store(0, std::memory_order_relaxed);
  }

  vfix_rw_status read(double t, vfix_device_state& out) override {
    if (!std::isfinite(t)) return VFIX_RW_ERROR;
    if (link_.try_take()) {
      if (silent_) link_.accept_any_timestamp();
      const uint32_t fresh = link_.drain(kMaxDatagramsPerRead);
      last_ = copy_state();
      link_.give();
      // A measured_cp taken on the main thread (configure, activate) has
      // no engine time: it counts from now, as does a new activation.
      const bool restart = restart_cp_clock_.exchange(false, std::memory_order_acq_rel);
      if (fresh > 0 || ((restart || !have_t_cp_) && last_.has_cp)) {
        t_cp_ = t;
        have_t_cp_ = true;
      }
    }
    log_rejects();
    silence_watchdog(t);
    if (lifecycle() == sdk::Lifecycle::kActive) arm_guard();
    out_state(out);
    if (ros_pedals_) out.buttons |= ros_.take_buttons();
    if (ros_.is_open() && ros_.lost()) return ros_lost();
    return VFIX_RW_OK;
  }

  vfix_rw_status write(double t, const vfix_device_command& cmd) override {
    write_watchdog_.note_write();
    // An older host's command stops before ci[]: it may still send forces.
    constexpr std::size_t kForceEnd = offsetof(vfix_device_command, f_T_W) + sizeof(vfix_device_command::f_T_W);
    constexpr std::size_t kCiEnd = offsetof(vfix_device_command, ci) + sizeof(vfix_device_command::ci);
    if (cmd.struct_size < kForceEnd || (cmd.mode == VFIX_CMD_SERVO_CI && cmd.struct_size < kCiEnd)) {
      if (ros_live_.load(std::memory_order_relaxed)) leave_ros(t, zero_choice());
      send_choice(t, zero_choice(), true);
      return VFIX_RW_ERROR;
    }
    // The streamer is silent: the arm has been zeroed; nothing goes out
    // until it speaks again (a stale command must not come back with it).
    if (silent_) return VFIX_RW_OK;
    const devio::CiChoice c =
        devio::choose_impedance(cmd, vfix::as_vec3(last_.p), vfix::as_vec3(last_.v),
                                params().number(kMaxForce), params().number(kHeadroom));
    if (c.fallback) {
      fallbacks_.fetch_add(1, std::memory_order_relaxed);
      if (!fallback_logged_) {
        fallback_logged_ = true;
        sdk::log(host(), VFIX_LOG_WARN,
                 use_ros_ ? "dvrk_mtm: the command is not one element within the force headroom: "
                            "streaming the engine's force on ROS body/servo_cf instead (counted in fallbacks)"
                          : "dvrk_mtm: the command is not one element within the force headroom: "
                            "streaming the engine's force as a constant-force servo_ci instead (counted in fallbacks)");
      }
    }
    if (use_ros_ && c.kind == devio::CiKind::kStream) {
      stream_on_ros(c);
    } else {
      if (ros_live_.load(std::memory_order_relaxed)) leave_ros(t, c);
      send_choice(t, c, false);
    }
    return c.refused ? VFIX_RW_ERROR : VFIX_RW_OK;
  }

  vfix_device_info info() const override {
    vfix_device_info i{};
    i.struct_size = sizeof(i);
    i.role = VFIX_ROLE_MASTER;
    i.command_modes = VFIX_CMD_SERVO_CI | VFIX_CMD_SERVO_CF;
    i.max_force = params().number(kMaxForce);
    i.watchdog = params().number(kWatchdog);
    return i;
  }

  bool link_stats(vfix_device_link_stats& out) const override {
    link_.counters().store(out);
    const vfix::dvrk::RosLinkCounters& rc = ros_.counters();
    // Link 2's messages count with link 1's datagrams: wrenches and state
    // commands sent; operating states and button events received; a Joy
    // without a valid buttons[0] refused as malformed.
    out.sent += rc.sent.load(std::memory_order_relaxed) + rc.state_commands.load(std::memory_order_relaxed);
    out.send_dropped += rc.dropped.load(std::memory_order_relaxed);
    out.received += rc.operating_states.load(std::memory_order_relaxed) +
                    rc.button_events.load(std::memory_order_relaxed);
    out.rejected[VFIX_REJECT_MALFORMED] += rc.button_malformed.load(std::memory_order_relaxed);
    out.silent_trips = silent_trips_.load(std::memory_order_relaxed);
    out.fallbacks = fallbacks_.load(std::memory_order_relaxed);
    out.last_force = last_force_.load(std::memory_order_relaxed);
    return true;
  }

 private:
  struct dvrk_state_copy : vfix::dvrk::ArmState {};

  dvrk_state_copy copy_state() const noexcept {
    dvrk_state_copy c;
    static_cast<vfix::dvrk::ArmState&>(c) = link_.state();
    return c;
  }

  template <class Done>
  bool wait_for(Done done, double timeout) {
    const int64_t until = steady_ns() + static_cast<int64_t>(timeout * 1e9);
    while (true) {
      link_.drain(kMaxDatagramsPerRead);
      log_rejects();
      if (done()) return true;
      if (steady_ns() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  // [main, token held] The arm ENABLED, homed and not busy within the
  // timeout, or false with the reason. Link 1 cannot enable it: a stock
  // sawSocketStreamer delivers a state_command as '' (cisst reads no JSON
  // into a std::string), so the operator does it at the dVRK console
  // (wait_for_console). A link that can carry state_command (ROS 1,
  // enable_link "ros") gets its own branch here.
  bool enable(double timeout, std::string& why) {
    // Whatever queued while nobody read (a recovery after a fault: the
    // socket holds the arm's states since then) first, so that the state
    // judged is the arm's now, not a FAULT it has since left. A socket's
    // buffer holds far fewer datagrams than this.
    link_.drain(4096);
    return wait_for_console(timeout, why);
  }

  // [main] At the session's end: the stale-sequence refusals, told for
  // what they normally are, so that a lab reading the report does not
  // take a healthy link's repeats for a fault.
  void note_repeats() {
    const uint64_t stale = link_.counters().count_of(devio::Reject::kSequence);
    const uint64_t received = link_.counters().received.load(std::memory_order_relaxed);
    if (stale == 0) return;
    char line[320];
    std::snprintf(line, sizeof line,
                  "dvrk_mtm: %llu measured_cp refused as repeated or stale of %llu datagrams received "
                  "(%.2f per thousand; normal: a few per thousand, the stock streamer re-sends an unchanged "
                  "sample under load)",
                  static_cast<unsigned long long>(stale), static_cast<unsigned long long>(received),
                  received > 0 ? 1000.0 * static_cast<double>(stale) / static_cast<double>(received) : 0.0);
    sdk::log(host(), VFIX_LOG_INFO, line);
  }

  static const char* state_name(devio::OperatingState s) noexcept {
    static constexpr const char* kNames[] = {"UNDEFINED", "DISABLED", "ENABLED", "PAUSED", "FAULT"};
    return kNames[static_cast<int>(s)];
  }

  // What activate makes of the arm's state, by either link: 1 ready
  // (ENABLED, homed, not busy), -1 refused with the reason (FAULT; not
  // homed when home is false), 0 not yet.
  int judge_arm(const devio::OperatingStateMessage& op, std::string& why) const {
    if (op.state == devio::OperatingState::kFault) {
      why = "its operating_state is FAULT (clear it from the console)";
      return -1;
    }
    if (op.state == devio::OperatingState::kEnabled && op.is_homed && !op.is_busy) return 1;
    if (!op.is_homed && !params().flag(kHome)) {
      why = "it is not homed (home it from the console, or set home to true)";
      return -1;
    }
    return 0;
  }

  // [main, token held] Watch link 1's operating_state until the operator
  // has pressed Power On, then Home, in the dVRK console. FAULT is refused
  // at once (clearing it is the operator's call); so is an unhomed arm
  // when home is false.
  bool wait_for_console(double timeout, std::string& why) {
    const std::string& arm = params().string(kArm);
    const std::string secs = seconds_text(timeout);
    const int64_t until = steady_ns() + static_cast<int64_t>(timeout * 1e9);
    bool told = false;
    while (true) {
      link_.drain(kMaxDatagramsPerRead);
      log_rejects();
      const vfix::dvrk::ArmState& s = link_.state();
      const devio::OperatingStateMessage& op = s.operating_state;
      if (s.has_operating_state) {
        if (const int j = judge_arm(op, why); j != 0) return j > 0;
        if (!told) {
          told = true;
          sdk::log(host(), VFIX_LOG_INFO,
                   ("dvrk_mtm: " + arm + " is " + state_name(op.state) +
                    (op.is_homed ? ", homed" : ", not homed") + (op.is_busy ? ", busy" : "") +
                    ": waiting up to " + secs +
                    " s for the operator to press Power On, then Home, in the dVRK console (vfix cannot "
                    "enable an arm over a stock sawSocketStreamer)")
                       .c_str());
        }
      }
      if (steady_ns() > until) {
        why = s.has_operating_state
                  ? std::string("still ") + state_name(op.state) + (op.is_homed ? ", homed" : ", not homed") +
                        (op.is_busy ? ", busy" : "") + " after " + secs +
                        " s: press Power On, then Home, in the dVRK console; a stock sawSocketStreamer "
                        "cannot carry state_command (cisst reads no JSON into a std::string: the arm gets "
                        "''), so vfix can enable it only over ROS 1 (enable_link: \"ros\")"
                  : "no operating_state from the streamer (add it to its read-commands)";
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  // "15", "0.5": the parameter as the script wrote it, not std::to_string's
  // six decimals.
  static std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", s);
    return buf;
  }

  // [main, token held] enable_link "ros": state_command over the dVRK's
  // ROS bridge, as its console's buttons do (prmOperatingState's rules:
  // "home" only from ENABLED, so enable first), resent every half second
  // (a message published before the connection is up is lost). The state
  // judged is link 1's operating_state, which the streamer sends every
  // period; ROS's is an event, published on change only, and is the
  // fallback when the streamer does not send one.
  bool enable_over_ros(double timeout, std::string& why) {
    const int64_t until = steady_ns() + static_cast<int64_t>(timeout * 1e9);
    int64_t next_send = 0;
    int last_step = 0;
    bool told = false;
    link_.drain(4096);
    while (true) {
      link_.drain(kMaxDatagramsPerRead);
      log_rejects();
      const vfix::dvrk::ArmState& s = link_.state();
      devio::OperatingStateMessage op = s.operating_state;
      bool have = s.has_operating_state;
      if (!have) {
        const vfix::dvrk::RosOperatingState r = ros_.operating_state();
        have = r.have;
        op.state = static_cast<devio::OperatingState>(r.state <= 4 ? r.state : 0);
        op.is_homed = r.is_homed;
        op.is_busy = r.is_busy;
      }
      if (have) {
        if (const int j = judge_arm(op, why); j != 0) return j > 0;
        if (!told) {
          told = true;
          sdk::log(host(), VFIX_LOG_INFO,
                   ("dvrk_mtm: " + params().string(kArm) + " is " + state_name(op.state) +
                    (op.is_homed ? ", homed" : ", not homed") + ": enabling" +
                    (op.is_homed ? "" : " and homing") + " it on " + ros_.state_topic())
                       .c_str());
        }
      }
      const uint32_t subs = ros_.state_command_subscribers();
      const int64_t now = steady_ns();
      if (now > until) {
        const std::string secs = seconds_text(timeout);
        if (subs == 0)
          why = "nothing subscribes to " + ros_.state_topic() + " after " + secs +
                " s: start the dVRK console with its ROS bridge (rosrun dvrk_robot dvrk_console_json) "
                "on the master " + ros_.master_uri();
        else if (!have)
          why = "no operating_state, from the streamer or on ROS, after " + secs +
                " s (add operating_state to the streamer's read-commands)";
        else
          why = std::string("operating_state still ") + state_name(op.state) +
                (op.is_homed ? ", homed" : ", not homed") + (op.is_busy ? ", busy" : "") + " after " +
                secs + " s, with state_command published on " + ros_.state_topic() + " (" +
                std::to_string(subs) + " subscriber" + (subs == 1 ? "" : "s") + ")";
        return false;
      }
      // The next step at once when the last one took (enabled: home now,
      // not half a second later); the same one again every 0.5 s.
      const int step = op.state != devio::OperatingState::kEnabled ? 1 : (!op.is_homed && !op.is_busy) ? 2 : 0;
      if (have && subs > 0 && step != 0 && (now >= next_send || step != last_step)) {
        ros_.send_state_command(step == 2 ? "home"
                                : op.state == devio::OperatingState::kPaused ? "resume"
                                                                             : "enable");
        last_step = step;
        next_send = now + 500'000'000;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  static devio::CiChoice zero_choice() noexcept {
    devio::CiChoice c;
    c.ci = devio::zero_impedance();
    return c;
  }

  // [haptic] Send when the impedance changed, at most every send_interval;
  // a change of kind (and zero) at once; everything again after someone
  // else zeroed the arm.
  void send_choice(double t, const devio::CiChoice& c, bool force) noexcept {
    const uint32_t epoch = epoch_.load(std::memory_order_acquire);
    const bool stale = epoch != sent_epoch_ || !have_sent_;
    // Someone zeroed the arm, on link 2 too perhaps: that zero may land
    // after this servo_ci.
    if (stale && use_ros_) settle_until_ = t + kSettle;
    const bool settling = t < settle_until_;
    const bool changed = !(c.ci == sent_);
    if (!force && !stale && !changed && !settling && t - t_sent_ < params().number(kResendInterval)) return;
    const bool urgent = force || stale || c.kind != sent_kind_ || c.kind == devio::CiKind::kZero;
    if (!urgent && t - t_sent_ < params().number(kSendInterval)) return;
    const std::size_t n = devio::write_servo_ci(c.ci, std::span<char>(buf_, sizeof buf_));
    const bool ok = n > 0 ? link_.send(buf_, n) : link_.send_zero();
    if (!ok) return;  // counted by the link; retried next tick
    sent_ = n > 0 ? c.ci : devio::zero_impedance();
    sent_kind_ = n > 0 ? c.kind : devio::CiKind::kZero;
    commanding_.store(sent_kind_ != devio::CiKind::kZero, std::memory_order_release);
    last_force_.store(sent_kind_ == devio::CiKind::kZero ? 0.0 : c.predicted,
                      std::memory_order_relaxed);
    sent_epoch_ = epoch;
    have_sent_ = true;
    t_sent_ = t;
  }

  // [haptic] Link 2 lost (its master is gone): zero both links once, say
  // so, and fault until the engine's recovery configures afresh (which
  // fails, naming the master, while it stays away).
  vfix_rw_status ros_lost() noexcept {
    if (!ros_lost_seen_) {
      ros_lost_seen_ = true;
      if (zero_both()) last_force_.store(0.0, std::memory_order_relaxed);
      epoch_.fetch_add(1, std::memory_order_acq_rel);
      sdk::log(host(), VFIX_LOG_ERROR, ros_.lost_message());
    }
    return VFIX_RW_FAULT;
  }

  static bool ros_name_ok(const std::string& n) {
    if (n.empty()) return false;
    for (char c : n)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) return false;
    return true;
  }

  // [haptic] No valid measured_cp for the watchdog time while active: zero
  // once, count it; the next measured_cp ends it.
  void silence_watchdog(double t) noexcept {
    if (lifecycle() != sdk::Lifecycle::kActive || !have_t_cp_) return;
    const bool quiet = t - t_cp_ > params().number(kWatchdog);
    if (quiet && !silent_) {
      silent_ = true;
      silent_trips_.fetch_add(1, std::memory_order_relaxed);
      if (zero_both()) last_force_.store(0.0, std::memory_order_relaxed);
      epoch_.fetch_add(1, std::memory_order_acq_rel);
      sdk::log(host(), VFIX_LOG_WARN, "dvrk_mtm: the streamer is silent past the watchdog: zero force sent");
    } else if (!quiet && silent_) {
      silent_ = false;
      sdk::log(host(), VFIX_LOG_INFO, "dvrk_mtm: the streamer speaks again");
    }
  }

  // The no-write watchdog (devio::WriteWatchdog, a thread of its own):
  // while active, writes that stop for the watchdog time (the engine stalled
  // or died between ticks) get the arm zeroed, since the dVRK would hold the
  // last impedance for ever. It shares only atomics with the haptic thread:
  // the epoch (which makes the next write resend) and the links' sends.
  void on_write_silence() {
    epoch_.fetch_add(1, std::memory_order_acq_rel);
    if (zero_both()) last_force_.store(0.0, std::memory_order_relaxed);
    silent_trips_.fetch_add(1, std::memory_order_relaxed);
    sdk::log(host(), VFIX_LOG_WARN, "dvrk_mtm: no command from the engine past the watchdog: zero force sent");
  }

  // [any thread] Link 1's zero impedance, and link 2's zero wrench when it
  // carried the last force. True when the arm was told zero on the link
  // its force came from.
  bool zero_both() noexcept {
    const bool ros = ros_live_.exchange(false, std::memory_order_acq_rel);
    if (ros) ros_.post_zero();
    const bool sent = link_.send_zero() || ros;
    if (sent) commanding_.store(false, std::memory_order_release);
    return sent;
  }

  // [main, configure] A slot with the guardian, which sends the zero
  // impedance on a copy of this socket if vfix dies or its haptic thread
  // stalls past the watchdog: the dVRK has no command timeout of its own,
  // so this is what covers a kill -9 or a plugin's segfault. A host that
  // offers a guardian and cannot give a slot fails the configure: running
  // without the cover the lab asked for is not a choice to make silently.
  void open_guard() {
    if (!sdk::GuardSlot::offered(host())) {
      sdk::log(host(), VFIX_LOG_WARN,
               "dvrk_mtm: no guardian runs: if vfix dies the arm keeps its last servo_ci (the dVRK "
               "has no command timeout); vfix run starts one unless --guardian off");
      return;
    }
    std::string why;
    const std::string name = "dvrk_mtm " + params().string(kArm);
    const double timeout = sdk::GuardSlot::timeout_for(params().number(kWatchdog));
    if (!guard_.open(host(), link_.fd(), name.c_str(), timeout, why)) {
      ros_.close();
      link_.close();
      throw sdk::Error("dvrk_mtm: the guardian gives no slot: " + why);
    }
  }

  // [haptic or main] The guardian's datagram is the zero impedance, to
  // wherever commands go now; written again only when that changes.
  void arm_guard() noexcept {
    devio::Endpoint to;
    if (!guard_.is_open() || !link_.destination(to)) return;
    const uint64_t key = (static_cast<uint64_t>(to.address) << 16 | to.port) + 1;
    if (key == guard_armed_.load(std::memory_order_relaxed)) return;
    if (guard_.arm(to.address, to.port, link_.zero_datagram(), link_.zero_length()))
      guard_armed_.store(key, std::memory_order_relaxed);  // busy: tried again next read
  }

  // [haptic] The stream on link 2. The arm leaves impedance mode with the
  // first wrench: link 1 sends everything again when it takes over.
  void stream_on_ros(const devio::CiChoice& c) noexcept {
    // constant_force: Bias+ = Bias- = the saturated f_T_W.
    ros_.post(c.ci.PositionPositive.Bias);
    ros_live_.store(true, std::memory_order_release);
    commanding_.store(true, std::memory_order_release);
    last_force_.store(c.predicted, std::memory_order_relaxed);
    have_sent_ = false;
  }

  // [haptic] Link 1 takes the force back: an unpublished wrench is taken
  // back; a zero goes out on link 2 as well; a servo_ci is repeated for
  // kSettle (a wrench on the wire may still land after it).
  void leave_ros(double t, const devio::CiChoice& c) noexcept {
    ros_live_.store(false, std::memory_order_release);
    if (c.kind == devio::CiKind::kZero)
      ros_.post_zero();
    else
      ros_.withdraw();
    settle_until_ = t + kSettle;
  }

  // [main] Stop: link 2's zero first and published (so that nothing
  // non-zero follows it on its connection), then link 1's.
  void send_zero_repeated() noexcept {
    // The arm's force came from link 2: its zero is what zeroes it.
    const bool ros = ros_live_.exchange(false, std::memory_order_acq_rel);
    if (ros && !ros_.zero_and_wait(0.5))
      sdk::log(host(), VFIX_LOG_WARN, "dvrk_mtm: the zero wrench on ROS was not published within 0.5 s");
    const int n = static_cast<int>(params().number(kZeroRepeats));
    bool sent = ros;
    for (int i = 0; i < n; ++i) sent = link_.send_zero() || sent;
    if (sent) last_force_.store(0.0, std::memory_order_relaxed);
  }

  void log_rejects() noexcept {
    char note[256];
    if (link_.take_new_reject_note(note, sizeof note)) sdk::log(host(), VFIX_LOG_WARN, note);
  }

  void out_state(vfix_device_state& out) const noexcept {
    if (out.struct_size < offsetof(vfix_device_state, t_sample) + sizeof(double)) return;
    vfix_device_state s{};
    s.struct_size = sizeof s;
    s.valid = (last_.has_cp ? VFIX_MEASURED_CP : 0u) | (last_.has_cv ? VFIX_MEASURED_CV : 0u);
    s.t_sample = have_t_cp_ ? t_cp_ : 0.0;
    std::memcpy(s.p_WT, last_.p, sizeof s.p_WT);
    std::memcpy(s.R_WT, last_.R, sizeof s.R_WT);
    std::memcpy(s.v_WT_W, last_.v, sizeof s.v_WT_W);
    std::memcpy(s.w_WT_W, last_.w, sizeof s.w_WT_W);
    s.buttons = last_.buttons;
    switch (last_.operating_state.state) {
      case devio::OperatingState::kEnabled: s.operating_state = VFIX_OPSTATE_ENABLED; break;
      case devio::OperatingState::kPaused: s.operating_state = VFIX_OPSTATE_PAUSED; break;
      case devio::OperatingState::kFault: s.operating_state = VFIX_OPSTATE_FAULT; break;
      default: s.operating_state = VFIX_OPSTATE_DISABLED; break;
    }
    s.is_homed = last_.operating_state.is_homed ? 1u : 0u;
    s.is_busy = last_.operating_state.is_busy ? 1u : 0u;
    const std::size_t size = out.struct_size;
    const std::size_t n = size < sizeof s ? size : sizeof s;
    std::memcpy(&out, &s, n);
    out.struct_size = static_cast<uint32_t>(size);
  }

  uint32_t streamer_address_ = 0;
  devio::Endpoint listen_{};
  vfix::dvrk::StreamerLink link_;
  vfix::dvrk::RosLink ros_;
  bool use_ros_ = false;     // force_link "ros"
  bool ros_enable_ = false;  // enable_link "ros"
  bool ros_pedals_ = false;  // pedal_link "ros"
  bool ros_lost_seen_ = false;  // [haptic]
  // Link 2 carried the last force (its zero is owed on stop).
  std::atomic<bool> ros_live_{false};
  bool configured_ = false;
  // Shared with the no-write watchdog (atomics only).
  std::atomic<bool> restart_cp_clock_{false};
  std::atomic<uint32_t> epoch_{0};  // bumped by whoever zeroes the arm
  std::atomic<uint64_t> silent_trips_{0};
  std::atomic<uint64_t> fallbacks_{0};
  // N, what the arm was last told to apply (at the pose it was sent at):
  // link_stats' last_force, which the conformance suite holds to zero.
  std::atomic<double> last_force_{0.0};
  devio::WriteWatchdog write_watchdog_;
  // A non-zero command is out (what the no-write watchdog guards).
  std::atomic<bool> commanding_{false};
  sdk::GuardSlot guard_;
  // The destination armed, packed + 1; 0 none (main at activate, haptic in read).
  std::atomic<uint64_t> guard_armed_{0};
  // Haptic-thread state.
  dvrk_state_copy last_{};
  double t_cp_ = 0.0;
  bool have_t_cp_ = false;
  bool silent_ = false;
  bool fallback_logged_ = false;
  devio::CartesianImpedance sent_ = devio::zero_impedance();
  devio::CiKind sent_kind_ = devio::CiKind::kZero;
  uint32_t sent_epoch_ = ~0u;
  bool have_sent_ = false;
  double t_sent_ = -1e300;
  double settle_until_ = -1e300;
  char buf_[devio::kMaxDatagram + 1] = {};
};

}  // namespace

VFIX_DEVICE_PLUGIN(DvrkMtm)
