// vfix conform PLUGIN.so... [--json] [--strict] [--level N] [--seed S] [--check ID]...
//              [--budget-us X] [--timeout S] [--mesh FILE --curve FILE] [--list]
//              [--set NAME=VALUE]... [--device-budget-us X] [--device-ticks N]
//
// The conformance suite: every check of engine/conform/ on each plugin
// file, each in a child process. Exit 0 when everything passes (WARN allowed
// below --strict), 1 when a check fails, 2 for bad usage.
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <random>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "conform/check.hpp"
#include "conform/reference.hpp"
#include "conform/report.hpp"
#include "conform/suite.hpp"
#include "core/json_writer.hpp"
#include "core/regular_file.hpp"
#include "plugin/suggest.hpp"

namespace vfix::cli {

namespace {

int usage_error(const std::string& message) {
  std::fprintf(stderr, "vfix conform: %s\n", message.c_str());
  return 2;
}

uint64_t fresh_seed() {
  std::random_device rd;
  return (static_cast<uint64_t>(rd()) << 32 | rd()) % 1000000000000ull;
}

}  // namespace

int cmd_conform(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"json", false, false, "print JSON instead of a table"},
      {"strict", false, false, "level 2: timing over budget FAILs (and any WARN fails the run)"},
      {"level", true, false, "strictness 0 (loads), 1 (the CI minimum, default) or 2 (strict)"},
      {"seed", true, false, "replay the random samples of an earlier run (default: a fresh seed)"},
      {"check", true, true, "run only this check (repeatable); --list names them"},
      {"budget-us", true, false, "timing: p99 budget of one evaluate in microseconds (default 20)"},
      {"timeout", true, false, "seconds one check may take before it is killed (default 30)"},
      {"set", true, true,
       "device checks: name=value over the defaults (repeatable), e.g. the peer's port; with "
       "its unit where the parameter has one (connect_timeout=0.5s), as vfix run --set"},
      {"device-budget-us", true, false,
       "device-timing: p99 budget of one read plus write in microseconds (default 100)"},
      {"device-ticks", true, false,
       "device-realtime: ticks of read and write at 1 kHz (default 2000, at least 100); "
       "device-timing times half as many"},
      {"mesh", true, false, "reference surface instead of the phantom (STL/OBJ/PLY/OFF, mm)"},
      {"curve", true, false, "reference curve CSV (mm) on --mesh instead of the ablation path"},
      {"list", false, false, "list the checks and exit"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  if (!args) return usage_error(error);
  if (args->flag("help")) {
    std::printf("%s", usage("conform", "PLUGIN.so... [options]", specs).c_str());
    return 0;
  }
  if (args->flag("list")) {
    std::printf("%s", conform::format_check_list().c_str());
    return 0;
  }

  conform::Options o;
  if (args->value("level")) {
    const auto level = args->number("level", 0, conform::kMaxLevel, &error);
    if (!level) return usage_error(error);
    if (*level != static_cast<int>(*level)) return usage_error("option '--level': expected 0, 1 or 2");
    o.level = static_cast<int>(*level);
  }
  if (args->flag("strict")) {
    if (args->value("level") && o.level != conform::kMaxLevel)
      return usage_error("--strict is level 2; it contradicts --level " + std::to_string(o.level));
    o.level = conform::kMaxLevel;
  }
  o.seed = fresh_seed();
  if (auto s = args->value("seed")) {
    const auto r = std::from_chars(s->data(), s->data() + s->size(), o.seed);
    if (r.ec != std::errc() || r.ptr != s->data() + s->size())
      return usage_error("option '--seed': expected a whole number, got '" + *s + "'");
  }
  if (args->value("budget-us")) {
    const auto b = args->number("budget-us", 0.01, 1e6, &error);
    if (!b) return usage_error(error);
    o.budget_us = *b;
  }
  for (const std::string& a : args->values("set")) {
    if (a.find('=') == std::string::npos)
      return usage_error("option '--set': expected name=value, got '" + a + "'");
    o.sets.push_back(a);
  }
  if (args->value("device-budget-us")) {
    const auto b = args->number("device-budget-us", 0.01, 1e6, &error);
    if (!b) return usage_error(error);
    o.device_budget_us = *b;
  }
  if (args->value("device-ticks")) {
    const auto n = args->number("device-ticks", conform::Options::kMinDeviceTicks, 1e7, &error);
    if (!n) return usage_error(error);
    if (*n != static_cast<int>(*n)) return usage_error("option '--device-ticks': expected a whole number");
    o.device_ticks = static_cast<int>(*n);
  }
  if (args->value("timeout")) {
    const auto t = args->number("timeout", 0.1, 3600, &error);
    if (!t) return usage_error(error);
    o.timeout_s = *t;
  }
  for (const std::string& id : args->values("check")) {
    if (conform::find_check(id) == nullptr) {
      std::vector<std::string_view> ids;
      for (const conform::Check& c : conform::all_checks()) ids.push_back(c.id);
      return usage_error("no check '" + id + "'" + plugin::did_you_mean(plugin::suggest_names(id, ids)) +
                         "; `vfix conform --list` names them");
    }
    o.checks.push_back(id);
  }
  if (args->positional().empty()) return usage_error("name at least one plugin file (PLUGIN.so)");
  std::vector<std::filesystem::path> files;
  for (const std::string& f : args->positional()) {
    std::error_code ec;
    if (!std::filesystem::exists(f, ec)) return usage_error("no such plugin file '" + f + "'");
    // Said here, with the file's name, rather than by each check's child.
    if (const std::optional<FileError> bad = check_regular_file(f))
      return usage_error("plugin file '" + f + "' " + bad->message);
    files.emplace_back(f);
  }
  const auto mesh = args->value("mesh");
  const auto curve = args->value("curve");
  if (mesh.has_value() != curve.has_value())
    return usage_error("--mesh and --curve go together (the curve must lie on the mesh)");
  const std::filesystem::path mesh_file = mesh ? std::filesystem::path(*mesh) : conform::default_mesh_file();
  const std::filesystem::path curve_file =
      curve ? std::filesystem::path(*curve) : conform::default_curve_file();
  auto ref = conform::load_reference(mesh_file, curve_file, o.seed, &error);
  if (ref == nullptr)
    return usage_error("cannot load the reference models: " + error +
                       (mesh ? "" : " (the shipped assets; give --mesh and --curve)"));

  const bool json = args->flag("json");
  conform::Progress progress;
  if (!json && ::isatty(STDERR_FILENO) != 0) {
    progress = [](const conform::PluginReport& p, const conform::CheckOutcome& c) {
      std::fprintf(stderr, "  %s %s %s\n", p.name.c_str(), std::string(c.check->id).c_str(),
                   std::string(conform::status_name(c.result.status)).c_str());
    };
  }
  const conform::Report report = conform::run_suite(files, o, *ref, progress);
  if (json) {
    JsonWriter w;
    conform::write_json(w, report);
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("%s", conform::format_text(report).c_str());
  }
  return report.exit_code();
}

}  // namespace vfix::cli
