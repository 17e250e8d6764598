// vfix run --master NAME --slave NAME --fixture NAME... --model NAME=FILE...
//          --curve NAME=FILE... --behavior NAME... --switch T=NAME...
//          --seconds S [--rate HZ] [--json]
//
// The way to run a scene until the DSL lands: name the device, fixture and
// behaviour plugins, set their parameters with --set plugin.param=value,
// run the haptic loop (switching modes from this thread at the times
// --switch gives), print the rate and scene report.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/plugin_env.hpp"
#include "cli/scene_report.hpp"
#include "core/json_writer.hpp"
#include "loop/haptic_loop.hpp"
#include "loop/report.hpp"
#include "model/model_library.hpp"
#include "plugin/behavior_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/params.hpp"
#include "render/composition.hpp"
#include "scene/mode_set.hpp"
#include "scene/teleop_scene.hpp"

namespace vfix::cli {

namespace {

using plugin::BehaviorInstance;
using plugin::DeviceInstance;
using plugin::FixtureInstance;
using plugin::Host;
using plugin::ParamSet;
using plugin::PluginEntry;

std::atomic<HapticLoop*> g_running_loop{nullptr};

extern "C" void on_interrupt(int) {
  // Async-signal-safe: a lock-free atomic load and a relaxed store inside.
  if (HapticLoop* loop = g_running_loop.load()) loop->request_stop();
}

const char* kind_name(vfix_kind k) {
  switch (k) {
    case VFIX_KIND_FIXTURE: return "fixture";
    case VFIX_KIND_BEHAVIOR: return "behavior";
    case VFIX_KIND_DEVICE: return "device";
  }
  return "plugin";
}

// One plugin the command line names, with its parameters.
struct Named {
  std::string role;  // "master", "slave", "fixture", "behavior"
  const PluginEntry* entry = nullptr;
  std::unique_ptr<ParamSet> params;
};

const PluginEntry* resolve(const Registry& reg, vfix_kind kind, const std::string& name,
                           std::string* error) {
  if (const PluginEntry* e = reg.find(kind, name)) return e;
  *error = std::string("no ") + kind_name(kind) + " plugin named '" + name + "'";
  const auto near = reg.suggest(kind, name);
  if (!near.empty()) *error += " (did you mean '" + near.front() + "'?)";
  return nullptr;
}

// --set applies to the plugin named by its prefix: a role (master, slave) or
// a plugin name (wall, sim_master).
bool apply_set(std::vector<Named>& named, const std::string& text, std::string* error) {
  const auto dot = text.find('.');
  const auto eq = text.find('=');
  if (dot == std::string::npos || eq == std::string::npos || dot > eq) {
    *error = "--set '" + text + "': expected plugin.param=value (e.g. wall.stiffness=800)";
    return false;
  }
  const std::string target = text.substr(0, dot);
  bool applied = false;
  for (Named& n : named) {
    if (n.role != target && n.entry->desc->name != target) continue;
    if (!n.params->parse_assignment(text.substr(dot + 1), error)) return false;
    applied = true;
  }
  if (!applied) {
    *error = "--set '" + text + "': no plugin or role named '" + target + "' in this run";
    return false;
  }
  return true;
}

// --switch T=NAME: at T seconds (an optional trailing 's'), switch to the
// behaviour NAME.
struct TimedSwitch {
  double t = 0;
  std::string mode;
};

std::optional<TimedSwitch> parse_switch(const std::string& text, std::string* error) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    *error = "--switch '" + text + "': expected SECONDS=BEHAVIOR (e.g. 5=position_following)";
    return std::nullopt;
  }
  std::string when = text.substr(0, eq);
  if (!when.empty() && when.back() == 's') when.pop_back();
  char* end = nullptr;
  const double t = std::strtod(when.c_str(), &end);
  if (when.empty() || end != when.c_str() + when.size() || !(t >= 0) || !std::isfinite(t)) {
    *error = "--switch '" + text + "': '" + text.substr(0, eq) +
             "' is not a time in seconds (e.g. 5 or 2.5s)";
    return std::nullopt;
  }
  return TimedSwitch{t, text.substr(eq + 1)};
}

}  // namespace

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
      {"seconds", true, false, "run time in s (default 10)"},
      {"rate", true, false, "loop rate in Hz, 100 to 20000 (default 1000)"},
      {"free-run", false, false, "no sleeping: report the highest sustainable rate"},
      {"set", true, true, "plugin.param=value, with a unit where the parameter has one"},
      {"watchdog", true, false, "device silence in s after which force is zeroed"},
      {"plugins", true, true, "also scan DIR for plugins"},
      {"no-rt", false, false, "do not ask for SCHED_FIFO and mlockall (asked by default)"},
      {"rt-cpu", true, false, "pin the haptic thread to this CPU"},
      {"json", false, false, "print the report as JSON"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix run: %s\n", why.c_str());
    return 2;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf("%s", usage("run", "[options]", specs).c_str());
    return 0;
  }
  if (!args->positional().empty())
    return fail_usage("unexpected argument '" + args->positional().front() + "'");

  LoopConfig config;
  config.seconds = 10;
  if (auto s = args->number("seconds", 0.001, 1e6, &error)) config.seconds = *s;
  if (!error.empty()) return fail_usage(error);
  if (auto r = args->number("rate", 100, 20000, &error)) config.rate_hz = *r;
  if (!error.empty()) return fail_usage(error);
  config.free_run = args->flag("free-run");
  // Real-time scheduling and locked memory are used when permitted and
  // reported when refused, never fatal: a haptic loop should ask for them.
  // Not in free run: a thread that never sleeps exhausts the kernel's RT
  // bandwidth (sched_rt_runtime_us) and is throttled for tens of ms a second.
  config.rt.fifo = !args->flag("no-rt") && !config.free_run;
  config.rt.lock_memory = !args->flag("no-rt");
  if (auto c = args->number("rt-cpu", 0, 1023, &error)) config.rt.cpu = static_cast<int>(*c);
  if (!error.empty()) return fail_usage(error);
  SceneOptions scene_options;
  if (auto w = args->number("watchdog", 0.001, 10, &error)) scene_options.watchdog_s = *w;
  if (!error.empty()) return fail_usage(error);

  const std::string combine = args->value("combine").value_or("sum");
  if (combine != "sum" && combine != "priority")
    return fail_usage("--combine '" + combine + "' is unknown (expected sum or priority)");

  Registry registry;
  load_plugins(registry, args->values("plugins"));
  print_refusals(registry);

  std::vector<Named> named;
  auto add = [&](const std::string& role, vfix_kind kind, const std::string& name) {
    const PluginEntry* e = resolve(registry, kind, name, &error);
    if (e == nullptr) return false;
    named.push_back(Named{role, e, std::make_unique<ParamSet>(*e->desc)});
    return true;
  };
  if (!add("master", VFIX_KIND_DEVICE, args->value("master").value_or("sim_master")))
    return fail_usage(error);
  const std::string slave_name = args->value("slave").value_or("sim_slave");
  if (slave_name != "none" && !add("slave", VFIX_KIND_DEVICE, slave_name)) return fail_usage(error);
  for (const auto& f : args->values("fixture"))
    if (!add("fixture", VFIX_KIND_FIXTURE, f)) return fail_usage(error);
  for (const auto& b : args->values("behavior")) {
    for (const Named& n : named)
      if (n.role == "behavior" && n.entry->desc->name == b)
        return fail_usage("--behavior '" + b + "' is given twice");
    if (!add("behavior", VFIX_KIND_BEHAVIOR, b)) return fail_usage(error);
  }
  std::vector<TimedSwitch> switches;
  for (const auto& text : args->values("switch")) {
    auto sw = parse_switch(text, &error);
    if (!sw) return fail_usage(error);
    bool known = false;
    for (const Named& n : named) known = known || (n.role == "behavior" && n.entry->desc->name == sw->mode);
    if (!known)
      return fail_usage("--switch '" + text + "': '" + sw->mode +
                        "' is not one of this run's --behavior modes");
    switches.push_back(*sw);
  }
  std::stable_sort(switches.begin(), switches.end(),
                   [](const TimedSwitch& a, const TimedSwitch& b) { return a.t < b.t; });
  double ramp_s = 0.5;
  if (auto r = args->number("ramp", 0.001, 60, &error)) ramp_s = *r;
  if (!error.empty()) return fail_usage(error);
  for (const auto& s : args->values("set"))
    if (!apply_set(named, s, &error)) return fail_usage(error);

  // Models first: fixtures bind theirs by name when they are created.
  model::ModelLibrary models;
  for (const auto& spec : args->values("model")) {
    auto parsed = model::parse_surface_spec(spec, &error);
    if (!parsed) return fail_usage(error);
    if (models.load_surface(parsed->first, parsed->second, &error) == nullptr) {
      std::fprintf(stderr, "vfix run: %s\n", error.c_str());
      return 1;
    }
  }
  for (const auto& spec : args->values("curve")) {
    auto parsed = model::parse_curve_spec(spec, &error);
    if (!parsed) return fail_usage(error);
    if (models.load_curve(parsed->first, parsed->second, &error) == nullptr) {
      std::fprintf(stderr, "vfix run: %s\n", error.c_str());
      return 1;
    }
  }

  Host host;
  host.set_models(&models);
  std::optional<DeviceInstance> master, slave;
  std::vector<FixtureInstance> fixtures;
  std::vector<BehaviorInstance> behaviors;
  behaviors.reserve(named.size());  // ModeSet keeps pointers into it
  for (Named& n : named) {
    if (n.role == "fixture") {
      auto f = FixtureInstance::create(*n.entry, *n.params, host, &error);
      if (!f) return fail_usage(error);
      fixtures.push_back(std::move(*f));
      continue;
    }
    if (n.role == "behavior") {
      auto b = BehaviorInstance::create(*n.entry, *n.params, host, &error);
      if (!b) return fail_usage(error);
      if ((b->info().flags & VFIX_BEHAVIOR_NEEDS_SLAVE) != 0 && slave_name == "none")
        return fail_usage("behavior '" + std::string(b->name()) + "' needs a slave (--slave none)");
      behaviors.push_back(std::move(*b));
      continue;
    }
    auto d = DeviceInstance::create(*n.entry, *n.params, host, &error);
    if (!d) return fail_usage(std::string(n.entry->desc->name) + ": " + error);
    if (!d->configure(&error) || !d->activate(&error)) {
      std::fprintf(stderr, "vfix run: %s %s: %s\n", n.role.c_str(), n.entry->desc->name,
                   error.c_str());
      return 1;
    }
    (n.role == "master" ? master : slave) = std::move(d);
  }

  // The fixtures, as the DSL will compose them: summed, or the first active
  // one in the order given (curve following before surface following).
  render::Composition composition;
  std::vector<render::Composition::NodeId> leaves;
  for (auto& f : fixtures) {
    leaves.push_back(composition.leaf(
        render::ElementSource{&f,
                              [](void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                                 uint32_t capacity) noexcept {
                                return static_cast<FixtureInstance*>(self)->evaluate(in, out,
                                                                                     capacity);
                              }},
        std::string(f.name())));
  }
  if (combine == "priority") {
    composition.priority(std::move(leaves));
  } else {
    composition.sum(std::move(leaves));
  }
  scene_options.max_elements =
      std::max<uint32_t>(1, scene_options.max_elements_per_fixture *
                                static_cast<uint32_t>(fixtures.size()));
  TeleopScene scene(*master, slave ? &*slave : nullptr, composition, scene_options);
  ModeSet modes(ramp_s);
  for (auto& b : behaviors)
    if (!modes.add(std::string(b.name()), b, &error)) return fail_usage(error);
  if (modes.size() > 0) scene.set_modes(&modes);

  std::unique_ptr<HapticLoop> loop;
  try {
    loop = std::make_unique<HapticLoop>(config);
  } catch (const std::exception& e) {
    return fail_usage(e.what());
  }

  // The loop runs on its own thread; this one drains the plugins' log queue
  // so that a plugin's message never makes the haptic thread wait.
  g_running_loop.store(loop.get());
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  LoopReport report;
  std::atomic<bool> done{false};
  std::thread runner([&] {
    report = loop->run(scene);
    done.store(true);
  });
  auto drain = [&] {
    host.drain([](int level, std::string_view text) {
      std::fprintf(stderr, "vfix: [%s] %.*s\n", level >= VFIX_LOG_ERROR ? "error"
                                               : level >= VFIX_LOG_WARN ? "warn" : "info",
                   static_cast<int>(text.size()), text.data());
    });
  };
  // Mode switches are requested from this thread, as the behaviour
  // selection process does (the haptic thread performs them between ticks).
  const auto started = std::chrono::steady_clock::now();
  std::size_t next_switch = 0;
  while (!done.load()) {
    drain();
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    while (next_switch < switches.size() && switches[next_switch].t <= elapsed)
      modes.request(switches[next_switch++].mode);
    std::this_thread::sleep_for(std::chrono::milliseconds(switches.empty() ? 20 : 5));
  }
  runner.join();
  g_running_loop.store(nullptr);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  master->deactivate(&error);
  if (slave) slave->deactivate(&error);
  drain();

  std::vector<RunPlugin> plugins;
  for (const Named& n : named)
    plugins.push_back(RunPlugin{n.role, n.entry->desc->name, n.entry->desc->version});
  if (args->flag("json")) {
    JsonWriter w;
    w.begin_object();
    w.key("loop");
    write_report_json(w, report);
    w.key("scene");
    write_scene_json(w, scene, plugins, &modes);
    w.end_object();
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("%s", format_report_text(report).c_str());
    std::printf("%s", format_scene_text(scene, plugins, &modes).c_str());
  }
  return 0;
}

}  // namespace vfix::cli
