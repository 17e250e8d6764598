// vfix plot BAG --out FILE.png: a recorded session (`vfix run --record`,
// or a study trial's bag) drawn as one PNG (docs/recording.md, "vfix
// plot"): force over time (the master's, each fixture's, the slave's),
// the master tool's distance over time to the surface and to the path, and
// the traced paths against the target curve. The distances and the target
// come from the scene's models: those of the script the bag names
// (/vfix/session/script, written by --record), or of --script; --curve
// takes a curve file instead.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/plugin_env.hpp"
#include "cli/script_models.hpp"
#include "core/regular_file.hpp"
#include "dsl/compile.hpp"
#include "model/model.hpp"
#include "model/model_library.hpp"
#include "record/trial_bag.hpp"
#include "record/trial_recorder.hpp"
#include "scene/scene_models.hpp"
#include "study/figures.hpp"
#include "study/session_plot.hpp"

namespace vfix::cli {

namespace {

namespace fs = std::filesystem;

// What the distances and the target are measured against.
struct PlotModels {
  std::shared_ptr<SceneModels> scene;    // a script's, or null
  model::ModelLibrary own;               // --curve FILE's
  const model::Model* surface = nullptr;
  const model::Model* curve = nullptr;
  std::string surface_name, curve_name, script;
};

bool names_a_curve(const SceneSpec& spec, const std::string& name) {
  for (const CurveSpec& c : spec.curves)
    if (c.name == name) return true;
  return false;
}

// The script's models (script_models.hpp), into `m`.
bool load_script_models(const fs::path& script, const std::vector<std::string>& plugin_dirs,
                        PlotModels& m, std::optional<SceneSpec>& spec, std::string* why) {
  ScriptModels sm;
  if (!cli::load_script_models(script, plugin_dirs, sm, why)) return false;
  m.scene = std::move(sm.scene);
  m.script = std::move(sm.script);
  spec = std::move(sm.spec);
  return true;
}

const char* kUsage = "BAG --out FILE.png [options]";

}  // namespace

int cmd_plot(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"out", true, false, "the PNG to write (required)"},
      {"script", true, false,
       "take the models from SCRIPT (default: the script the bag names, /vfix/session/script)"},
      {"surface", true, false, "the surface model the distance is to (default: the target curve's "
                               "surface, else the script's first)"},
      {"curve", true, false,
       "the target curve: a curve model of the script (default: its first that is not a scan "
       "plan), or a curve file FILE[,units=mm][,fit=spline|bernstein|polyline]"},
      {"width", true, false, "pixels (default 1200)"},
      {"height", true, false, "pixels (default 800)"},
      {"plugins", true, true, "also scan DIR for plugins (to compile the script)"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix plot: %s\n", why.c_str());
    return 2;
  };
  auto fail = [&](const std::string& why) {
    std::fprintf(stderr, "vfix plot: %s\n", why.c_str());
    return 1;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf("%s", usage("plot", kUsage, specs).c_str());
    std::printf(
        "\nDraws a recorded session (vfix run --record BAG, or a study trial's bag): force over\n"
        "time (the master's, each fixture's, the slave's), the master tool's distance to the\n"
        "surface and to the path, and the traced paths against the target curve.\n");
    return 0;
  }
  if (args->positional().empty()) return fail_usage(std::string("which bag? (vfix plot ") + kUsage + ")");
  if (args->positional().size() > 1)
    return fail_usage("unexpected argument '" + args->positional()[1] + "' (one bag at a time)");
  const auto out = args->value("out");
  if (!out) return fail_usage("--out FILE.png is required (where to write the picture)");
  // Said now, not after the bag is read and the models are loaded.
  if (const std::optional<FileError> bad = check_output_file(*out))
    return fail_usage("--out '" + *out + "': " + bad->message);
  int size[2] = {1200, 800};
  const char* dims[2] = {"width", "height"};
  for (int i = 0; i < 2; ++i)
    if (args->value(dims[i])) {
      const auto v = args->number(dims[i], study::kMinSessionFigure, study::kMaxSessionFigure, &error);
      if (!v) return fail_usage(error);
      if (*v != std::floor(*v)) return fail_usage(std::string("--") + dims[i] + " must be whole pixels");
      size[i] = static_cast<int>(*v);
    }
  const fs::path bag_path = args->positional().front();

  record::BagReadError read_error;
  const std::optional<record::TrialBag> bag = record::read_trial_bag(bag_path, &read_error);
  if (!bag) return fail(read_error.text());
  if (const std::string why = no_master_side(bag_path, *bag, "plot"); !why.empty()) return fail(why);

  // The models: --script, else the script the bag names.
  PlotModels m;
  std::optional<SceneSpec> spec;
  std::string why;
  const std::vector<std::string> plugin_dirs = args->values("plugins");
  if (const auto s = args->value("script")) {
    if (!load_script_models(*s, plugin_dirs, m, spec, &why)) return fail("--script: " + why);
  } else if (!bag->script.empty()) {
    if (!load_script_models(bag->script, plugin_dirs, m, spec, &why))
      return fail(bag_path.string() + " was recorded from " + bag->script +
                  ", whose models cannot be loaded now: " + why +
                  " (pass --script SCRIPT for the scene's models)");
  }
  if (const auto c = args->value("curve")) {
    if (spec && names_a_curve(*spec, *c)) {
      m.curve_name = *c;
    } else {
      auto parsed = model::parse_curve_spec("target=" + *c, &why);
      if (!parsed) return fail("--curve '" + *c + "': " + why);
      if (!parsed->second.on_surface.empty())
        return fail("--curve '" + *c + "': on= is not taken here (the curve file is drawn as it is)");
      m.curve = m.own.load_curve("target", parsed->second, &why);
      if (m.curve == nullptr) return fail("--curve '" + *c + "': " + why);
      m.curve_name = parsed->second.path.filename().string();
    }
  }
  if (spec) {
    if (m.curve == nullptr && m.curve_name.empty())
      for (const CurveSpec& c : spec->curves)
        if (c.plan.spacing <= 0) {
          m.curve_name = c.name;
          break;
        }
    if (m.curve == nullptr && !m.curve_name.empty()) {
      m.curve = m.scene->library.find(m.curve_name);
      for (const CurveSpec& c : spec->curves)
        if (c.name == m.curve_name && m.surface_name.empty()) m.surface_name = c.source.on_surface;
    }
    if (const auto s = args->value("surface")) {
      m.surface_name = *s;
      const model::Model* found = m.scene->library.find(*s);
      if (found == nullptr || found->model_kind() != VFIX_MODEL_SURFACE) {
        std::string names;
        for (const SurfaceSpec& sf : spec->surfaces) names += (names.empty() ? "" : ", ") + sf.name;
        return fail("--surface '" + *s + "': the script has no surface model of that name (it has: " +
                    (names.empty() ? std::string("none") : names) + ")");
      }
    }
    if (m.surface_name.empty() && !spec->surfaces.empty()) m.surface_name = spec->surfaces.front().name;
    if (!m.surface_name.empty()) m.surface = m.scene->library.find(m.surface_name);
  } else if (args->value("surface")) {
    return fail("--surface needs the scene's models: the bag names no script; pass --script SCRIPT");
  }

  // The series.
  study::SessionFigure fig;
  const std::size_t n = bag->ticks();
  fig.t = bag->t;
  const auto norm = [](const record::TrialBag::V3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
  // Drawn first and thick: a mode whose master force is its fixtures' sum
  // shows them on top of it, the master's black around them.
  study::PlotSeries master_f{"master", 0x000000, {}, 0, 3};
  master_f.v.reserve(n);
  for (const auto& f : bag->master_f) master_f.v.push_back(norm(f));
  fig.force.push_back(std::move(master_f));
  for (std::size_t k = 0; k < bag->fixture_labels.size(); ++k) {
    study::PlotSeries s{bag->fixture_labels[k], study::FigureColours::subject(k), {}, 0};
    s.v.reserve(n);
    for (const auto& f : bag->fixture_f[k]) s.v.push_back(norm(f));
    fig.force.push_back(std::move(s));
  }
  if (!bag->slave_f.empty()) {
    study::PlotSeries s{"slave (measured)", 0x7F7F7F, {}, 6};
    s.v.reserve(n);
    for (const auto& f : bag->slave_f) s.v.push_back(norm(f));
    fig.force.push_back(std::move(s));
  }
  const auto vec = [](const record::TrialBag::V3& v) { return Vec3(v[0], v[1], v[2]); };
  for (const auto& p : bag->master_p) fig.master.push_back(vec(p));
  for (const auto& p : bag->slave_p) fig.slave.push_back(vec(p));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // One distance series per model: `query` gives the distance in metres or NaN.
  const auto distance_series = [&](std::string label, uint32_t colour, auto query) {
    study::PlotSeries s{std::move(label), colour, {}, 0};
    s.v.reserve(n);
    for (const Vec3& p : fig.master) s.v.push_back(query(p) * 1e3);
    fig.distance.push_back(std::move(s));
  };
  if (m.surface != nullptr) {
    vfix_query_cache cache{};
    distance_series("to " + m.surface_name + " (signed)", 0x1F77B4, [&](const Vec3& p) {
      vfix_surface_point sp{};
      sp.struct_size = sizeof sp;
      return m.surface->closest_surface(p.data(), &cache, &sp) == 0 ? sp.signed_distance : nan;
    });
  }
  if (m.curve != nullptr) {
    vfix_query_cache cache{};
    distance_series("to " + m.curve_name, 0xD62728, [&](const Vec3& p) {
      vfix_curve_point cp{};
      cp.struct_size = sizeof cp;
      return m.curve->closest_curve(p.data(), &cache, &cp) == 0 ? cp.distance : nan;
    });
    if (const model::CurveSnapshot* c = m.curve->curve_now()) fig.target = c->curve.vertices();
    fig.target_label = "target: " + m.curve_name;
  }
  if (fig.distance.empty())
    fig.distance_note = m.script.empty() && !args->value("curve")
                            ? "no models: the bag names no script (pass --script SCRIPT)"
                            : "the scene has no surface or curve model";
  fig.modes = bag->modes;
  char title[256];
  std::snprintf(title, sizeof title, "%s: %.3f s, %zu ticks", bag_path.filename().string().c_str(),
                n > 1 ? bag->t.back() - bag->t.front() : 0.0, n);
  fig.title = title;

  const study::RgbImage img = study::plot_session(fig, size[0], size[1]);
  if (!study::write_png(*out, img, &why)) return fail(why);
  std::printf("vfix plot: wrote %s (%d x %d): %zu ticks, %zu fixture(s)%s%s\n", out->c_str(), img.width,
              img.height, n, bag->fixture_labels.size(),
              m.script.empty() ? "" : ", models from ", m.script.c_str());
  return 0;
}

}  // namespace vfix::cli
