// The session half of `vfix run`'s report: the script, the modes entered,
// each rule with its origin and how many times it fired, and the reloads
// (`--watch`) applied and refused.
//
// [main]
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/json_writer.hpp"
#include "register/model_update.hpp"

namespace vfix::cli {

struct SessionReport {
  struct ModeEntry {
    std::string mode;
    double t_s = 0;  // since the run started (sampled by the main thread every ~10 ms)
  };
  struct RuleCount {
    std::string origin;  // "demo.vfx:33:1", or "" for the command line
    std::string rule;    // rule_text()
    uint64_t fired = 0;  // over every generation that had this rule
  };
  struct Reload {
    double t_s = 0;
    bool applied = false;
    uint64_t generation = 0;  // applied: the generation now running
    std::string reason;       // refused: why (the first error, or what needs a restart)
    // "" for the script (--watch); "page" for a live view's parameter change
    // (--view-allow-changes), with `change` saying which
    // ("fixture on_surface: stiffness = 800 N/m (was 1000 N/m)").
    std::string source;
    std::string change;
  };
  std::string script;  // empty: the command line
  std::vector<ModeEntry> modes_entered;
  std::vector<RuleCount> rules;
  std::vector<Reload> reloads;
  bool watching = false;
  std::vector<reg::ModelUpdateReport> updates;  // update(...) runs, in order
  uint64_t exploration_drops = 0;               // tap readings lost to a full ring
};

// One line: "update(surface, path): surface, start converged, 1234 contact
// points vs ..., RMS to the model 0.41 -> 0.12 mm; coverage ...; verdict
// trustworthy; generation 1", or, when the gate kept the old model,
// "update(surface, path) refused, the model stays at generation 0:
// untrustworthy: <code> (<why>); ... | <the same figures>".
std::string format_update_line(const reg::ModelUpdateReport& r);

std::string format_session_text(const SessionReport& r);
// Fields of the report's top-level object: "script", "modes_entered",
// "rules", "reloads".
void write_session_json(JsonWriter& w, const SessionReport& r);

}  // namespace vfix::cli
