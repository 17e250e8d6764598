// vfix run SCRIPT [--seconds S] [--json] [--watch] [--no-rt] [--rt-cpu N] [--plugins DIR]
// vfix run --master NAME --slave NAME --fixture NAME... --model NAME=FILE...
//          --curve NAME=FILE... --behavior NAME... --switch T=NAME...
//          --seconds S [--rate HZ] [--json]
//
// A scene from a script (compiled by the DSL) or from flags (spec_from_flags):
// either way a SceneSpec, built and run by one session (run_session.hpp),
// which prints the rate, scene and session report.
#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/plugin_env.hpp"
#include "cli/run_session.hpp"
#include "cli/spec_from_flags.hpp"
#include "core/regular_file.hpp"
#include "dsl/compile.hpp"

namespace vfix::cli {

int cmd_run(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"master", true, false, "master device plugin (default sim_master)"},
      {"slave", true, false, "slave device plugin (default sim_slave; 'none' for no slave)"},
      {"fixture", true, true, "fixture plugin rendered on the master (repeatable)"},
      {"behavior", true, true,
       "behaviour plugin, one mode each (repeatable); the first is the start mode. Without "
       "one, the master feels the fixtures and the slave follows the master"},
      {"switch", true, true,
       "T=BEHAVIOR: switch to that mode T seconds into the run (repeatable)"},
      {"ramp", true, false, "mode-switch ramp time in s (default 0.5)"},
      {"combine", true, false,
       "how the fixtures combine: sum (default) or priority (the first active one wins)"},
      {"model", true, true,
       "surface model NAME=FILE[,units=mm][,backend=vfix|embree|cgal] (repeatable)"},
      {"curve", true, true,
       "curve model NAME=FILE.csv[,units=mm][,fit=spline|bernstein|polyline][,order=N]"
       "[,on=SURFACE] (repeatable)"},
      {"seconds", true, false,
       "run time in s (default 10; a script runs until a stop rule or Ctrl-C)"},
      {"rate", true, false, "loop rate in Hz, 100 to 20000 (default 1000)"},
      {"free-run", false, false, "no sleeping: report the highest sustainable rate"},
      {"sim-time", false, false,
       "simulated time: ticks back to back, each one period later (simulated devices only)"},
      {"save-models", true, false, "write the models update(...) changed to DIR at the end"},
      {"record", true, false,
       "record both sides to a rosbag: the exploration data set (slave pose, force, contact, "
       "normal) and every tick's master pose and force, each fixture's force, the mode and "
       "events (vfix plot draws it)"},
      {"record-trial", true, false,
       "record only a study trial's topics (the --record bag without the exploration's; "
       "vfix study's trials) to a rosbag"},
      {"set", true, true,
       "plugin.param=value (repeatable), with its unit where the parameter has one, as in a "
       "script: wall.stiffness=800N/m; a bare number there is refused. A vector: "
       "\"sim_master.centre=(30, 30, 13.5) mm\""},
      {"watchdog", true, false, "device silence in s after which force is zeroed"},
      {"watch", false, false,
       "with SCRIPT: reload it when its files change (devices and rate need a restart)"},
      {"simulate", false, false,
       "with SCRIPT: run its `simulate` stand-ins in place of its devices (a dry run of a "
       "hardware script on simulated devices)"},
      {"guardian", true, false,
       "PATH: use the guardian service listening on PATH; off: run without one (default: start "
       "vfix-guardian, which zeroes the networked devices if vfix dies or stalls)"},
      {"plugins", true, true, "also scan DIR for plugins"},
      {"no-rt", false, false, "do not ask for SCHED_FIFO and mlockall (asked by default)"},
      {"rt-cpu", true, false, "pin the haptic thread to this CPU"},
      {"allow-rt-violations", false, false,
       "a plugin that allocates, locks or throws on the haptic thread only warns (without "
       "it the run exits with status 4, naming the plugin)"},
      {"json", false, false, "print the report as JSON"},
      {"view", true, false,
       "[HOST:PORT] serve a live view of the run in the browser (default 127.0.0.1:8765; a "
       "non-loopback HOST needs the token printed at start)"},
      {"view-rate", true, false, "the live view's frames per second (default 30)"},
      {"view-wait", false, false,
       "with --view: start the run once a page has connected (it then sees the first tick)"},
      {"view-allow-changes", false, false,
       "let the page change fixtures' and behaviours' parameters: each change is checked as "
       "a script's value is and swapped in, ramped, as a --watch reload is (docs/view.md)"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  // --view's address is optional: `--view` alone, before another option, a
  // script or the end, is the default address.
  std::vector<std::string> words(argv, argv + argc);
  for (std::size_t i = 2; i < words.size(); ++i) {
    if (words[i] != "--view") continue;
    const bool address = i + 1 < words.size() && words[i + 1].rfind("--", 0) != 0 &&
                         (words[i + 1].find(':') != std::string::npos ||
                          words[i + 1].find_first_not_of("0123456789") == std::string::npos);
    if (address) {
      words[i] += "=" + words[i + 1];
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    } else {
      words[i] += "=";
    }
  }
  std::vector<char*> view_argv;
  for (std::string& w : words) view_argv.push_back(w.data());
  argc = static_cast<int>(view_argv.size());
  argv = view_argv.data();
  auto args = Args::parse(argc, argv, 2, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix run: %s\n", why.c_str());
    return 2;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf("%s", usage("run", "[SCRIPT.vfx] [options]", specs).c_str());
    std::printf(
        "\nExit status: 0 ran; 1 the scene could not be built or run (a file, a device, an "
        "engine invariant); 2 usage, or a command-line scene the plugins refuse; 4 ran, but a "
        "plugin allocated, locked or threw on the haptic thread (named on stderr; "
        "--allow-rt-violations keeps 0).\n");
    return 0;
  }
  if (args->positional().size() > 1)
    return fail_usage("unexpected argument '" + args->positional()[1] + "' (one script at most)");
  const bool script_mode = !args->positional().empty();
  if (script_mode) {
    // The script says what the scene is; a flag that says it too would
    // leave two answers.
    for (const std::string& flag : scene_flag_names())
      if (args->flag(flag))
        return fail_usage("a script and --" + flag +
                          " do not mix: the script describes the scene (edit it instead)");
  } else if (args->flag("watch")) {
    return fail_usage("--watch needs a script to watch (vfix run SCRIPT.vfx --watch)");
  }
  if (!script_mode && args->flag("simulate"))
    return fail_usage("--simulate needs a script (its `simulate` statements name the stand-ins)");

  SessionOptions session;
  LoopConfig& config = session.loop;
  config.seconds = script_mode ? 0 : 10;
  if (auto s = args->number("seconds", 0.001, 1e6, &error)) config.seconds = *s;
  if (!error.empty()) return fail_usage(error);
  config.free_run = args->flag("free-run");
  config.sim_time = args->flag("sim-time");
  if (config.free_run && config.sim_time)
    return fail_usage("--free-run and --sim-time do not mix (wall-clock or simulated time)");
  if (auto dir = args->value("save-models")) session.save_models = *dir;
  if (auto bag = args->value("record")) {
    // Said now, not after the plugins and models are loaded.
    if (const std::optional<FileError> bad = check_output_file(*bag))
      return fail_usage("--record '" + *bag + "': " + bad->message);
    session.record = *bag;
  }
  if (auto bag = args->value("record-trial")) {
    if (const std::optional<FileError> bad = check_output_file(*bag))
      return fail_usage("--record-trial '" + *bag + "': " + bad->message);
    session.record_trial = *bag;
    if (!session.record.empty())
      return fail_usage("--record already records the trial topics; --record-trial is for a bag "
                        "of the trial topics alone: give one of them");
  }
  // Real-time scheduling and locked memory are used when permitted and
  // reported when refused, never fatal: a haptic loop should ask for them.
  // Not in free run: a thread that never sleeps exhausts the kernel's RT
  // bandwidth (sched_rt_runtime_us) and is throttled for tens of ms a second.
  config.rt.fifo = !args->flag("no-rt") && !config.free_run && !config.sim_time;
  config.rt.lock_memory = !args->flag("no-rt");
  if (auto c = args->number("rt-cpu", 0, 1023, &error)) config.rt.cpu = static_cast<int>(*c);
  if (!error.empty()) return fail_usage(error);
  if (auto g = args->value("guardian")) {
    if (g->empty()) return fail_usage("--guardian: expected a socket path or off");
    session.guardian = *g;
  }
  session.json = args->flag("json");
  session.allow_rt_violations = args->flag("allow-rt-violations");
  session.watch = args->flag("watch");
  if (args->flag("view")) session.view = args->value("view").value_or("");
  if (auto r = args->number("view-rate", 1, 240, &error)) session.view_rate_hz = *r;
  if (!error.empty()) return fail_usage(error);
  if (!args->flag("view") && (args->flag("view-rate") || args->flag("view-allow-changes") ||
                              args->flag("view-wait")))
    return fail_usage("--view-rate, --view-wait and --view-allow-changes need --view");
  session.view_wait = args->flag("view-wait");
  session.view_allow_changes = args->flag("view-allow-changes");
  session.status_line = !session.json && isatty(STDERR_FILENO) != 0;

  Registry registry;
  if (!script_mode) {
    session.scanned_dirs = load_plugins(registry, args->values("plugins"));
    print_refusals(registry);
    std::optional<SceneSpec> spec = spec_from_flags(*args, registry, &error);
    if (!spec) return fail_usage(error);
    return run_session(registry, std::move(*spec), std::move(session));
  }

  const std::filesystem::path script = args->positional().front();
  session.script = script;
  session.scanned_dirs =
      load_plugins(registry, args->values("plugins"), dsl::needed_plugin_dirs(script));
  print_refusals(registry);
  session.compiled_at = std::filesystem::file_time_type::clock::now();
  dsl::CompileResult compiled = dsl::compile_file(script, registry);
  // Warnings too go to stderr, and the run goes on. Their summary waits
  // for the scene's build, so that a build error and the warnings end in
  // one summary line, as `vfix check` prints them.
  if (!compiled.ok()) {
    std::fprintf(stderr, "%s", compiled.render().c_str());
    return 1;
  }
  for (const dsl::Diagnostic& d : compiled.diagnostics) {
    std::fprintf(stderr, "%s", d.render().c_str());
    session.compile_warnings += d.severity == dsl::Severity::kWarning;
  }
  if (args->flag("simulate")) {
    session.simulate = true;
    const std::vector<std::string> swapped = use_simulated_devices(*compiled.spec);
    if (swapped.empty())
      return fail_usage("--simulate: " + script.string() +
                        " has no `simulate master = ...` or `simulate slave = ...` stand-in");
    for (const std::string& s : swapped) std::fprintf(stderr, "vfix run: --simulate: %s\n", s.c_str());
  }
  return run_session(registry, std::move(*compiled.spec), std::move(session));
}

}  // namespace vfix::cli
