#include "conform/suite.hpp"

#include <algorithm>
#include <chrono>

#include "conform/runner.hpp"
#include "core/rt_guard.hpp"

namespace vfix::conform {
namespace {

bool selected(const Options& o, const Check& c) {
  return o.checks.empty() || std::find(o.checks.begin(), o.checks.end(), c.id) != o.checks.end();
}

CheckResult run_one(const Check& check, const std::filesystem::path& file, uint32_t which,
                    const Options& options, const Reference& ref) {
  // descriptor-valid learns the kind; a behaviour version runs on behaviours.
  CheckResult r = run_in_child(
      [&]() -> CheckResult {
        std::string error;
        std::unique_ptr<Subject> s = Subject::load(file, ref, &error, which);
        if (s == nullptr) return CheckResult::fail("refused by the loader: " + error);
        const Context ctx{options, ref, *s};
        if (s->is_behavior() && check.behavior != nullptr) return check.behavior(ctx);
        return check.run(ctx);
      },
      options.timeout_s);
  if (check.randomised && r.status == Status::kFail && r.detail.find("--seed") == std::string::npos)
    r.detail += " (replay with --seed " + std::to_string(options.seed) + ")";
  return r;
}

// Plugin `which` of `file` through every selected check. descriptor-valid
// always runs first: it tells the kind, and (for plugin 0) in `count` how
// many plugins the library registers.
PluginReport check_plugin(const std::filesystem::path& file, uint32_t which,
                          const Options& options, const Reference& ref, const Progress& progress,
                          uint32_t* count) {
  const std::span<const Check> checks = all_checks();
  PluginReport pr;
  pr.file = file;
  pr.index = which;
  pr.name = file.stem().string();
  auto emit = [&](const Check& c, CheckResult r, bool applies = true) {
    pr.outcomes.push_back({&c, std::move(r), applies});
    if (progress) progress(pr, pr.outcomes.back());
  };
  const Check& first = checks.front();
  CheckResult probe = run_one(first, file, which, options, ref);
  if (const std::string* n = probe.find_note("plugin_count"); n != nullptr && which == 0)
    *count = std::max<uint32_t>(1, static_cast<uint32_t>(std::stoul(*n)));
  if (const std::string* n = probe.find_note("name")) pr.name = *n;
  if (const std::string* k = probe.find_note("kind")) pr.kind = *k;
  if (const std::string* v = probe.find_note("version")) pr.version = *v;
  uint32_t kind = 0;
  if (const std::string* k = probe.find_note("kind_id")) kind = static_cast<uint32_t>(std::stoul(*k));
  const bool loaded = probe.status == Status::kPass;
  const std::string probe_detail = probe.detail;
  if (selected(options, first)) emit(first, std::move(probe));
  for (const Check& c : checks.subspan(1)) {
    if (!selected(options, c)) continue;
    if (c.level > options.level) {
      emit(c, CheckResult::skip("a level " + std::to_string(c.level) + " check (this run is level " +
                                std::to_string(options.level) + ")"));
    } else if (!loaded) {
      emit(c, CheckResult::skip("descriptor-valid failed: " + probe_detail));
    } else if ((c.kinds & kind_bit(kind)) == 0) {
      emit(c, CheckResult::skip(not_applicable(c, kind)), false);
    } else {
      emit(c, run_one(c, file, which, options, ref));
    }
  }
  return pr;
}

}  // namespace

int Report::count(Status s) const {
  int n = 0;
  for (const PluginReport& p : plugins)
    for (const CheckOutcome& o : p.outcomes) n += o.result.status == s ? 1 : 0;
  return n;
}

int Report::exit_code() const {
  if (count(Status::kFail) > 0) return 1;
  if (options.strict() && count(Status::kWarn) > 0) return 1;
  return 0;
}

Report run_suite(const std::vector<std::filesystem::path>& files, const Options& options,
                 const Reference& ref, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  Report report;
  report.options = options;
  report.mesh_file = ref.mesh_file;
  report.curve_file = ref.curve_file;
  report.origin_probe = ref.workspace.origin_probe;
  report.sharp_edges = ref.workspace.sharp_edges;
  const rt::Features f = rt::features();
  report.count_allocations = f.allocations;
  report.count_locks = f.locks;
  report.count_throws = f.throws;

  for (const std::filesystem::path& file : files) {
    // A library of several plugins (a factory): each is a subject of its own.
    uint32_t count = 1;
    for (uint32_t which = 0; which < count; ++which)
      report.plugins.push_back(check_plugin(file, which, options, ref, progress, &count));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace vfix::conform
