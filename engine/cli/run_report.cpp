#include "cli/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vfix::cli {

namespace {

uint64_t count_reloads(const SessionReport& r, bool applied) {
  uint64_t n = 0;
  for (const auto& x : r.reloads) n += x.applied == applied ? 1 : 0;
  return n;
}

enum class Update { swapped, refused, failed };
uint64_t count_updates(const SessionReport& r, Update what) {
  uint64_t n = 0;
  for (const auto& u : r.updates) {
    const Update k = !u.ok ? Update::failed : u.swapped ? Update::swapped : Update::refused;
    n += k == what ? 1 : 0;
  }
  return n;
}

}  // namespace

std::string format_session_text(const SessionReport& r) {
  std::string out = "session\n";
  char buf[512];
  if (!r.script.empty()) out += "  script           " + r.script + "\n";
  out += "  modes entered    ";
  if (r.modes_entered.empty()) out += "none";
  for (std::size_t i = 0; i < r.modes_entered.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%s at %.2f s", i > 0 ? ", " : "",
                  r.modes_entered[i].mode.c_str(), r.modes_entered[i].t_s);
    out += buf;
  }
  out += "\n";
  for (const auto& rule : r.rules) {
    std::snprintf(buf, sizeof buf, "  rule             %s  %s: fired %llu\n",
                  rule.origin.empty() ? "command line" : rule.origin.c_str(), rule.rule.c_str(),
                  static_cast<unsigned long long>(rule.fired));
    out += buf;
  }
  for (const auto& u : r.updates) out += "  " + format_update_line(u) + "\n";
  if (!r.updates.empty()) {
    // Refused is not failed: the registration ran and its result was not
    // trusted, so the loop kept the old model.
    std::snprintf(buf, sizeof buf, "  updates          %llu swapped, %llu refused, %llu failed\n",
                  static_cast<unsigned long long>(count_updates(r, Update::swapped)),
                  static_cast<unsigned long long>(count_updates(r, Update::refused)),
                  static_cast<unsigned long long>(count_updates(r, Update::failed)));
    out += buf;
  }
  if (!r.updates.empty() && r.exploration_drops > 0) {
    std::snprintf(buf, sizeof buf, "  exploration      %llu readings dropped (ring full)\n",
                  static_cast<unsigned long long>(r.exploration_drops));
    out += buf;
  }
  if (r.watching || !r.reloads.empty()) {
    std::snprintf(buf, sizeof buf, "  reloads          %llu applied, %llu refused\n",
                  static_cast<unsigned long long>(count_reloads(r, true)),
                  static_cast<unsigned long long>(count_reloads(r, false)));
    out += buf;
    for (const auto& x : r.reloads) {
      if (x.applied) {
        std::snprintf(buf, sizeof buf, "    at %.2f s applied: generation %llu", x.t_s,
                      static_cast<unsigned long long>(x.generation));
      } else {
        std::snprintf(buf, sizeof buf, "    at %.2f s refused: ", x.t_s);
      }
      out += buf;
      if (!x.applied) out += x.reason;
      if (!x.source.empty()) out += " (" + x.source + (x.change.empty() ? "" : ": " + x.change) + ")";
      out += "\n";
    }
  }
  return out;
}

void write_session_json(JsonWriter& w, const SessionReport& r) {
  if (!r.script.empty()) w.field("script", r.script);
  w.key("modes_entered").begin_array();
  for (const auto& m : r.modes_entered)
    w.begin_object().field("mode", m.mode).field("t_s", m.t_s).end_object();
  w.end_array();
  w.key("rules").begin_array();
  for (const auto& rule : r.rules) {
    w.begin_object().field("origin", rule.origin).field("rule", rule.rule);
    w.field("fired", rule.fired).end_object();
  }
  w.end_array();
  if (!r.updates.empty()) {
    w.key("updates").begin_array();
    for (const auto& u : r.updates) {
      w.begin_object().field("ok", u.ok).field("surface", u.surface);
      w.key("curves").begin_array();
      for (const auto& c : u.curves) w.value(c);
      w.end_array();
      if (!u.ok) w.field("error", u.error);
      w.field("samples", static_cast<uint64_t>(u.samples))
          .field("contacts", static_cast<uint64_t>(u.contacts))
          .field("explore_points", static_cast<uint64_t>(u.explore_points))
          .field("model_points", static_cast<uint64_t>(u.model_points))
          .field("rigid_iterations", static_cast<int64_t>(u.rigid_iterations))
          .field("nonrigid_iterations", static_cast<int64_t>(u.nonrigid_iterations))
          .field("nonrigid_method", u.nonrigid_method)
          .field("field_rms_m", u.field_rms)
          .field("sigma2_m2", u.sigma2)
          .field("rms_before_m", u.rms_before)
          .field("rms_after_m", u.rms_after)
          .field("max_vertex_motion_m", u.max_vertex_motion)
          .field("seconds_register", u.seconds_register)
          .field("seconds_build", u.seconds_build)
          .field("generation", u.generation)
          .field("e_step", u.e_step)
          .field("m_step", u.m_step);
      if (u.ok) {
        w.field("method", u.method).field("swapped", u.swapped);
        w.field("verdict", u.quality.trustworthy ? "trustworthy" : "untrustworthy");
        w.key("findings").begin_array();
        for (const reg::Finding& f : u.quality.findings) {
          w.begin_object().field("code", f.code).field("untrustworthy", f.untrustworthy);
          w.field("message", f.text).end_object();
        }
        w.end_array();
        reg::write_quality_json(w, "quality", u.quality);
      } else {
        w.field("method", u.method).field("swapped", false);
      }
      w.end_object();
    }
    w.end_array();
    w.field("updates_swapped", count_updates(r, Update::swapped))
        .field("updates_refused", count_updates(r, Update::refused))
        .field("updates_failed", count_updates(r, Update::failed));
    w.field("exploration_drops", r.exploration_drops);
  }
  w.key("reloads").begin_object();
  w.field("applied", count_reloads(r, true)).field("refused", count_reloads(r, false));
  w.key("events").begin_array();
  for (const auto& x : r.reloads) {
    w.begin_object().field("t_s", x.t_s).field("applied", x.applied);
    if (x.applied) {
      w.field("generation", x.generation);
    } else {
      w.field("reason", x.reason);
    }
    if (!x.source.empty()) w.field("source", x.source).field("change", x.change);
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

std::string format_update_line(const reg::ModelUpdateReport& r) {
  std::string names = r.surface;
  for (const std::string& c : r.curves) names += ", " + c;
  if (!r.ok) return "update(" + names + ") failed: " + r.error;
  char buf[512];
  const std::string start = r.quality.start.run ? r.quality.start.status : std::string("none");
  std::snprintf(buf, sizeof buf,
                "%s, start %s, %zu contact points vs %zu model points, %s %d iterations, %.2f s + "
                "%.2f s build; RMS to the model %.3f -> %.3f mm",
                r.method.c_str(), start.c_str(), r.explore_points, r.model_points,
                r.nonrigid_method.c_str(), r.nonrigid_iterations, r.seconds_register, r.seconds_build,
                r.rms_before * 1e3, r.rms_after * 1e3);
  const std::string figures = std::string(buf) + "; " + reg::quality_line(r.quality);
  if (!r.swapped) {
    // Why, in the findings' own words: the operator sees this line while
    // the loop goes on with the old model.
    std::string why;
    for (const reg::Finding& f : r.quality.findings) {
      if (!f.untrustworthy) continue;
      if (!why.empty()) why += "; ";
      why += f.code + " (" + f.text + ")";
    }
    if (why.empty()) why = "no finding recorded";
    return "update(" + names + ") refused, the model stays at generation " +
           std::to_string(r.generation) + ": untrustworthy: " + why + " | " + figures;
  }
  return "update(" + names + "): " + figures + "; generation " + std::to_string(r.generation);
}

}  // namespace vfix::cli
