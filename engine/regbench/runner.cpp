#include "regbench/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>

#include "core/register_method.hpp"
#include "register/registration.hpp"

namespace vfix::regbench {

namespace {
namespace runner_detail {

reg::Points to_points(std::span<const Vec3> v) {
  reg::Points p(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return p;
}

std::vector<Vec3> to_vectors(const reg::Points& p) {
  std::vector<Vec3> v(static_cast<size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) v[static_cast<size_t>(i)] = p.row(i).transpose();
  return v;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(at);
  const double f = at - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace runner_detail
}  // namespace

using namespace runner_detail;

namespace {
// Method's order after identity is core's.
RegisterMethod core_method(Method m) noexcept { return static_cast<RegisterMethod>(static_cast<int>(m) - 1); }
}  // namespace

const char* name(Method m) noexcept { return m == Method::identity ? "identity" : vfix::name(core_method(m)); }

std::optional<Method> parse_method(std::string_view s) noexcept {
  if (s == "identity") return Method::identity;
  const std::optional<RegisterMethod> m = parse_register_method(s);
  if (!m) return std::nullopt;
  return static_cast<Method>(static_cast<int>(*m) + 1);
}

CaseResult run_case(const Case& c, Method m, const BenchOptions& options) {
  CaseResult r;
  r.spec = c.spec;
  r.method = m;
  std::vector<Vec3> moved = c.model.vertices;
  const auto start = std::chrono::steady_clock::now();
  try {
    if (m == Method::identity) {
      // The a-priori model as it is.
    } else {
      reg::RegisterInput in;
      in.fixed = to_points(c.scan);
      in.moving = to_points(c.model.vertices);
      in.triangles = c.model.triangles;
      reg::RegisterOptions o;
      o.method = core_method(m);
      o.threads = options.threads;
      o.start.max_seconds = options.start_seconds;
      const reg::RegisterOutcome out = reg::register_sets(in, o);
      r.start_status = reg::name(out.start.status);
      if (!out.ok) {
        r.error = out.error;
        r.trustworthy = false;
      } else {
        moved = to_vectors(out.moved);
        r.trustworthy = out.quality.trustworthy;
        for (const reg::Finding& f : out.quality.findings)
          if (f.untrustworthy) r.findings += (r.findings.empty() ? "" : " ") + f.code;
      }
    }
  } catch (const std::exception& e) {
    r.error = e.what();
    moved = c.model.vertices;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.judgement = judge(c, moved, options.rule);
  if (!r.error.empty()) r.judgement.success = false;
  return r;
}

std::vector<CaseResult> run_registration_bench(const BenchOptions& options,
                                               const std::function<void(const CaseResult&)>& on_result) {
  std::vector<CaseResult> out;
  const int first = options.only_case.value_or(0);
  const int last = options.only_case ? first + 1 : options.cases;
  for (int i = first; i < last; ++i) {
    const Case c = make_case(options.seed, i, options.case_options);
    for (Method m : options.methods) {
      out.push_back(run_case(c, m, options));
      if (on_result) on_result(out.back());
    }
  }
  return out;
}

std::string format_report(std::span<const CaseResult> results, const BenchOptions& options) {
  std::string s;
  s += "Registration on partial scans: " + std::to_string(results.size()) + " registrations, seed " +
       std::to_string(options.seed) + "; vertex error against the truth, in the region (+" +
       fmt("%.0f", options.case_options.region_margin * 1e3) + " mm) and outside it.\n";
  s += "success: e_in <= " + fmt("%.2f", options.rule.max_in * 1e3) + " mm and e_out <= e0_out + " +
       fmt("%.2f", options.rule.outside_tolerance * 1e3) + " mm.\n\n";
  s += "| method | cases | success | e_in median | e_in p90 | e_in normal | e_in tangential | e0_in median | "
       "e_out/e0_out median | e_out/e0_out max | e_out - e0_out max | time median | time p95 | errors | "
       "trusted | misled | over-cautious |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (Method m : options.methods) {
    std::vector<double> e_in, e_n, e_t, e0_in, ratio, excess, t;
    int ok = 0, n = 0, errors = 0, trusted = 0, misled = 0, cautious = 0;
    for (const CaseResult& r : results) {
      if (r.method != m) continue;
      ++n;
      ok += r.judgement.success;
      trusted += r.trustworthy;
      misled += r.trustworthy && !r.judgement.success;
      cautious += !r.trustworthy && r.judgement.success;
      errors += !r.error.empty();
      e_in.push_back(r.judgement.after.in.rms * 1e3);
      e_n.push_back(r.judgement.after.in.normal * 1e3);
      e_t.push_back(r.judgement.after.in.tangential * 1e3);
      e0_in.push_back(r.judgement.before.in.rms * 1e3);
      if (r.judgement.before.out.rms >= 1e-4) ratio.push_back(r.judgement.out_ratio);
      excess.push_back((r.judgement.after.out.rms - r.judgement.before.out.rms) * 1e3);
      t.push_back(r.seconds);
    }
    if (n == 0) continue;
    s += std::string("| ") + name(m) + " | " + std::to_string(n) + " | " + fmt("%.0f %%", 100.0 * ok / n) +
         " | " + fmt("%.2f mm", quantile(e_in, 0.5)) + " | " + fmt("%.2f mm", quantile(e_in, 0.9)) + " | " +
         fmt("%.2f mm", quantile(e_n, 0.5)) + " | " + fmt("%.2f mm", quantile(e_t, 0.5)) + " | " +
         fmt("%.2f mm", quantile(e0_in, 0.5)) + " | " + fmt("%.2f", quantile(ratio, 0.5)) + " | " +
         fmt("%.2f", quantile(ratio, 1.0)) + " | " + fmt("%.2f mm", quantile(excess, 1.0)) + " | " +
         fmt("%.2f s", quantile(t, 0.5)) + " | " + fmt("%.2f s", quantile(t, 0.95)) + " | " +
         std::to_string(errors) + " | " + std::to_string(trusted) + " | " + std::to_string(misled) + " | " +
         std::to_string(cautious) + " |\n";
  }
  s += "\nSuccess per family (cases):\n\n| family |";
  for (Method m : options.methods) s += std::string(" ") + name(m) + " |";
  s += "\n|---|";
  for (size_t k = 0; k < options.methods.size(); ++k) s += "---|";
  s += "\n";
  for (Family f : kFamilies) {
    std::string row = "| ";
    row += name(f);
    row += " |";
    bool any = false;
    for (Method m : options.methods) {
      int ok = 0, n = 0;
      for (const CaseResult& r : results) {
        if (r.method == m && r.spec.family == f) {
          ++n;
          ok += r.judgement.success;
        }
      }
      any |= n > 0;
      char cell[32];
      std::snprintf(cell, sizeof cell, " %d/%d |", ok, n);
      row += cell;
    }
    if (any) s += row + "\n";
  }
  return s;
}

std::string format_csv(std::span<const CaseResult> results) {
  std::string s =
      "case,organ,family,inner,coverage,points,method,success,e_in_mm,e_in_normal_mm,e_in_tangential_mm,"
      "e_out_mm,e0_in_mm,e0_out_mm,seconds,trustworthy,start,findings,error\n";
  for (const CaseResult& r : results) {
    char b[512];
    std::snprintf(b, sizeof b, "%d,%s,%s,%s,%.4f,%d,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,", r.spec.index,
                  geometry::organ_info(r.spec.organ).name, name(r.spec.family), name(r.spec.inner), r.spec.coverage,
                  r.spec.points, name(r.method), r.judgement.success ? 1 : 0, r.judgement.after.in.rms * 1e3,
                  r.judgement.after.in.normal * 1e3, r.judgement.after.in.tangential * 1e3,
                  r.judgement.after.out.rms * 1e3, r.judgement.before.in.rms * 1e3, r.judgement.before.out.rms * 1e3,
                  r.seconds);
    s += b;
    s += std::string(r.trustworthy ? "1," : "0,") + (r.start_status.empty() ? "-" : r.start_status) + "," +
         r.findings + ",";
    std::string e = r.error;
    std::replace(e.begin(), e.end(), ',', ';');
    std::replace(e.begin(), e.end(), '\n', ' ');
    s += e + "\n";
  }
  return s;
}

std::string format_json(std::span<const CaseResult> results, const BenchOptions& options) {
  auto quote = [](const std::string& in) {
    std::string o = "\"";
    for (char ch : in) {
      if (ch == '"' || ch == '\\') o += '\\';
      if (ch == '\n') {
        o += "\\n";
        continue;
      }
      o += ch;
    }
    return o + "\"";
  };
  std::string s = "{\n  \"seed\": " + std::to_string(options.seed) + ",\n  \"results\": [\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const CaseResult& r = results[i];
    char b[640];
    std::snprintf(b, sizeof b,
                  "    {\"case\": %d, \"organ\": \"%s\", \"family\": \"%s\", \"inner\": \"%s\", \"coverage\": %.6f, "
                  "\"points\": %d, \"method\": \"%s\", \"success\": %s, \"e_in_mm\": %.9g, \"e_in_normal_mm\": %.9g, "
                  "\"e_in_tangential_mm\": %.9g, \"e_out_mm\": %.9g, \"e0_in_mm\": %.9g, \"e0_out_mm\": %.9g, "
                  "\"seconds\": %.4f, \"error\": ",
                  r.spec.index, geometry::organ_info(r.spec.organ).name, name(r.spec.family), name(r.spec.inner),
                  r.spec.coverage, r.spec.points, name(r.method), r.judgement.success ? "true" : "false",
                  r.judgement.after.in.rms * 1e3, r.judgement.after.in.normal * 1e3,
                  r.judgement.after.in.tangential * 1e3, r.judgement.after.out.rms * 1e3,
                  r.judgement.before.in.rms * 1e3, r.judgement.before.out.rms * 1e3, r.seconds);
    s += b + quote(r.error) + ", \"trustworthy\": " + (r.trustworthy ? "true" : "false") +
         ", \"start\": " + quote(r.start_status) + ", \"findings\": " + quote(r.findings) +
         (i + 1 < results.size() ? "},\n" : "}\n");
  }
  return s + "  ]\n}\n";
}

}  // namespace vfix::regbench
