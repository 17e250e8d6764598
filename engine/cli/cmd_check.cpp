// vfix check SCRIPT [--json] [--plugins DIR]
//
// Compiles a script against the plugins it would run with, then prepares
// its scene as `vfix run` does and destroys it (cli/scene_check.hpp): the
// models loaded (meshes read and repaired, curves fitted, scan plans
// planned), every device, fixture and behaviour instance created with its
// parameters, the composition, modes and rules resolved. Only opening the
// devices is left out: no socket, link or guardian, nothing switched on.
// So a script check passes starts; what it may still meet is a device that
// does not answer. Errors (rendered, every compiler error, then the first
// that preparing the scene found) on stderr and exit 1; otherwise the
// compiled scene on stdout (text, or JSON with --json) and exit 0, warnings
// on stderr. The cost is run's start-up: a mesh of a million triangles
// takes seconds to load and repair.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/plugin_env.hpp"
#include "cli/scene_check.hpp"
#include "cli/spec_text.hpp"
#include "cli/study_text.hpp"
#include "core/json_writer.hpp"
#include "dsl/compile.hpp"

namespace vfix::cli {

namespace {

const char* severity_name(dsl::Severity s) {
  switch (s) {
    case dsl::Severity::kError: return "error";
    case dsl::Severity::kWarning: return "warning";
    case dsl::Severity::kNote: return "note";
  }
  return "note";
}

void write_diagnostics_json(JsonWriter& w, const std::vector<dsl::Diagnostic>& diagnostics) {
  w.key("diagnostics").begin_array();
  for (const dsl::Diagnostic& d : diagnostics) {
    w.begin_object().field("severity", severity_name(d.severity)).field("file", d.file);
    w.field("line", static_cast<uint64_t>(d.line)).field("column", static_cast<uint64_t>(d.column));
    w.field("summary", d.summary).field("detail", d.detail).end_object();
  }
  w.end_array();
}

}  // namespace

int cmd_check(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"json", false, false, "print the compiled scene (or the diagnostics) as JSON"},
      {"plugins", true, true, "also scan DIR for plugins"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix check: %s\n", why.c_str());
    return 2;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf(
        "%s",
        (usage("check", "SCRIPT.vfx [options]", specs) +
         "\n"
         "Compiles the script, then builds its scene as `vfix run` does and destroys it:\n"
         "loads the models (reads and repairs each mesh, fits each curve, plans each scan),\n"
         "reads every file the script names, and creates every device, fixture and\n"
         "behaviour with its parameters, so that every value a plugin checks is checked.\n"
         "Only the devices are not opened (no socket, no link, nothing switched on): a\n"
         "script check passes starts, unless a device does not answer. The cost is run's\n"
         "start-up: a mesh of a million triangles takes seconds to load.\n"
         "Exit status: 0 ok, 1 errors (shown on stderr), 2 usage.\n")
            .c_str());
    return 0;
  }
  if (args->positional().empty()) return fail_usage("which script? (vfix check SCRIPT.vfx)");
  if (args->positional().size() > 1)
    return fail_usage("unexpected argument '" + args->positional()[1] + "' (one script at a time)");
  const std::filesystem::path script = args->positional().front();

  Registry registry;
  std::vector<std::filesystem::path> scanned =
      load_plugins(registry, args->values("plugins"), dsl::needed_plugin_dirs(script));
  print_refusals(registry);
  const dsl::CompileResult compiled = dsl::compile_file(script, registry);
  // Each diagnostic as it is found; one summary line at the end, for the
  // compiler's and the scene build's together.
  for (const dsl::Diagnostic& d : compiled.diagnostics) std::fprintf(stderr, "%s", d.render().c_str());

  // The scene as run would build it, short of opening the devices. A study
  // script's trial scene is the one its trials run.
  std::vector<dsl::Diagnostic> diagnostics = compiled.diagnostics;
  uint32_t errors = compiled.error_count;
  if (compiled.ok()) {
    {
      BuildError refused;
      const std::optional<PreparedScene> prepared =
          prepare_for_check(*compiled.spec, registry, &refused);
      if (!prepared) {
        report_build_error(refused, diagnostics);
        ++errors;
      }
      // `prepared` is the scene run would start (its fixtures, composition
      // and modes live, its devices unconfigured). Its priorities are probed
      // here, where check can see a starving child before any tick; it is
      // destroyed at the end of this block, before a study's other inputs
      // are built.
      if (prepared) warn_starving_priorities(*compiled.spec, *prepared->generation, diagnostics);
    }
    if (compiled.study)
      errors += check_study_inputs(*compiled.study, *compiled.spec, registry, scanned, diagnostics);
  }
  const bool ok = errors == 0;
  uint32_t warnings = 0;
  for (const dsl::Diagnostic& d : diagnostics) warnings += d.severity == dsl::Severity::kWarning;
  std::fprintf(stderr, "%s", dsl::summary_line(errors, warnings).c_str());

  if (args->flag("json")) {
    JsonWriter w;
    w.begin_object().field("script", script.string()).field("ok", ok);
    w.field("errors", static_cast<uint64_t>(errors));
    write_diagnostics_json(w, diagnostics);
    if (ok) {
      w.key("scene");
      write_spec_json(w, *compiled.spec, &registry);
    }
    w.end_object();
    std::printf("%s\n", w.str().c_str());
  } else if (ok) {
    std::printf("%s: ok\n%s", script.string().c_str(),
                format_spec_text(*compiled.spec, &registry).c_str());
    // A study script: its design too (docs/study.md), for the study's seed.
    if (compiled.study)
      std::printf("%s", format_study_text(*compiled.study,
                                          make_design(*compiled.study, compiled.study->seed),
                                          *compiled.spec, &registry)
                            .c_str());
  }
  return ok ? 0 : 1;
}

}  // namespace vfix::cli
