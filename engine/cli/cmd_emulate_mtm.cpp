// vfix emulate mtm [--port P] [--peer HOST:PORT] [--arm MTMR] [--period S]
//                  [--trajectory hold|line|circle|press ...] [--loss F]
//                  [--silent-after S] [--fault-at S [--fault-for S]] [--duration S] [--homed]
//                  [--console-home-at S] [--resend-rate F] [--press PEDAL@S[+HOLD] ...]
//                  [--ros [--ros-master URI]]
//                  [--hijack-after S [--hijack-offset X,Y,Z]] [--far-future-at S [--far-future-count N]]
//                  [--flood RATE [--flood-after S]]
//
// A dVRK MTM behind its sawSocketStreamer (engine/emulate/mtm_emulator.hpp)
// on loopback, for the dvrk_mtm plugin to talk to without hardware. --peer
// is where the streamer sends (its config's "ip" and "port": vfix's
// listening address, 127.0.0.1:48055 for MTMR); --port is the streamer's
// own port (0: ephemeral, as the real one). --ros also takes the dvrk_mtm
// plugin's link 2 from ROS 1 (/ARM/body/servo_cf, WrenchStamped), as the
// dVRK's ROS bridge does. The attacks of issue 17, to show that vfix
// resists them: a second sender of forged measured_cp (--hijack-after), a
// far-future Timestamp in the stream (--far-future-at), a flood from
// another port (--flood). Prints the counters at the end.
//
// As strict as a stock streamer: a state_command over UDP is refused (the
// arm gets ''), buttons are {"Button":null}, a few measured_cp per thousand
// are re-sent unchanged. --homed and --console-home-at are what the
// operator does at the dVRK console (Power On, then Home).
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "devio/udp_link.hpp"
#include "emulate/mtm_emulator.hpp"
#include "sim/trajectory.hpp"

namespace vfix::cli {

namespace {

volatile std::sig_atomic_t g_mtm_stop = 0;
void on_mtm_signal(int) { g_mtm_stop = 1; }

// --press PEDAL@S[+HOLD]: pressed at S s, released HOLD s later (0.2 s).
struct PedalPress {
  std::string pedal;
  double at = 0, hold = 0.2;
  bool pressed = false, released = false;
};

bool parse_press(const std::string& text, PedalPress& out, std::string& why) {
  // vfix's pedal names, as the DSL's pedal() takes them.
  static constexpr const char* kPedals[] = {"clutch", "coag", "camera", "bicoag", "operator"};
  const std::size_t at = text.find('@');
  if (at == std::string::npos) {
    why = "'" + text + "' is not PEDAL@S[+HOLD] (e.g. coag@2+0.3)";
    return false;
  }
  out.pedal = text.substr(0, at);
  bool known = false;
  for (const char* p : kPedals) known = known || out.pedal == p;
  if (!known) {
    why = "'" + out.pedal + "' is not a pedal: clutch, coag, camera, bicoag or operator";
    return false;
  }
  const std::string rest = text.substr(at + 1);
  double s = 0, hold = 0.2;
  char tail = 0;
  const int n = std::sscanf(rest.c_str(), "%lf+%lf%c", &s, &hold, &tail);
  const bool has_plus = rest.find('+') != std::string::npos;
  if (!(n == 2 || (n == 1 && !has_plus)) || !(s >= 0) || !(hold >= 0) || !std::isfinite(s) ||
      !std::isfinite(hold)) {
    why = "'" + text + "' is not PEDAL@S[+HOLD] with S, HOLD >= 0 seconds (e.g. coag@2+0.3)";
    return false;
  }
  out.at = s;
  out.hold = hold;
  return true;
}

bool parse_vec3(const std::string& text, Vec3& out) {
  double x = 0, y = 0, z = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3) return false;
  out = Vec3(x, y, z);
  return out.allFinite();
}

}  // namespace

int cmd_emulate_mtm(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"port", true, false, "the streamer's own UDP port (default 0: ephemeral, as the real one)"},
      {"peer", true, false, "where it sends: vfix's HOST:PORT (default 127.0.0.1:48055)"},
      {"bind", true, false, "the streamer's own address (default 127.0.0.1; another one opens the network)"},
      {"arm", true, false, "arm name, MovingFrame (default MTMR; ReferenceFrame ARM_base)"},
      {"period", true, false, "the streamer's Period, s (default 0.001)"},
      {"trajectory", true, false, "the operator's hand: hold, line, circle or press (default hold)"},
      {"centre", true, false, "hold point, circle and press centre, mm: X,Y,Z (default 0,0,0)"},
      {"radius", true, false, "circle and press radius, mm (default 20)"},
      {"lap", true, false, "the trajectory's period, s (default 4)"},
      {"loss", true, false, "fraction of datagrams dropped each way (default 0)"},
      {"silent-after", true, false, "stop sending after S seconds (the silence fault)"},
      {"fault-at", true, false, "operating_state FAULT at S seconds (the amplifiers off)"},
      {"fault-for", true, false,
       "with --fault-at: cleared S seconds later, to DISABLED, as the console's operator does "
       "(default: never)"},
      {"duration", true, false, "run S seconds, then stop (default: until Ctrl-C)"},
      {"homed", false, false,
       "start ENABLED and homed, as after the operator's Power On and Home at the dVRK console "
       "(default: DISABLED, not homed)"},
      {"console-home-at", true, false,
       "at S seconds, the operator presses Power On, then Home, at the console (busy while homing)"},
      {"resend-rate", true, false,
       "fraction of periods whose measured_cp is the previous one again, byte for byte, as the stock "
       "streamer does under load (default 0.003)"},
      {"press", true, true,
       "PEDAL@S[+HOLD]: the operator presses a pedal (clutch, coag, camera, bicoag, operator) at S "
       "seconds and releases it HOLD s later (default 0.2); on the streamer {\"Button\":null} both "
       "times (repeatable)"},
      {"grasp-on-command", false, false,
       "the hand grasps the handle at the first servo_ci and its trajectory starts then (as a "
       "script's sim_master stand-in starts at the first sample)"},
      {"ros", false, false,
       "also speak ROS 1 as the dVRK's bridge: take /ARM/body/servo_cf and /ARM/state_command, publish "
       "/ARM/operating_state and the console's pedals (sensor_msgs/Joy)"},
      {"ros-master", true, false, "with --ros: the master's URI (default ROS_MASTER_URI)"},
      {"hijack-after", true, false,
       "from S seconds, a second sender on another port sends forged measured_cp (Timestamp 1000 s "
       "ahead) each period to --peer"},
      {"hijack-offset", true, false, "with --hijack-after: the forged pose's offset, mm: X,Y,Z (default 0,0,-30)"},
      {"far-future-at", true, false,
       "at S seconds, the next periods carry one more measured_cp each, Timestamp 1e9 or 1e308"},
      {"far-future-count", true, false, "with --far-future-at: how many (default 20)"},
      {"flood", true, false, "datagrams per second of forged measured_cp from another port to --peer"},
      {"flood-after", true, false, "with --flood: from S seconds (default 1)"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix emulate mtm: %s\n", why.c_str());
    return 2;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf("%s", usage("emulate mtm", "[options]", specs).c_str());
    return 0;
  }
  if (!args->positional().empty())
    return fail_usage("unexpected argument '" + args->positional().front() + "'");

  emulate::MtmEmulatorOptions o;
  if (auto v = args->value("peer"))
    if (!devio::parse_endpoint(*v, o.destination, error)) return fail_usage("--peer: " + error);
  if (auto v = args->value("bind"))
    if (!devio::parse_address(*v, o.local.address, error)) return fail_usage("--bind: " + error);
  o.allow_network = !o.local.is_loopback();
  if (args->value("port")) {
    auto p = args->number("port", 0, 65535, &error);
    if (!p) return fail_usage(error);
    o.local.port = static_cast<uint16_t>(*p);
  }
  if (auto v = args->value("arm")) o.arm = *v;
  if (args->value("period")) {
    auto p = args->number("period", 1e-4, 1.0, &error);
    if (!p) return fail_usage(error);
    o.period = *p;
  }
  if (auto v = args->value("trajectory")) {
    if (!sim::parse_trajectory(*v, o.arm_params.hand.trajectory.kind))
      return fail_usage("--trajectory: '" + *v + "' is not one of " + sim::kTrajectoryNames);
  }
  if (auto v = args->value("centre")) {
    // Millimetres at the command line, as the slave's emulator and the
    // assets are; metres inside.
    if (!parse_vec3(*v, o.arm_params.hand.trajectory.centre))
      return fail_usage("--centre: '" + *v + "' is not X,Y,Z in millimetres");
    o.arm_params.hand.trajectory.centre *= 1e-3;
  }
  if (args->value("radius")) {
    auto r = args->number("radius", 0, 1000, &error);
    if (!r) return fail_usage(error);
    o.arm_params.hand.trajectory.radius = *r * 1e-3;
  }
  if (args->value("lap")) {
    auto r = args->number("lap", 0.1, 1000, &error);
    if (!r) return fail_usage(error);
    o.arm_params.hand.trajectory.period = *r;
  }
  double loss = 0, silent_after = -1, duration = -1, fault_at = -1, fault_for = -1;
  for (auto [name, out] : {std::pair{"fault-at", &fault_at}, {"fault-for", &fault_for}}) {
    if (!args->value(name)) continue;
    auto r = args->number(name, 0, 1e6, &error);
    if (!r) return fail_usage(error);
    *out = *r;
  }
  if (fault_for >= 0 && fault_at < 0) return fail_usage("--fault-for needs --fault-at");
  if (args->value("loss")) {
    auto r = args->number("loss", 0, 1, &error);
    if (!r) return fail_usage(error);
    loss = *r;
  }
  if (args->value("silent-after")) {
    auto r = args->number("silent-after", 0, 1e6, &error);
    if (!r) return fail_usage(error);
    silent_after = *r;
  }
  if (args->value("duration")) {
    auto r = args->number("duration", 0, 1e6, &error);
    if (!r) return fail_usage(error);
    duration = *r;
  }
  double hijack_after = -1, far_future_at = -1, far_future_count = 20, flood = 0, flood_after = 1;
  Vec3 hijack_offset(0, 0, -0.030);
  for (auto [name, out, lo, hi] :
       {std::tuple{"hijack-after", &hijack_after, 0.0, 1e6}, {"far-future-at", &far_future_at, 0.0, 1e6},
        {"far-future-count", &far_future_count, 1.0, 1e6}, {"flood", &flood, 1.0, 1e7},
        {"flood-after", &flood_after, 0.0, 1e6}}) {
    if (!args->value(name)) continue;
    auto r = args->number(name, lo, hi, &error);
    if (!r) return fail_usage(error);
    *out = *r;
  }
  if (auto v = args->value("hijack-offset")) {
    if (!parse_vec3(*v, hijack_offset)) return fail_usage("--hijack-offset: '" + *v + "' is not X,Y,Z in millimetres");
    hijack_offset *= 1e-3;
    if (hijack_after < 0) return fail_usage("--hijack-offset needs --hijack-after");
  }
  if (args->value("far-future-count") && far_future_at < 0)
    return fail_usage("--far-future-count needs --far-future-at");
  if (args->value("flood-after") && flood <= 0) return fail_usage("--flood-after needs --flood");
  o.start_homed = args->flag("homed");
  o.grasp_on_command = args->flag("grasp-on-command");
  double console_home_at = -1;
  if (args->value("console-home-at")) {
    auto r = args->number("console-home-at", 0, 1e6, &error);
    if (!r) return fail_usage(error);
    console_home_at = *r;
  }
  if (args->value("resend-rate")) {
    auto r = args->number("resend-rate", 0, 1, &error);
    if (!r) return fail_usage(error);
    o.resend_rate = *r;
  }
  std::vector<PedalPress> presses;
  for (const std::string& v : args->values("press")) {
    PedalPress p;
    std::string why;
    if (!parse_press(v, p, why)) return fail_usage("--press: " + why);
    presses.push_back(p);
  }

  emulate::MtmEmulator emu(o);
  if (!emu.open(error)) {
    std::fprintf(stderr, "vfix emulate mtm: %s\n", error.c_str());
    return 1;
  }
  if (args->flag("ros")) {
    emulate::MtmRosOptions ro;
    ro.arm = o.arm;
    if (auto v = args->value("ros-master")) ro.master_uri = *v;
    if (!emu.open_ros(ro, error)) {
      std::fprintf(stderr, "vfix emulate mtm: --ros: %s\n", error.c_str());
      return 1;
    }
    std::printf("vfix emulate mtm: ROS 1 (master %s): taking /%s/body/servo_cf and /%s/state_command, "
                "publishing /%s/operating_state and the pedals on /console/{clutch,camera,operator_present}, "
                "/footpedals/{clutch,camera,coag,bicoag}\n",
                ro.master_uri.empty() ? "from ROS_MASTER_URI" : ro.master_uri.c_str(), o.arm.c_str(),
                o.arm.c_str(), o.arm.c_str());
  } else if (args->value("ros-master")) {
    return fail_usage("--ros-master needs --ros");
  }
  emu.set_loss(loss);
  std::signal(SIGINT, on_mtm_signal);
  std::signal(SIGTERM, on_mtm_signal);
  std::printf("vfix emulate mtm: %s streamer on %s sending to %s every %g s\n", o.arm.c_str(),
              devio::to_string(emu.local()).c_str(), devio::to_string(o.destination).c_str(), o.period);
  std::fflush(stdout);
  emu.start();
  const auto t0 = std::chrono::steady_clock::now();
  bool silenced = false, faulted = false, cleared = false;
  bool hijacked = false, far_futured = false, flooded = false, console_homed = false;
  // The arm's state as a console's log shows it: each change seen by this
  // 10 ms poll (whoever made it: vfix over ROS, the console, a fault).
  devio::OperatingStateMessage shown{};
  bool shown_any = false;
  while (g_mtm_stop == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const devio::OperatingStateMessage now_state = emu.operating_state();
    if (!shown_any || now_state.state != shown.state || now_state.is_homed != shown.is_homed ||
        now_state.is_busy != shown.is_busy) {
      static constexpr const char* kNames[] = {"UNDEFINED", "DISABLED", "ENABLED", "PAUSED", "FAULT"};
      std::printf("vfix emulate mtm: %s %s%s%s at t = %.3f s\n", o.arm.c_str(),
                  kNames[static_cast<int>(now_state.state)], now_state.is_homed ? ", homed" : ", not homed",
                  now_state.is_busy ? ", busy" : "", t);
      std::fflush(stdout);
      shown = now_state;
      shown_any = true;
    }
    if (console_home_at >= 0 && !console_homed && t >= console_home_at) {
      console_homed = true;
      emu.console_home();
      std::printf("vfix emulate mtm: the operator pressed Power On, then Home, at the console at t = %.3f s\n", t);
      std::fflush(stdout);
    }
    for (PedalPress& p : presses) {
      if (!p.pressed && t >= p.at) {
        p.pressed = true;
        emu.press(p.pedal, true);
        std::printf("vfix emulate mtm: %s pressed at t = %.3f s\n", p.pedal.c_str(), t);
        std::fflush(stdout);
      }
      if (p.pressed && !p.released && t >= p.at + p.hold) {
        p.released = true;
        emu.press(p.pedal, false);
        std::printf("vfix emulate mtm: %s released at t = %.3f s\n", p.pedal.c_str(), t);
        std::fflush(stdout);
      }
    }
    if (hijack_after >= 0 && !hijacked && t >= hijack_after) {
      hijacked = true;
      if (!emu.start_hijack(hijack_offset, error)) {
        std::fprintf(stderr, "vfix emulate mtm: --hijack-after: %s\n", error.c_str());
        return 1;
      }
      std::printf("vfix emulate mtm: hijack from %s from t = %.3f s\n",
                  devio::to_string(emu.hijack_local()).c_str(), t);
      std::fflush(stdout);
    }
    if (far_future_at >= 0 && !far_futured && t >= far_future_at) {
      far_futured = true;
      emu.far_future_next(static_cast<int>(far_future_count));
      std::printf("vfix emulate mtm: %d far-future measured_cp from t = %.3f s\n",
                  static_cast<int>(far_future_count), t);
      std::fflush(stdout);
    }
    if (flood > 0 && !flooded && t >= flood_after) {
      flooded = true;
      if (!emu.start_flood(flood, o.destination, error)) {
        std::fprintf(stderr, "vfix emulate mtm: --flood: %s\n", error.c_str());
        return 1;
      }
      std::printf("vfix emulate mtm: flooding %s with %g datagrams/s from t = %.3f s\n",
                  devio::to_string(o.destination).c_str(), flood, t);
      std::fflush(stdout);
    }
    if (silent_after >= 0 && !silenced && t >= silent_after) {
      emu.set_silent(true);
      silenced = true;
      std::printf("vfix emulate mtm: silent from t = %.3f s\n", t);
      std::fflush(stdout);
    }
    if (fault_at >= 0 && !faulted && t >= fault_at) {
      emu.set_operating_state(devio::OperatingState::kFault, emu.operating_state().is_homed);
      faulted = true;
      std::printf("vfix emulate mtm: operating_state FAULT from t = %.3f s\n", t);
      std::fflush(stdout);
    }
    if (faulted && !cleared && fault_for >= 0 && t >= fault_at + fault_for) {
      // What the operator does at the console: clear the fault; the arm is
      // then DISABLED, and enabling it again is the client's business.
      emu.set_operating_state(devio::OperatingState::kDisabled, emu.operating_state().is_homed);
      cleared = true;
      std::printf("vfix emulate mtm: fault cleared (DISABLED) at t = %.3f s\n", t);
      std::fflush(stdout);
    }
    if (duration >= 0 && t >= duration) break;
  }
  emu.stop_flood();
  emu.stop();
  const emulate::MtmEmulatorCounters c = emu.counters();
  if (hijacked || far_futured || flooded)
    std::printf("vfix emulate mtm: attacks: hijack %llu forged measured_cp sent, %llu datagrams got back; "
                "far-future %llu sent; flood %llu sent\n",
                static_cast<unsigned long long>(c.hijack_sent),
                static_cast<unsigned long long>(c.hijack_received),
                static_cast<unsigned long long>(c.far_future_sent),
                static_cast<unsigned long long>(c.flood_sent));
  std::printf(
      "vfix emulate mtm: %llu periods, sent %llu, resent %llu, received %llu, servo_ci %llu, servo_cf %llu, "
      "state_command %llu, ignored %llu, lost %llu, refused: %llu malformed, %llu bad value, %llu oversize; "
      "max force %.3f N\n",
      static_cast<unsigned long long>(c.periods), static_cast<unsigned long long>(c.sent),
      static_cast<unsigned long long>(c.resent),
      static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.servo_ci),
      static_cast<unsigned long long>(c.servo_cf),
      static_cast<unsigned long long>(c.state_commands), static_cast<unsigned long long>(c.ignored),
      static_cast<unsigned long long>(c.lost), static_cast<unsigned long long>(c.rejected_malformed),
      static_cast<unsigned long long>(c.rejected_value), static_cast<unsigned long long>(c.rejected_oversize),
      emu.max_applied_force());
  // The dVRK arm's own warning for each (mtsIntuitiveResearchKitArm).
  if (c.streamer_state_commands > 0)
    std::printf("vfix emulate mtm: %llu state_command over the streamer, each refused by the arm: \"'' "
                "doesn't seem to be a valid state_command\" (a stock streamer cannot carry one: enable and "
                "home the arm at the console, or over ROS 1)\n",
                static_cast<unsigned long long>(c.streamer_state_commands));
  std::printf("vfix emulate mtm: state_commands_refused %llu\n",
              static_cast<unsigned long long>(c.state_commands_refused));
  if (args->flag("ros"))
    std::printf("vfix emulate mtm: ROS: state_command %llu taken, %llu refused (not valid in the arm's state); "
                "operating_state %llu published\n",
                static_cast<unsigned long long>(c.ros_state_commands - c.ros_state_commands_refused),
                static_cast<unsigned long long>(c.ros_state_commands_refused),
                static_cast<unsigned long long>(c.ros_operating_states));
  return 0;
}

}  // namespace vfix::cli
