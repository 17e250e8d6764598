#include "conform/report.hpp"

#include <algorithm>
#include <cstdio>

#include "conform/probe.hpp"
#include "plugin/text.hpp"

namespace vfix::conform {
namespace {

using plugin::cat;

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

std::string header(const Report& r) {
  const Options& o = r.options;
  char budget[32];
  std::snprintf(budget, sizeof budget, "%g", o.budget_us);
  return cat("vfix conform: level ", std::to_string(o.level), o.strict() ? " (strict)" : "",
             ", seed ", std::to_string(o.seed), ", timing budget ", budget, " us\n",
             "reference: ", r.mesh_file.string(), ", ", r.curve_file.string(), " (",
             std::to_string(r.sharp_edges), " sharp edges kept 4 mm clear; origin probe ",
             mm(r.origin_probe), ")\n");
}

}  // namespace

std::string format_text(const Report& r) {
  std::size_t wp = 6, wc = 5;
  for (const PluginReport& p : r.plugins) {
    wp = std::max(wp, p.name.size());
    for (const CheckOutcome& o : p.outcomes) wc = std::max(wc, o.check->id.size());
  }
  std::string out = cat(header(r), "\n", pad("plugin", wp + 2), pad("check", wc + 2),
                        "result  detail\n");
  for (const PluginReport& p : r.plugins)
    for (const CheckOutcome& o : p.outcomes)
      out += cat(pad(p.name, wp + 2), pad(std::string(o.check->id), wc + 2),
                 pad(std::string(status_name(o.result.status)), 8), o.result.detail, "\n");
  out += cat("\n", std::to_string(r.count(Status::kPass)), " PASS, ",
             std::to_string(r.count(Status::kFail)), " FAIL, ", std::to_string(r.count(Status::kWarn)),
             " WARN, ", std::to_string(r.count(Status::kSkip)), " SKIP in ", seconds(r.seconds));
  if (r.count(Status::kFail) > 0) out += "; a randomised FAIL names the --seed that replays it";
  out += "\n";
  return out;
}

void write_json(JsonWriter& w, const Report& r) {
  const Options& o = r.options;
  w.begin_object();
  w.field("level", o.level).field("strict", o.strict()).field("seed", o.seed);
  w.field("budget_us", o.budget_us).field("timeout_s", o.timeout_s);
  w.field("device_budget_us", o.device_budget_us).field("device_ticks", o.device_ticks);
  w.key("reference").begin_object();
  w.field("mesh", r.mesh_file.string()).field("curve", r.curve_file.string());
  w.field("sharp_edges", static_cast<uint64_t>(r.sharp_edges));
  w.key("origin_probe_m").begin_array();
  for (int i = 0; i < 3; ++i) w.value(r.origin_probe[i]);
  w.end_array();
  w.end_object();
  w.key("rt_guard").begin_object();
  w.field("allocations", r.count_allocations).field("locks", r.count_locks).field("throws", r.count_throws);
  w.end_object();
  w.key("plugins").begin_array();
  for (const PluginReport& p : r.plugins) {
    w.begin_object();
    w.field("file", p.file.string()).field("name", p.name).field("kind", p.kind).field("version", p.version);
    w.key("checks").begin_array();
    for (const CheckOutcome& c : p.outcomes) {
      w.begin_object();
      w.field("id", c.check->id).field("result", status_name(c.result.status));
      w.field("applies", c.applies);
      w.field("detail", c.result.detail).field("seconds", c.result.seconds);
      w.key("metrics").begin_object();
      for (const auto& [k, v] : c.result.metrics) w.field(k, v);
      w.end_object();
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.key("summary").begin_object();
  w.field("pass", r.count(Status::kPass)).field("fail", r.count(Status::kFail));
  w.field("warn", r.count(Status::kWarn)).field("skip", r.count(Status::kSkip));
  w.field("seconds", r.seconds).field("exit_code", r.exit_code());
  w.end_object();
  w.end_object();
}

std::string format_check_list() {
  std::size_t wc = 0, wk = 0;
  for (const Check& c : all_checks()) {
    wc = std::max(wc, c.id.size());
    wk = std::max(wk, kinds_text(c.kinds).size());
  }
  std::string out = cat(pad("check", wc + 2), "level    ", pad("applies to", wk + 2), "what\n");
  const std::string indent(wc + 2 + 9 + wk + 2, ' ');
  for (const Check& c : all_checks()) {
    out += cat(pad(std::string(c.id), wc + 2), "level ", std::to_string(c.level), "  ",
               pad(kinds_text(c.kinds), wk + 2), c.description, "\n");
    if (!c.behavior_description.empty())
      out += cat(indent, "behaviours: ", c.behavior_description, "\n");
    if (!c.behavior_skip.empty()) out += cat(indent, "behaviours: SKIP, ", c.behavior_skip, "\n");
  }
  return out;
}

}  // namespace vfix::conform
