#include "cli/run_report.hpp"

#include <cstdio>

namespace vfix::cli {

namespace {

uint64_t count_reloads(const SessionReport& r, bool applied) {
  uint64_t n = 0;
  for (const auto& x : r.reloads) n += x.applied == applied ? 1 : 0;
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
  if (r.watching || !r.reloads.empty()) {
    std::snprintf(buf, sizeof buf, "  reloads          %llu applied, %llu refused\n",
                  static_cast<unsigned long long>(count_reloads(r, true)),
                  static_cast<unsigned long long>(count_reloads(r, false)));
    out += buf;
    for (const auto& x : r.reloads) {
      if (x.applied) {
        std::snprintf(buf, sizeof buf, "    at %.2f s applied: generation %llu\n", x.t_s,
                      static_cast<unsigned long long>(x.generation));
      } else {
        std::snprintf(buf, sizeof buf, "    at %.2f s refused: %s\n", x.t_s, x.reason.c_str());
      }
      out += buf;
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
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

}  // namespace vfix::cli
