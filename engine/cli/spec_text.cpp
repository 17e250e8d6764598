#include "cli/spec_text.hpp"

#include <cstdio>
#include <variant>

#include <vfix/abi.h>

#include "core/units.hpp"

namespace vfix::cli {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string num(double x) { return units::format_number(x); }

std::string quantity(double x, const char* unit) { return units::format_quantity(x, unit); }

const char* button_name(uint32_t bit) {
  switch (1u << bit) {
    case VFIX_BUTTON_CLUTCH: return "clutch";
    case VFIX_BUTTON_COAG: return "coag";
    case VFIX_BUTTON_CAMERA: return "camera";
    case VFIX_BUTTON_BICOAG: return "bicoag";
    case VFIX_BUTTON_OPERATOR: return "operator";
    case VFIX_BUTTON_GRIPPER: return "gripper";
  }
  return nullptr;
}

const char* compare_text(Compare c) {
  switch (c) {
    case Compare::kLess: return "<";
    case Compare::kLessEqual: return "<=";
    case Compare::kGreater: return ">";
    case Compare::kGreaterEqual: return ">=";
  }
  return "?";
}

std::string trigger_text(const Trigger& t) {
  return std::visit(
      Overloaded{
          [](const ButtonEvent& e) {
            // As the script would write it: pedal("coag") for a named bit of
            // the master, button(device, bit) otherwise.
            const char* name = e.bit < 32 ? button_name(e.bit) : nullptr;
            if (name != nullptr && e.device == "master")
              return "pedal(\"" + std::string(name) + "\")";
            return "button(" + e.device + ", " + std::to_string(e.bit) + ")";
          },
          [](const DoneEvent& e) { return "done(" + e.mode + ")"; },
          [](const TimerEvent& e) { return "timer(" + quantity(e.t_s, "s") + ")"; },
          [](const Condition& c) {
            std::string q;
            const char* unit = "";
            switch (c.quantity) {
              case Quantity::kForce: q = "force(" + c.device + ")"; unit = "N"; break;
              case Quantity::kDistance:
                q = "distance(" + c.device + ", " + c.model + ")";
                unit = "m";
                break;
              case Quantity::kSpeed: q = "speed(" + c.device + ")"; unit = "m/s"; break;
              case Quantity::kTime: q = "time"; unit = "s"; break;
              case Quantity::kModeTime: q = "mode_time"; unit = "s"; break;
            }
            return q + " " + compare_text(c.compare) + " " + quantity(c.threshold, unit);
          },
      },
      t);
}

std::string action_text(const Action& a) {
  return std::visit(Overloaded{
                        [](const SwitchAction& s) { return s.mode; },
                        [](const StopAction&) { return std::string("stop"); },
                        [](const UpdateAction& u) {
                          std::string out = "update(" + u.surface;
                          for (const auto& c : u.curves) out += ", " + c;
                          out += ", from: " + u.from_mode;
                          if (!u.method.empty()) out += ", method: " + u.method;
                          return out + ")";
                        },
                    },
                    a);
}

const char* unit_of(const plugin::Registry* reg, vfix_kind kind, const std::string& plugin,
                    const std::string& param) {
  if (reg == nullptr) return "";
  const plugin::PluginEntry* e = reg->find(kind, plugin);
  if (e == nullptr) return "";
  for (uint32_t i = 0; i < e->desc->param_count; ++i)
    if (param == e->desc->params[i].name && e->desc->params[i].unit != nullptr)
      return e->desc->params[i].unit;
  return "";
}

std::string value_text(const ParamValue& v, const char* unit) {
  switch (v.type) {
    case VFIX_PARAM_BOOL: return v.number != 0 ? "true" : "false";
    case VFIX_PARAM_STRING: return "\"" + v.text + "\"";
    case VFIX_PARAM_MODEL:
    case VFIX_PARAM_CURVE: return v.text.empty() ? "none" : v.text;
    case VFIX_PARAM_VEC3: {
      std::string out = "(" + num(v.vec[0]) + ", " + num(v.vec[1]) + ", " + num(v.vec[2]) + ")";
      return *unit != '\0' ? out + " " + unit : out;
    }
    default: return quantity(v.number, unit);
  }
}

std::string plugin_text(const PluginSpec& p, vfix_kind kind, const plugin::Registry* reg) {
  std::string out = p.plugin;
  if (p.params.empty()) return out;
  out += " (";
  for (std::size_t i = 0; i < p.params.size(); ++i) {
    const ParamValue& v = p.params[i];
    out += (i > 0 ? ", " : "") + v.name + ": " +
           value_text(v, unit_of(reg, kind, p.plugin, v.name));
  }
  return out + ")";
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.resize(width, ' ');
  return s + " ";
}

std::string node_head(const SceneSpec& spec, const CompositionNode& n) {
  switch (n.op) {
    case CompositionNode::Op::kFixture:
      return n.fixture < spec.fixtures.size() ? spec.fixtures[n.fixture].name : "?";
    case CompositionNode::Op::kSum: return "sum";
    case CompositionNode::Op::kPriority: return "priority (the first active)";
    case CompositionNode::Op::kGate:
      return "gate within " + quantity(n.distance_m, "m") + ", hysteresis " +
             quantity(n.hysteresis_m, "m");
    case CompositionNode::Op::kScale: return "scale x" + num(n.factor);
  }
  return "?";
}

// The tree under node `i`, one line per node, children indented.
void node_tree(const SceneSpec& spec, uint32_t i, const std::string& indent, std::string& out,
               int depth = 0) {
  if (i >= spec.nodes.size() || depth > 64) {
    out += indent + "?\n";
    return;
  }
  const CompositionNode& n = spec.nodes[i];
  out += indent + (n.name.empty() ? "" : n.name + ": ") + node_head(spec, n) + "\n";
  for (uint32_t c : n.children) node_tree(spec, c, indent + "  ", out, depth + 1);
}

// "mm" for a file in millimetres; "0.0254 m per unit" for anything unnamed.
std::string length_unit(double metres_per_unit) {
  if (metres_per_unit == 1) return "units m";
  if (metres_per_unit == 1e-2) return "units cm";
  if (metres_per_unit == 1e-3) return "units mm";
  return quantity(metres_per_unit, "m") + " per unit";
}

const char* fit_name(model::CurveFit f) {
  switch (f) {
    case model::CurveFit::kPolyline: return "polyline";
    case model::CurveFit::kSpline: return "spline";
    case model::CurveFit::kBernstein: return "bernstein";
  }
  return "?";
}

void write_node_json(JsonWriter& w, const SceneSpec& spec, uint32_t i, int depth = 0) {
  w.begin_object();
  if (i < spec.nodes.size() && depth <= 64) {
    const CompositionNode& n = spec.nodes[i];
    static const char* kOps[] = {"fixture", "sum", "gate", "priority", "scale"};
    w.field("op", kOps[static_cast<int>(n.op)]);
    if (!n.name.empty()) w.field("name", n.name);
    if (n.op == CompositionNode::Op::kFixture && n.fixture < spec.fixtures.size())
      w.field("fixture", spec.fixtures[n.fixture].name);
    if (n.op == CompositionNode::Op::kGate)
      w.field("distance_m", n.distance_m).field("hysteresis_m", n.hysteresis_m);
    if (n.op == CompositionNode::Op::kScale) w.field("factor", n.factor);
    w.field("origin", n.origin.text());
    if (!n.children.empty()) {
      w.key("children").begin_array();
      for (uint32_t c : n.children) write_node_json(w, spec, c, depth + 1);
      w.end_array();
    }
  }
  w.end_object();
}

// Values in SI (the schema's unit), as the spec holds them.
void write_plugin_json(JsonWriter& w, const PluginSpec& p) {
  w.field("plugin", p.plugin).field("origin", p.origin.text());
  w.key("params").begin_object();
  for (const ParamValue& v : p.params) {
    w.key(v.name);
    switch (v.type) {
      case VFIX_PARAM_BOOL: w.value(v.number != 0); break;
      case VFIX_PARAM_STRING:
      case VFIX_PARAM_MODEL:
      case VFIX_PARAM_CURVE: w.value(v.text); break;
      case VFIX_PARAM_VEC3:
        w.begin_array().value(v.vec[0]).value(v.vec[1]).value(v.vec[2]).end_array();
        break;
      default: w.value(v.number); break;
    }
  }
  w.end_object();
}

}  // namespace

std::string rule_text(const RuleSpec& rule) {
  std::string out = "on " + trigger_text(rule.trigger);
  if (!rule.in_modes.empty()) {
    out += " in ";
    for (std::size_t i = 0; i < rule.in_modes.size(); ++i)
      out += (i > 0 ? ", " : "") + rule.in_modes[i];
  }
  for (const Action& a : rule.actions) out += " -> " + action_text(a);
  return out;
}

std::string format_spec_text(const SceneSpec& spec, const plugin::Registry* reg) {
  std::string out;
  const std::size_t w = 12;
  out += "scene\n";
  out += "  " + pad("rate", w) + quantity(spec.rate_hz, "Hz") + "\n";
  out += "  " + pad("ramp", w) + quantity(spec.ramp_s, "s") + "\n";
  out += "  " + pad("watchdog", w) +
         (spec.watchdog_s > 0 ? quantity(spec.watchdog_s, "s") : "the devices' own") + "\n";
  for (const auto& s : spec.sources) out += "  " + pad("source", w) + s.string() + "\n";
  for (const auto& d : spec.plugin_dirs) out += "  " + pad("plugins", w) + d.string() + "\n";

  out += "devices\n";
  for (const std::optional<DeviceSpec>* d : {&spec.master, &spec.slave}) {
    if (!d->has_value()) continue;
    out += "  " + pad((*d)->role, w) + plugin_text((*d)->plugin, VFIX_KIND_DEVICE, reg) + "\n";
  }
  if (!spec.slave) out += "  " + pad("slave", w) + "none\n";

  if (!spec.surfaces.empty()) out += "models\n";
  for (const SurfaceSpec& s : spec.surfaces)
    out += "  " + pad(s.name, w) + "mesh " + s.source.path.string() + ", units " +
           s.source.units_name + ", backend " +
           std::string(model::backend_name(s.source.backend)) + "\n";
  if (!spec.curves.empty()) out += "curves\n";
  for (const CurveSpec& c : spec.curves) {
    out += "  " + pad(c.name, w) + "curve " + c.source.path.string() + ", " +
           length_unit(c.source.metres_per_unit) + ", fit " + fit_name(c.source.fit);
    if (c.source.fit == model::CurveFit::kBernstein)
      out += " of order " + std::to_string(c.source.bernstein_order);
    out += c.source.on_surface.empty() ? ", free" : ", on " + c.source.on_surface;
    out += "\n";
  }

  if (!spec.fixtures.empty()) out += "fixtures\n";
  for (const FixtureSpec& f : spec.fixtures)
    out += "  " + pad(f.name, w) + plugin_text(f.plugin, VFIX_KIND_FIXTURE, reg) + "\n";

  out += "modes\n";
  for (const ModeSpec& m : spec.modes) {
    out += "  " + pad(m.name, w) + plugin_text(m.plugin, VFIX_KIND_BEHAVIOR, reg) + "\n";
    if (!m.fixtures) {
      out += "    fixtures none\n";
      continue;
    }
    out += "    fixtures\n";
    node_tree(spec, *m.fixtures, "      ", out);
  }
  if (spec.modes.empty()) out += "  (none: the master feels the fixtures, the slave follows)\n";
  const std::string start =
      !spec.start_mode.empty() ? spec.start_mode
                               : (spec.modes.empty() ? std::string("none") : spec.modes[0].name);
  out += "  " + pad("start", w) + start + "\n";

  out += "rules\n";
  for (const RuleSpec& r : spec.rules) {
    const std::string where = r.origin.text();
    out += "  " + (where.empty() ? std::string("command line") : where) + "  " + rule_text(r) +
           "\n";
  }
  if (spec.rules.empty()) out += "  (none)\n";
  return out;
}

void write_spec_json(JsonWriter& w, const SceneSpec& spec, const plugin::Registry*) {
  w.begin_object();
  w.field("rate_hz", spec.rate_hz).field("ramp_s", spec.ramp_s);
  w.field("watchdog_s", spec.watchdog_s);
  w.key("sources").begin_array();
  for (const auto& s : spec.sources) w.value(s.string());
  w.end_array();
  w.key("plugin_dirs").begin_array();
  for (const auto& d : spec.plugin_dirs) w.value(d.string());
  w.end_array();
  w.key("devices").begin_object();
  for (const std::optional<DeviceSpec>* d : {&spec.master, &spec.slave}) {
    if (!d->has_value()) continue;
    w.key((*d)->role).begin_object();
    write_plugin_json(w, (*d)->plugin);
    w.end_object();
  }
  w.end_object();
  w.key("models").begin_array();
  for (const SurfaceSpec& s : spec.surfaces) {
    w.begin_object().field("name", s.name).field("file", s.source.path.string());
    w.field("units", s.source.units_name).field("metres_per_unit", s.source.metres_per_unit);
    w.field("backend", std::string(model::backend_name(s.source.backend)));
    w.field("origin", s.origin.text()).end_object();
  }
  w.end_array();
  w.key("curves").begin_array();
  for (const CurveSpec& c : spec.curves) {
    w.begin_object().field("name", c.name).field("file", c.source.path.string());
    w.field("metres_per_unit", c.source.metres_per_unit).field("fit", fit_name(c.source.fit));
    if (c.source.fit == model::CurveFit::kBernstein)
      w.field("order", static_cast<int64_t>(c.source.bernstein_order));
    w.field("on", c.source.on_surface).field("origin", c.origin.text()).end_object();
  }
  w.end_array();
  w.key("fixtures").begin_array();
  for (const FixtureSpec& f : spec.fixtures) {
    w.begin_object().field("name", f.name);
    write_plugin_json(w, f.plugin);
    w.end_object();
  }
  w.end_array();
  w.key("modes").begin_array();
  for (const ModeSpec& m : spec.modes) {
    w.begin_object().field("name", m.name);
    write_plugin_json(w, m.plugin);
    w.key("fixtures");
    if (m.fixtures) {
      write_node_json(w, spec, *m.fixtures);
    } else {
      w.null();
    }
    w.end_object();
  }
  w.end_array();
  w.field("start", !spec.start_mode.empty()
                       ? spec.start_mode
                       : (spec.modes.empty() ? std::string() : spec.modes[0].name));
  w.key("rules").begin_array();
  for (const RuleSpec& r : spec.rules)
    w.begin_object().field("origin", r.origin.text()).field("rule", rule_text(r)).end_object();
  w.end_array();
  w.end_object();
}

}  // namespace vfix::cli
