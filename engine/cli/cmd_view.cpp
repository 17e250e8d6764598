// vfix view BAG: a recorded session (`vfix run --record BAG`, or a study
// trial's bag) replayed in the live view's page, with a timeline to scrub
// (docs/view.md, "Replay"). The scene's models come from the script the
// bag names (/vfix/session/script), or --script, loaded as `vfix plot`
// loads them; the frames from the bag's ticks (view/replay_view.hpp).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/script_models.hpp"
#include "model/model.hpp"
#include "model/model_library.hpp"
#include "record/trial_bag.hpp"
#include "view/live_view.hpp"
#include "view/replay_view.hpp"

namespace vfix::cli {

namespace {

std::atomic<bool> g_view_stop{false};
void on_view_signal(int) { g_view_stop.store(true); }

const char* kViewUsage = "BAG [--view HOST:PORT] [--script SCRIPT] [options]";

}  // namespace

int cmd_view(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"view", true, false,
       "HOST:PORT to serve the page on (default 127.0.0.1:8765; PORT 0: any free one; a "
       "non-loopback HOST needs the token printed at start)"},
      {"script", true, false,
       "take the models from SCRIPT (default: the script the bag names, /vfix/session/script)"},
      {"view-rate", true, false, "frames per second to the page (default 30)"},
      {"speed", true, false, "the replay's initial speed (default 1: real time)"},
      {"once", false, false,
       "end after one play-through (from the first page's connecting to the bag's end)"},
      {"plugins", true, true, "also scan DIR for plugins (to compile the script)"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix view: %s\n", why.c_str());
    return 2;
  };
  auto fail = [&](const std::string& why) {
    std::fprintf(stderr, "vfix view: %s\n", why.c_str());
    return 1;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf("%s", usage("view", kViewUsage, specs).c_str());
    std::printf(
        "\nReplays a recorded session (vfix run --record BAG, or a study trial's bag) in the\n"
        "live view's page: the scene's models, the master tool and the slave, the forces, the\n"
        "modes, with a timeline to scrub (play, pause, seek, speed). One playhead for every\n"
        "page: a seek from one moves them all. It waits at the bag's start until a page\n"
        "connects, then plays; at the end it stops there. Runs until Ctrl-C (or, with --once,\n"
        "one play-through).\n");
    return 0;
  }
  if (args->positional().empty())
    return fail_usage(std::string("which bag? (vfix view ") + kViewUsage + ")");
  if (args->positional().size() > 1)
    return fail_usage("unexpected argument '" + args->positional()[1] + "' (one bag at a time)");
  view::ReplayOptions o;
  if (!view::parse_view_address(args->value("view").value_or(""), &o.server.host, &o.server.port,
                                &error))
    return fail_usage(error);
  if (args->value("view-rate")) {
    const auto r = args->number("view-rate", 1, 240, &error);
    if (!r) return fail_usage(error);
    o.rate_hz = *r;
  }
  if (args->value("speed")) {
    const auto s = args->number("speed", 0.01, 100, &error);
    if (!s) return fail_usage(error);
    o.speed = *s;
  }
  o.once = args->flag("once");
  o.server.web_dir = view::default_web_dir();
  const std::filesystem::path bag_path = args->positional().front();

  record::BagReadError read_error;
  std::optional<record::TrialBag> bag = record::read_trial_bag(bag_path, &read_error);
  if (!bag) return fail(read_error.text());
  if (const std::string why = no_master_side(bag_path, *bag, "replay"); !why.empty())
    return fail(why);

  // The models: --script, else the script the bag names, else none.
  ScriptModels models;
  std::string why;
  const std::vector<std::string> plugin_dirs = args->values("plugins");
  view::ReplayScene scene;
  if (const auto s = args->value("script")) {
    if (!load_script_models(*s, plugin_dirs, models, &why)) return fail("--script: " + why);
  } else if (!bag->script.empty()) {
    if (!load_script_models(bag->script, plugin_dirs, models, &why))
      return fail(bag_path.string() + " was recorded from " + bag->script +
                  ", whose models cannot be loaded now: " + why +
                  " (pass --script SCRIPT for the scene's models)");
  } else {
    scene.note = "no models: the bag names no script (vfix view BAG --script SCRIPT shows them)";
  }
  if (models.scene) {
    scene.library = &models.scene->library;
    std::string surface, curve;
    default_distance_targets(*models.spec, &surface, &curve);
    if (!surface.empty()) scene.surface = models.scene->library.find(surface);
    if (!curve.empty()) scene.curve = models.scene->library.find(curve);
    for (const std::string& label : bag->fixture_labels) {
      std::string plugin;
      for (const FixtureSpec& f : models.spec->fixtures)
        if (f.name == label) plugin = f.plugin.plugin;
      scene.fixture_plugins.push_back(plugin);
    }
    scene.scan_plans = view::scan_plans_of(*models.spec);
    if (scene.library->models().empty()) scene.note = models.script + " has no models";
  }
  o.script = models.script.empty() ? bag->script : models.script;

  const std::size_t ticks = bag->ticks();
  const double span = bag->t.back() - bag->t.front();
  auto replay = view::ReplayView::start(std::move(o), std::move(*bag), std::move(scene), &error);
  if (!replay) return fail("--view: " + error);
  std::fprintf(stderr, "vfix: replay of %s (%.3f s, %zu ticks) at %s\n", bag_path.string().c_str(),
               span, ticks, replay->url().c_str());
  if (!models.script.empty()) std::fprintf(stderr, "vfix: models from %s\n", models.script.c_str());
  std::signal(SIGINT, on_view_signal);
  std::signal(SIGTERM, on_view_signal);
  while (!g_view_stop.load() && !replay->finished())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const bool replayed = replay->finished();
  replay->stop(replayed ? "replayed" : "stopped");
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const view::ReplayCounters c = replay->counters();
  std::printf("vfix view: %llu client%s, %llu frames made, %llu sent, %llu dropped, %llu seek%s%s\n",
              static_cast<unsigned long long>(c.server.clients), c.server.clients == 1 ? "" : "s",
              static_cast<unsigned long long>(c.frames),
              static_cast<unsigned long long>(c.server.frames_sent),
              static_cast<unsigned long long>(c.server.frames_dropped),
              static_cast<unsigned long long>(c.seeks), c.seeks == 1 ? "" : "s",
              replayed ? ", replayed once" : "");
  return 0;
}

}  // namespace vfix::cli
