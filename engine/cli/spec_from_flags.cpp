#include "cli/spec_from_flags.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "plugin/params.hpp"
#include "scene/build_common.hpp"
#include "scene/spec_params.hpp"

namespace vfix::cli {

namespace {

using plugin::ParamSet;
using plugin::PluginEntry;

// One plugin the command line names, with the parameters --set touched.
struct Named {
  std::string role;  // "master", "slave", "fixture", "behavior"
  const PluginEntry* entry = nullptr;
  std::unique_ptr<ParamSet> params;
  std::vector<uint32_t> touched;  // parameter indices, in the order first set
};

const PluginEntry* resolve(const plugin::Registry& reg, vfix_kind kind, const std::string& name,
                           std::string* error) {
  if (const PluginEntry* e = reg.find(kind, name)) return e;
  *error = std::string("no ") + kind_name(kind) + " plugin named '" + name + "'";
  const auto near = reg.suggest(kind, name);
  if (!near.empty()) *error += " (did you mean '" + near.front() + "'?)";
  return nullptr;
}

// --set applies to the plugin named by its prefix: a role (master, slave) or
// a plugin name (wall, sim_master); to each of them when several match.
bool apply_set(std::vector<Named>& named, const std::string& text, std::string* error) {
  const auto dot = text.find('.');
  const auto eq = text.find('=');
  if (dot == std::string::npos || eq == std::string::npos || dot > eq) {
    *error = "--set '" + text + "': expected plugin.param=value (e.g. wall.stiffness=800N/m)";
    return false;
  }
  const std::string target = text.substr(0, dot);
  const std::string assignment = text.substr(dot + 1);
  bool applied = false;
  for (Named& n : named) {
    if (n.role != target && n.entry->desc->name != target) continue;
    // A person typed it: a bare number for a parameter with a unit is
    // refused, as a script refuses it.
    if (!n.params->parse_assignment(assignment, error, plugin::BareNumber::kRefuse)) return false;
    // parse_assignment accepted it, so the split and the name are good.
    const auto a = n.params->split_assignment(assignment, nullptr);
    const uint32_t i = *n.params->index_of(a->name);
    if (std::find(n.touched.begin(), n.touched.end(), i) == n.touched.end())
      n.touched.push_back(i);
    applied = true;
  }
  if (!applied) {
    *error = "--set '" + text + "': no plugin or role named '" + target + "' in this run";
    return false;
  }
  return true;
}

std::optional<TimerEvent> parse_switch_time(const std::string& text, std::string* error) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    *error = "--switch '" + text + "': expected SECONDS=BEHAVIOR (e.g. 5=position_following)";
    return std::nullopt;
  }
  std::string when = text.substr(0, eq);
  if (!when.empty() && when.back() == 's') when.pop_back();
  char* end = nullptr;
  const double t = std::strtod(when.c_str(), &end);
  if (when.empty() || end != when.c_str() + when.size() || !(t >= 0) || !std::isfinite(t)) {
    *error = "--switch '" + text + "': '" + text.substr(0, eq) +
             "' is not a time in seconds (e.g. 5 or 2.5s)";
    return std::nullopt;
  }
  return TimerEvent{t};
}

PluginSpec plugin_spec(const Named& n) {
  PluginSpec p;
  p.plugin = n.entry->desc->name;
  for (uint32_t i : n.touched) p.params.push_back(read_param(*n.params, i));
  return p;
}

}  // namespace

const std::vector<std::string>& scene_flag_names() {
  // --rate and --free-run too: a script sets its rate itself.
  static const std::vector<std::string> names = {
      "master", "slave", "fixture", "behavior", "switch", "ramp", "combine",
      "model",  "curve", "set",     "watchdog", "rate",   "free-run"};
  return names;
}

std::optional<SceneSpec> spec_from_flags(const Args& args, const plugin::Registry& registry,
                                         std::string* error) {
  error->clear();  // Args::number reports through it and leaves it empty when fine
  SceneSpec spec;
  if (auto r = args.number("rate", 100, 20000, error)) spec.rate_hz = *r;
  if (!error->empty()) return std::nullopt;
  if (auto w = args.number("watchdog", 0.001, 10, error)) spec.watchdog_s = *w;
  if (!error->empty()) return std::nullopt;
  const std::string combine = args.value("combine").value_or("sum");
  if (combine != "sum" && combine != "priority") {
    *error = "--combine '" + combine + "' is unknown (expected sum or priority)";
    return std::nullopt;
  }

  std::vector<Named> named;
  auto add = [&](const std::string& role, vfix_kind kind, const std::string& name) {
    const PluginEntry* e = resolve(registry, kind, name, error);
    if (e == nullptr) return false;
    named.push_back(Named{role, e, std::make_unique<ParamSet>(*e->desc), {}});
    return true;
  };
  if (!add("master", VFIX_KIND_DEVICE, args.value("master").value_or("sim_master")))
    return std::nullopt;
  const std::string slave_name = args.value("slave").value_or("sim_slave");
  if (slave_name != "none" && !add("slave", VFIX_KIND_DEVICE, slave_name)) return std::nullopt;
  for (const auto& f : args.values("fixture"))
    if (!add("fixture", VFIX_KIND_FIXTURE, f)) return std::nullopt;
  for (const auto& b : args.values("behavior")) {
    for (const Named& n : named) {
      if (n.role == "behavior" && n.entry->desc->name == b) {
        *error = "--behavior '" + b + "' is given twice";
        return std::nullopt;
      }
    }
    if (!add("behavior", VFIX_KIND_BEHAVIOR, b)) return std::nullopt;
  }
  std::vector<std::pair<TimerEvent, std::string>> switches;
  for (const auto& text : args.values("switch")) {
    auto t = parse_switch_time(text, error);
    if (!t) return std::nullopt;
    const std::string mode = text.substr(text.find('=') + 1);
    bool known = false;
    for (const Named& n : named)
      known = known || (n.role == "behavior" && n.entry->desc->name == mode);
    if (!known) {
      *error = "--switch '" + text + "': '" + mode + "' is not one of this run's --behavior modes";
      return std::nullopt;
    }
    switches.emplace_back(*t, mode);
  }
  // In time order, as the rules are evaluated in order: two switches due in
  // the same period end in the later one.
  std::stable_sort(switches.begin(), switches.end(),
                   [](const auto& a, const auto& b) { return a.first.t_s < b.first.t_s; });
  if (auto r = args.number("ramp", 0.001, 60, error)) spec.ramp_s = *r;
  if (!error->empty()) return std::nullopt;
  for (const auto& s : args.values("set"))
    if (!apply_set(named, s, error)) return std::nullopt;

  for (const auto& text : args.values("model")) {
    auto parsed = model::parse_surface_spec(text, error);
    if (!parsed) return std::nullopt;
    spec.surfaces.push_back(SurfaceSpec{parsed->first, parsed->second, {}});
  }
  for (const auto& text : args.values("curve")) {
    auto parsed = model::parse_curve_spec(text, error);
    if (!parsed) return std::nullopt;
    spec.curves.push_back(CurveSpec{parsed->first, parsed->second, {}, {}});
  }

  std::vector<uint32_t> leaves;
  for (const Named& n : named) {
    if (n.role == "master" || n.role == "slave") {
      (n.role == "master" ? spec.master : spec.slave) = DeviceSpec{n.role, plugin_spec(n)};
    } else if (n.role == "fixture") {
      leaves.push_back(static_cast<uint32_t>(spec.nodes.size()));
      CompositionNode leaf;
      leaf.op = CompositionNode::Op::kFixture;
      leaf.fixture = static_cast<uint32_t>(spec.fixtures.size());
      spec.nodes.push_back(leaf);
      spec.fixtures.push_back(FixtureSpec{n.entry->desc->name, plugin_spec(n)});
    }
  }
  // The fixtures, summed or the first active one in the order given (curve
  // following before surface following), as one node every mode renders.
  std::optional<uint32_t> root;
  if (!leaves.empty()) {
    CompositionNode top;
    top.op = combine == "priority" ? CompositionNode::Op::kPriority : CompositionNode::Op::kSum;
    top.children = leaves;
    root = static_cast<uint32_t>(spec.nodes.size());
    spec.nodes.push_back(top);
  }
  for (const Named& n : named) {
    if (n.role != "behavior") continue;
    spec.modes.push_back(ModeSpec{n.entry->desc->name, plugin_spec(n), root});
  }
  for (const auto& [timer, mode] : switches) {
    RuleSpec r;
    r.trigger = timer;
    r.actions.push_back(SwitchAction{mode});
    spec.rules.push_back(std::move(r));
  }
  return spec;
}

}  // namespace vfix::cli
