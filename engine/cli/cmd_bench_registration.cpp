// vfix bench registration: the benchmark of registration on partial scans
// against the truth (engine/regbench; docs/registration.md, "Benchmark of
// partial scans"). Seeded cases, every method of reg::register_sets and the
// a-priori model as the reference, a markdown table on stdout and the
// issue's goals, met or not, per method.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "cli/args.hpp"
#include "regbench/plots.hpp"
#include "regbench/runner.hpp"

namespace vfix::cli {

namespace {

int registration_usage_error(const std::string& why) {
  std::fprintf(stderr, "vfix bench registration: %s\n", why.c_str());
  return 2;
}

bool parse_int(const std::string& s, long lo, long hi, long& out) {
  try {
    size_t used = 0;
    const long v = std::stol(s, &used);
    if (used != s.size() || v < lo || v > hi) return false;
    out = v;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::string method_list() {
  std::string s = "identity";
  for (regbench::Method m : regbench::kMethods)
    if (m != regbench::Method::identity) s += std::string(", ") + regbench::name(m);
  return s;
}

}  // namespace

int cmd_bench_registration(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"cases", true, false, "number of seeded cases (default 100)"},
      {"seed", true, false, "the run's seed; case i draws from seed + i (default 1)"},
      {"case", true, false, "run this case index alone (replays a case of the full run)"},
      {"methods", true, false, "comma-separated: identity and the methods of `vfix register --help` (default all)"},
      {"jobs", true, false, "cases run at once, each on a thread of its own (default 2); the figures do not depend on it"},
      {"threads", true, false, "worker threads per registration (default 1 with --jobs > 1, else 2)"},
      {"points", true, false, "scan points of every case (default: 500, 1000, 2000, 5000 in turn)"},
      {"timing", false, false,
       "the run-time pass of the 2 s goal: 10 cases (unless --cases), one at a time, 2 threads, 2000 points"},
      {"plots", true, false, "also write the three figures (registration-bench-*.png) into this directory, made if needed"},
      {"mesh-level", true, false, "icosphere level of the radial organs, 20 * 4^L triangles (default 5)"},
      {"json", false, false, "print the summary per method (with the goals) and the per-case results as JSON instead of the table"},
      {"csv", true, false, "also write a row per case and method to FILE"},
      {"quiet", false, false, "no progress line per case on stderr"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 3, specs, &error);
  if (!args) return registration_usage_error(error);
  if (args->flag("help")) {
    std::printf("%s", usage("bench registration", "[options]", specs).c_str());
    return 0;
  }
  if (!args->positional().empty())
    return registration_usage_error("unexpected argument '" + args->positional().front() + "'");
  regbench::BenchOptions o;
  long v = 0;
  if (auto s = args->value("cases")) {
    if (!parse_int(*s, 1, 100000, v)) return registration_usage_error("--cases: expected 1..100000, got '" + *s + "'");
    o.cases = static_cast<int>(v);
  }
  if (auto s = args->value("seed")) {
    if (!parse_int(*s, 0, 1L << 40, v)) return registration_usage_error("--seed: expected 0..2^40, got '" + *s + "'");
    o.seed = static_cast<uint64_t>(v);
  }
  if (auto s = args->value("case")) {
    if (!parse_int(*s, 0, 100000, v)) return registration_usage_error("--case: expected an index >= 0, got '" + *s + "'");
    o.only_case = static_cast<int>(v);
  }
  const bool timing = args->flag("timing");
  if (timing) {
    // The goal's conditions, not to be mixed with others.
    for (const char* fixed : {"jobs", "threads", "points"})
      if (args->value(fixed))
        return registration_usage_error(std::string("--timing fixes --jobs 1, --threads 2 and --points 2000; drop --") +
                                        fixed);
    if (!args->value("cases")) o.cases = regbench::kTimingCases;
    o.jobs = 1;
    o.threads = regbench::kTimingThreads;
    o.case_options.points = regbench::kTimingPoints;
  }
  if (auto s = args->value("jobs")) {
    if (!parse_int(*s, 1, 64, v)) return registration_usage_error("--jobs: expected 1..64, got '" + *s + "'");
    o.jobs = static_cast<int>(v);
  }
  if (auto s = args->value("threads")) {
    if (!parse_int(*s, 1, 64, v)) return registration_usage_error("--threads: expected 1..64, got '" + *s + "'");
    o.threads = static_cast<int>(v);
  }
  if (auto s = args->value("points")) {
    if (!parse_int(*s, 10, 1000000, v)) return registration_usage_error("--points: expected 10..1000000, got '" + *s + "'");
    o.case_options.points = static_cast<int>(v);
  }
  if (auto s = args->value("mesh-level")) {
    if (!parse_int(*s, 2, 7, v)) return registration_usage_error("--mesh-level: expected 2..7, got '" + *s + "'");
    o.case_options.mesh_level = static_cast<int>(v);
  }
  if (auto s = args->value("methods")) {
    o.methods.clear();
    std::stringstream ss(*s);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const auto m = regbench::parse_method(item);
      if (!m) return registration_usage_error("--methods: '" + item + "' is not one of " + method_list());
      o.methods.push_back(*m);
    }
    if (o.methods.empty()) return registration_usage_error("--methods: expected at least one method");
  }
  const bool quiet = args->flag("quiet");
  // The plot directory before the run, so that a bad one fails in a second,
  // not after the run.
  if (auto dir = args->value("plots")) {
    std::error_code ec;
    std::filesystem::create_directories(*dir, ec);
    if (ec) {
      std::fprintf(stderr, "vfix bench registration: --plots: cannot create directory '%s': %s\n", dir->c_str(),
                   ec.message().c_str());
      return 1;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<regbench::CaseResult> results;
  try {
    results = regbench::run_registration_bench(o, [&](const regbench::CaseResult& r) {
      if (quiet) return;
      std::fprintf(stderr, "case %3d %-7s %-12s %-10s cov %2.0f %% %4d pts: e_in %7.2f mm (a priori %6.2f), e_out %7.2f mm (%6.2f) %5.2f s %s%s\n",
                   r.spec.index, geometry::organ_info(r.spec.organ).name, regbench::name(r.spec.family),
                   regbench::name(r.method), r.spec.coverage * 100, r.spec.points, r.judgement.after.in.rms * 1e3,
                   r.judgement.before.in.rms * 1e3, r.judgement.after.out.rms * 1e3, r.judgement.before.out.rms * 1e3,
                   r.seconds, r.judgement.success ? "ok" : "FAIL", r.error.empty() ? "" : (" (" + r.error + ")").c_str());
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfix bench registration: %s\n", e.what());
    return 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet) std::fprintf(stderr, "%zu registrations in %.1f s wall\n", results.size(), wall);
  std::fputs((args->flag("json") ? regbench::format_json(results, o) : regbench::format_report(results, o)).c_str(),
             stdout);
  std::fflush(stdout);
  int status = 0;
  if (auto path = args->value("csv")) {
    std::ofstream f(*path);
    f << regbench::format_csv(results);
    if (!f) {
      std::fprintf(stderr, "vfix bench registration: cannot write '%s'\n", path->c_str());
      status = 1;
    }
  }
  if (auto dir = args->value("plots")) {
    std::string why;
    std::vector<std::filesystem::path> written;
    if (!regbench::write_plots(*dir, results, o, &why, &written)) {
      std::fprintf(stderr, "vfix bench registration: %s\n", why.c_str());
      status = 1;
    } else if (!quiet) {
      for (const auto& p : written) std::fprintf(stderr, "wrote %s\n", p.string().c_str());
    }
  }
  return status;
}

}  // namespace vfix::cli
