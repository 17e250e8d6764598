// vfix emulate slave [--port P] [--bind A] [--peer host:port]
//                    [--environment FILE] [--units U] [--initial-position X,Y,Z]
//                    [--rate HZ] [--watchdog S]
//                    [--loss F] [--corrupt F] [--silent-after S] [--duration S] [--seed N]
//                    [--send-to host:port] [--hijack-after S [--hijack-offset X,Y,Z] [--hijack-force X,Y,Z]]
//                    [--far-future-at S [--far-future-count N]] [--flood RATE [--flood-after S]]
//
// A Simulink Real-Time Cartesian slave on loopback (emulate/slave_emulator):
// the simulator's stage, touching a mesh, behind the cartesian_slave
// protocol, for running a script against the network device with no
// hardware. State packets go to whoever sent the last valid command.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/units.hpp"
#include "devio/udp_link.hpp"
#include "emulate/slave_emulator.hpp"
#include "model/model_library.hpp"
#include "plugin/host.hpp"

namespace vfix::cli {

// Named, not only anonymous: unity builds merge this file with the other commands.
namespace emulate_slave_cmd {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

constexpr const char* kHelpTail =
    "\n"
    "The emulator binds --bind:--port (default 127.0.0.1:25000, where a script's\n"
    "cartesian_slave() looks by default; the address is printed on the first\n"
    "line), steps the stage at --rate and sends one state\n"
    "packet per step to the sender of the last valid command. With --peer only\n"
    "that address (and port, unless 0) may command it. With no command for\n"
    "--watchdog seconds it holds, as the real slave's model must.\n"
    "--environment: a mesh the probe touches (in --units, default mm), e.g.\n"
    "assets/phantom-deformed.ply; none: free space.\n"
    "Faults: --loss drops that fraction of packets each way, --corrupt flips a\n"
    "bit in that fraction of state packets, --silent-after stops sending states.\n"
    "--send-to streams states to a fixed address from the start, as a Simulink\n"
    "model's UDP Send block does (a stale emulator then streams to vfix unasked).\n"
    "Attacks (issue 17): --hijack-after starts a second sender of forged states on\n"
    "another port; --far-future-at injects states whose sequence is 2^31-1 ahead;\n"
    "--flood sends that many forged states per second from another port.\n"
    "\n"
    "Exit status: 0 after --duration or on SIGINT/SIGTERM; 1 the socket or the\n"
    "mesh could not be opened; 2 bad usage.\n";

}  // namespace
}  // namespace emulate_slave_cmd

int cmd_emulate_slave(int argc, char** argv) {
  using namespace emulate_slave_cmd;
  const std::vector<OptionSpec> specs = {
      {"port", true, false,
       "UDP port to listen on (default 25000, cartesian_slave's; 0: an ephemeral one)"},
      {"bind", true, false, "address to bind (default 127.0.0.1)"},
      {"peer", true, false, "accept commands only from host:port (port 0: any port)"},
      {"environment", true, false, "mesh the probe touches (default: free space)"},
      {"units", true, false, "length unit of the mesh file and --initial-position (default mm)"},
      {"initial-position", true, false,
       "where the probe's centre starts, x,y,z in --units (default 0,0,10 mm, as sim_slave)"},
      {"rate", true, false, "steps and state packets per second, Hz (default 1000)"},
      {"watchdog", true, false, "hold after this long without a valid command, s (default 0.030)"},
      {"loss", true, false, "fraction of packets lost each way, 0 to 1 (default 0)"},
      {"corrupt", true, false, "fraction of state packets with a flipped bit (default 0)"},
      {"silent-after", true, false, "stop sending state after this many s (default never)"},
      {"duration", true, false, "stop after this many s (default: until interrupted)"},
      {"seed", true, false, "seed of the sensor noise (default 1)"},
      {"send-to", true, false, "send states to host:port from the start (default: to the last commander)"},
      {"hijack-after", true, false,
       "from S seconds, a second sender on another port sends forged states each step"},
      {"hijack-offset", true, false, "the forged position's offset, x,y,z in --units (default 0,0,-30 mm)"},
      {"hijack-force", true, false, "the forged force on the tool, x,y,z in N (default 0,0,3)"},
      {"far-future-at", true, false, "at S seconds, the next steps send one more state each, 2^31-1 ahead"},
      {"far-future-count", true, false, "with --far-future-at: how many (default 20)"},
      {"flood", true, false, "forged state packets per second from another port"},
      {"flood-after", true, false, "with --flood: from S seconds (default 1)"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix emulate slave: %s\n", why.c_str());
    return 2;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf("%s%s", usage("emulate slave", "[options]", specs).c_str(), kHelpTail);
    return 0;
  }
  if (!args->positional().empty())
    return fail_usage("unexpected argument '" + args->positional().front() + "'");

  emulate::SlaveEmulatorConfig cfg;
  auto number = [&](const char* name, double min, double max, double& into) {
    if (!args->value(name)) return true;
    const auto v = args->number(name, min, max, &error);
    if (!v) return false;
    into = *v;
    return true;
  };
  double port = 25000, duration = -1, seed = 1;
  if (!number("port", 0, 65535, port) || !number("rate", 1, 20000, cfg.rate) ||
      !number("watchdog", 0.001, 10, cfg.command_watchdog) || !number("loss", 0, 1, cfg.loss) ||
      !number("corrupt", 0, 1, cfg.corrupt) ||
      !number("silent-after", 0, 1e9, cfg.silent_after) ||
      !number("duration", 0, 1e9, duration) || !number("seed", 0, 4294967295.0, seed))
    return fail_usage(error);
  if (auto b = args->value("bind")) {
    if (!devio::parse_address(*b, cfg.local.address, error)) return fail_usage("--bind: " + error);
    // Naming an address on the command line is what allows the network.
    cfg.allow_network = !cfg.local.is_loopback();
  }
  cfg.local.port = static_cast<uint16_t>(port);
  cfg.seed = static_cast<uint64_t>(seed);
  if (auto p = args->value("peer")) {
    if (!devio::parse_endpoint(*p, cfg.peer, error, /*allow_any_port=*/true))
      return fail_usage("--peer: " + error);
    cfg.has_peer = true;
  }
  if (auto p = args->value("send-to")) {
    if (!devio::parse_endpoint(*p, cfg.send_to, error)) return fail_usage("--send-to: " + error);
    cfg.has_send_to = true;
  }
  double hijack_after = -1, far_future_at = -1, far_future_count = 20, flood = 0, flood_after = 1;
  if (!number("hijack-after", 0, 1e9, hijack_after) || !number("far-future-at", 0, 1e9, far_future_at) ||
      !number("far-future-count", 1, 1e6, far_future_count) || !number("flood", 1, 1e7, flood) ||
      !number("flood-after", 0, 1e9, flood_after))
    return fail_usage(error);
  if ((args->value("hijack-offset") || args->value("hijack-force")) && hijack_after < 0)
    return fail_usage("--hijack-offset and --hijack-force need --hijack-after");
  if (args->value("far-future-count") && far_future_at < 0)
    return fail_usage("--far-future-count needs --far-future-at");
  if (args->value("flood-after") && flood <= 0) return fail_usage("--flood-after needs --flood");

  double metres_per_unit = 1e-3;
  std::string units_name = "mm";
  if (auto u = args->value("units")) {
    const std::optional<units::Unit> unit = units::parse(*u, &error);
    if (!unit) return fail_usage("--units: " + error);
    if (unit->dim != units::Dimension{1, 0, 0, 0} || !(unit->scale > 0))
      return fail_usage("--units: '" + *u + "' is not a length unit (m, cm, mm, ...)");
    metres_per_unit = unit->scale;
    units_name = *u;
  }
  if (auto p = args->value("initial-position")) {
    Vec3 x;
    int used = 0;
    if (std::sscanf(p->c_str(), "%lf,%lf,%lf%n", &x[0], &x[1], &x[2], &used) != 3 ||
        used != static_cast<int>(p->size()) || !x.allFinite())
      return fail_usage("--initial-position: '" + *p + "' is not x,y,z (three numbers)");
    cfg.initial_position = x * metres_per_unit;
  }
  auto triple = [&](const char* name, Vec3& out) {
    const auto p = args->value(name);
    if (!p) return true;
    int used = 0;
    if (std::sscanf(p->c_str(), "%lf,%lf,%lf%n", &out[0], &out[1], &out[2], &used) != 3 ||
        used != static_cast<int>(p->size()) || !out.allFinite()) {
      error = std::string("--") + name + ": '" + *p + "' is not x,y,z (three numbers)";
      return false;
    }
    return true;
  };
  Vec3 hijack_offset(0, 0, -30), hijack_force(0, 0, 3);
  if (!triple("hijack-offset", hijack_offset) || !triple("hijack-force", hijack_force))
    return fail_usage(error);
  hijack_offset *= metres_per_unit;
  if (!args->value("hijack-offset")) hijack_offset = Vec3(0, 0, -0.030);

  // The mesh, offered to the stage's contact the way a scene offers it to sim_slave.
  model::ModelLibrary models;
  plugin::Host host;
  host.set_models(&models);
  sim::SurfaceContact environment;
  try {
    if (auto env = args->value("environment")) {
      model::SurfaceSource src;
      src.path = *env;
      src.metres_per_unit = metres_per_unit;
      src.units_name = units_name;
      if (models.load_surface("environment", src, &error) == nullptr) {
        std::fprintf(stderr, "vfix emulate slave: %s\n", error.c_str());
        return 1;
      }
      environment = sim::SurfaceContact(sdk::SurfaceModel(host.c_host(), "environment"));
    }
    emulate::SlaveEmulator emu(cfg, environment);
    if (!emu.open(error)) {
      std::fprintf(stderr, "vfix emulate slave: %s\n", error.c_str());
      return 1;
    }
    if (cfg.allow_network && !cfg.has_peer)
      std::fprintf(stderr,
                   "vfix emulate slave: warning: listening on a network with no --peer: "
                   "anyone who reaches %s can command the stage\n",
                   devio::to_string(emu.local()).c_str());
    std::printf("vfix emulate slave: listening on %s (%g Hz, command watchdog %g s%s)\n",
                devio::to_string(emu.local()).c_str(), cfg.rate, cfg.command_watchdog,
                cfg.has_peer ? (", peer " + devio::to_string(cfg.peer)).c_str() : "");
    std::fflush(stdout);
    g_stop.store(false);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    emu.start();
    const auto t0 = std::chrono::steady_clock::now();
    bool hijacked = false, far_futured = false, flooded = false;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (hijack_after >= 0 && !hijacked && t >= hijack_after) {
        hijacked = true;
        if (!emu.start_hijack(hijack_offset, hijack_force, error)) {
          std::fprintf(stderr, "vfix emulate slave: --hijack-after: %s\n", error.c_str());
          return 1;
        }
        std::printf("vfix emulate slave: hijack from %s from t = %.3f s\n",
                    devio::to_string(emu.hijack_local()).c_str(), t);
        std::fflush(stdout);
      }
      if (far_future_at >= 0 && !far_futured && t >= far_future_at) {
        far_futured = true;
        emu.far_future_next(static_cast<int>(far_future_count));
        std::printf("vfix emulate slave: %d far-ahead states from t = %.3f s\n",
                    static_cast<int>(far_future_count), t);
        std::fflush(stdout);
      }
      if (flood > 0 && !flooded && t >= flood_after) {
        flooded = true;
        if (!emu.start_flood(flood, error)) {
          std::fprintf(stderr, "vfix emulate slave: --flood: %s\n", error.c_str());
          return 1;
        }
        std::printf("vfix emulate slave: flooding with %g packets/s from t = %.3f s\n", flood, t);
        std::fflush(stdout);
      }
      if (duration >= 0 && t >= duration) break;
    }
    emu.stop_flood();
    emu.stop();
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    const emulate::SlaveEmulatorCounters c = emu.counters();
    std::printf("vfix emulate slave: %llu steps, %llu commands applied, %llu states sent, "
                "%llu watchdog holds",
                static_cast<unsigned long long>(c.steps),
                static_cast<unsigned long long>(c.commands_applied),
                static_cast<unsigned long long>(c.states_sent),
                static_cast<unsigned long long>(c.watchdog_trips));
    for (std::size_t i = 0; i < static_cast<std::size_t>(devio::Reject::kCount); ++i)
      if (c.rejected[i] > 0)
        std::printf(", %llu refused (%s)", static_cast<unsigned long long>(c.rejected[i]),
                    devio::reject_name(static_cast<devio::Reject>(i)));
    std::printf("\n");
    if (hijacked || far_futured || flooded)
      std::printf("vfix emulate slave: attacks: hijack %llu forged states sent, %llu datagrams got "
                  "back; far-future %llu sent; flood %llu sent\n",
                  static_cast<unsigned long long>(c.hijack_sent),
                  static_cast<unsigned long long>(c.hijack_received),
                  static_cast<unsigned long long>(c.far_future_sent),
                  static_cast<unsigned long long>(c.flood_sent));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfix emulate slave: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace vfix::cli
