// Rules: `on <trigger> [in <modes>] -> <action> {-> <action>}`. Triggers
// are events (pedal, button, done, timer) or conditions (a quantity
// compared with a value of its dimension); actions switch mode, stop, or
// update a surface and its curves from a mode's exploration data.
#include <vfix/abi.h>

#include <array>
#include <bit>
#include <cmath>

#include "core/register_method.hpp"
#include "dsl/builtins.hpp"
#include "dsl/plugin_call.hpp"
#include "dsl/text.hpp"
#include "plugin/suggest.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::dsl {
namespace {

struct Pedal {
  std::string_view name;
  uint32_t mask;
};
// The dVRK's pedals and switches, named as in abi.h's VFIX_BUTTON_*.
constexpr std::array<Pedal, 6> kPedals{{{"clutch", VFIX_BUTTON_CLUTCH},
                                        {"coag", VFIX_BUTTON_COAG},
                                        {"camera", VFIX_BUTTON_CAMERA},
                                        {"bicoag", VFIX_BUTTON_BICOAG},
                                        {"operator", VFIX_BUTTON_OPERATOR},
                                        {"gripper", VFIX_BUTTON_GRIPPER}}};

constexpr const char* kTriggers =
    "a trigger is pedal(\"coag\"), button(master, 3), done(mode), timer(5 s), or a condition: "
    "force(device), distance(device, model), speed(device), time or mode_time compared with "
    "< <= > >= and a value";

// What a condition's left side measures: its dimension and SI unit.
struct Measured {
  units::Dimension dim;
  std::string_view unit;
};

class RuleCompiler {
 public:
  RuleCompiler(Checker& c, const Stmt& s, RuleSpec& out) : c_(c), s_(s), out_(out) {}

  bool run() {
    bool ok = s_.has_compare ? condition() : event();
    for (const NameRef& m : s_.in_modes) {
      ok = resolve_mode(c_, m, "'in'") && ok;
      out_.in_modes.push_back(m.name);
    }
    for (std::size_t i = 0; i < s_.actions.size(); ++i) ok = action(i) && ok;
    return ok;
  }

 private:
  bool bind(const Expr& call, std::span<const BuiltinParam> params, std::vector<const Arg*>& args) {
    if (!bind_builtin(c_, call, params, args)) return false;
    for (std::size_t i = 0; i < params.size(); ++i)
      if (args[i] == nullptr) {
        c_.error(call.span, cat(call.text, "() needs ", params[i].name), kTriggers);
        return false;
      }
    return true;
  }

  bool event() {
    const Expr& e = *s_.trigger;
    if (e.kind == Expr::Kind::kCall &&
        (e.text == "force" || e.text == "distance" || e.text == "speed")) {
      c_.error(e.span, cat(c_.text(e.span), " is a condition: compare it with a value"),
               cat("e.g. on ", c_.text(e.span), " > ",
                   e.text == "force"   ? "3 N"
                   : e.text == "speed" ? "10 mm/s"
                                       : "2 mm",
                   " -> ..."));
      return false;
    }
    if (e.kind == Expr::Kind::kName && (e.text == "time" || e.text == "mode_time")) {
      c_.error(e.span, cat(e.text, " is a condition: compare it with a time"),
               cat("e.g. on ", e.text, " > 5 s -> ..."));
      return false;
    }
    if (e.kind != Expr::Kind::kCall) {
      const Value v = c_.eval(e);
      if (v.kind != Value::Kind::kBad)
        c_.error(e.span, cat("expected a trigger, got ", describe_value(v)), kTriggers);
      return false;
    }
    std::vector<const Arg*> args;
    if (e.text == "pedal") {
      static constexpr std::array<BuiltinParam, 1> kParams{{{"name", true}}};
      return bind(e, kParams, args) && pedal(*args[0]->value);
    }
    if (e.text == "button") {
      static constexpr std::array<BuiltinParam, 2> kParams{{{"device", true}, {"index", true}}};
      return bind(e, kParams, args) && button(*args[0]->value, *args[1]->value);
    }
    if (e.text == "done") {
      static constexpr std::array<BuiltinParam, 1> kParams{{{"mode", true}}};
      if (!bind(e, kParams, args)) return false;
      const Expr& m = *args[0]->value;
      if (m.kind != Expr::Kind::kName) {
        c_.error(m.span, "done() expects the name of a mode");
        return false;
      }
      out_.trigger = DoneEvent{m.text};
      return resolve_mode(c_, NameRef{m.text, m.span}, "done()");
    }
    if (e.text == "timer") {
      static constexpr std::array<BuiltinParam, 1> kParams{{{"after", true}}};
      if (!bind(e, kParams, args)) return false;
      const std::optional<Amount> t = c_.quantity(*args[0]->value, kTime, "s", "timer()",
                                                  "timer(5 s): once, 5 s after the start");
      if (!t) return false;
      if (t->si < 0) {
        c_.error(args[0]->value->span, cat("timer() ", t->text(), " is negative"));
        return false;
      }
      out_.trigger = TimerEvent{t->si};
      return true;
    }
    c_.error(e.name_span, cat("unknown trigger '", e.text, "'"), kTriggers);
    return false;
  }

  bool pedal(const Expr& e) {
    uint32_t bit = 0;
    if (!pedal_bit(c_, e, bit)) return false;
    out_.trigger = ButtonEvent{"master", bit};
    return true;
  }

  bool button(const Expr& device, const Expr& index) {
    Symbol* d = resolve_device(c_, device, "button()");
    const std::optional<Amount> q = c_.quantity(index, kDimensionless, "", "button()'s index",
                                                "button(master, 3): bit 3 of the device's buttons");
    if (d == nullptr || !q) return false;
    if (std::floor(q->si) != q->si || q->si < 0 || q->si > 31) {
      c_.error(index.span, cat("button index ", q->text(), " is not a whole number from 0 to 31"));
      return false;
    }
    out_.trigger = ButtonEvent{d->name, static_cast<uint32_t>(q->si)};
    return true;
  }

  // The left of a comparison: which quantity, of which device and model.
  bool measured(Condition& cond, Measured& m) {
    const Expr& e = *s_.trigger;
    if (e.kind == Expr::Kind::kName && (e.text == "time" || e.text == "mode_time")) {
      cond.quantity = e.text == "time" ? vfix::Quantity::kTime : vfix::Quantity::kModeTime;
      m = Measured{kTime, "s"};
      return true;
    }
    if (e.kind != Expr::Kind::kCall ||
        (e.text != "force" && e.text != "distance" && e.text != "speed")) {
      const Value v = e.kind == Expr::Kind::kCall ? Value::of(Value::Kind::kOther) : c_.eval(e);
      if (v.kind != Value::Kind::kBad)
        c_.error(e.span, cat("cannot compare ", c_.text(e.span)), kTriggers);
      return false;
    }
    std::vector<const Arg*> args;
    if (e.text == "distance") {
      static constexpr std::array<BuiltinParam, 2> kParams{{{"device", true}, {"to", true}}};
      if (!bind(e, kParams, args)) return false;
    } else {
      static constexpr std::array<BuiltinParam, 1> kParams{{{"device", true}}};
      if (!bind(e, kParams, args)) return false;
    }
    Symbol* d = resolve_device(c_, *args[0]->value, cat(e.text, "()"));
    bool ok = d != nullptr;
    if (d != nullptr) cond.device = d->name;
    if (e.text == "force") {
      cond.quantity = vfix::Quantity::kForce;
      m = Measured{kForce, "N"};
    } else if (e.text == "speed") {
      cond.quantity = vfix::Quantity::kSpeed;
      m = Measured{kVelocity, "m/s"};
    } else {
      cond.quantity = vfix::Quantity::kDistance;
      m = Measured{kLength, "m"};
      const Expr& to = *args[1]->value;
      if (to.kind != Expr::Kind::kName) {
        const Value v = c_.eval(to);
        if (v.kind != Value::Kind::kBad)
          c_.error(to.span, cat("distance() expects a model or a curve, got ", describe_value(v)));
        return false;
      }
      Symbol* s = c_.resolve(NameRef{to.text, to.span}, SymKind::kSurface);
      if (s == nullptr) return false;
      if (s->kind != SymKind::kSurface && s->kind != SymKind::kCurve) {
        c_.error(to.span, cat("'", s->name, "' is ", kind_noun(s->kind), c_.defined_at(*s),
                              "; distance() expects a model or a curve"));
        return false;
      }
      cond.model = s->name;
      ok = ok && !s->poisoned;
    }
    return ok;
  }

  bool condition() {
    Condition cond;
    Measured m;
    bool ok = measured(cond, m);
    switch (s_.compare) {
      case CompareOp::kLess: cond.compare = Compare::kLess; break;
      case CompareOp::kLessEqual: cond.compare = Compare::kLessEqual; break;
      case CompareOp::kGreater: cond.compare = Compare::kGreater; break;
      case CompareOp::kGreaterEqual: cond.compare = Compare::kGreaterEqual; break;
    }
    const Value v = c_.eval(*s_.threshold);
    if (v.kind == Value::Kind::kBad) return false;
    const std::string lhs(c_.text(s_.trigger->span));
    if (v.kind != Value::Kind::kQuantity) {
      c_.error(s_.threshold->span, cat(lhs, " is compared with ", describe_value(v)),
               cat("compare it with ", units::describe(m.dim), ", e.g. ", lhs, " > 3 ", m.unit));
      return false;
    }
    if (!ok) return false;
    if (v.q.has_unit && v.q.dim != m.dim) {
      c_.error(s_.threshold->span,
               cat(lhs, " is ", units::describe(m.dim), " (", m.unit, "); ", v.q.text(), " is ",
                   units::describe(v.q.dim)),
               cat("compare like with like: ", lhs, " ", c_.text(s_.compare_span), " ",
                   units::format_number(v.q.written), " ", m.unit));
      return false;
    }
    if (!c_.check_dimension(v.q, m.dim, m.unit, lhs, cat(lhs, " is ", units::describe(m.dim))))
      return false;
    cond.threshold = v.q.si;
    out_.trigger = std::move(cond);
    return true;
  }

  bool action(std::size_t i) {
    const ActionAst& a = s_.actions[i];
    if (i > 0 && s_.actions[i - 1].stop) {
      c_.error(a.span, "nothing runs after 'stop'", "stop ends the run: make it the last action");
      return false;
    }
    if (a.stop) {
      out_.actions.emplace_back(StopAction{});
      return true;
    }
    const Expr& e = *a.expr;
    if (e.kind == Expr::Kind::kName) {
      out_.actions.emplace_back(SwitchAction{e.text});
      return resolve_mode(c_, NameRef{e.text, e.span}, "a rule's action");
    }
    if (e.kind == Expr::Kind::kCall && e.text == "update") return update(e);
    const Value v = e.kind == Expr::Kind::kCall ? Value::of(Value::Kind::kOther) : c_.eval(e);
    if (v.kind != Value::Kind::kBad)
      c_.error(e.kind == Expr::Kind::kCall ? e.name_span : e.span,
               cat("expected an action, got ",
                   e.kind == Expr::Kind::kCall ? cat("'", e.text, "()'") : describe_value(v)),
               "an action is a mode's name (switch to it), stop, or update(model, curves..., from: "
               "mode)");
    return false;
  }

  bool update(const Expr& e) {
    UpdateAction u;
    bool ok = true;
    const Arg* from = nullptr;
    std::vector<const Arg*> models;
    for (const Arg& a : e.args) {
      if (a.name.empty()) {
        models.push_back(&a);
      } else if (a.name == "probe_radius") {
        const std::optional<Amount> q = c_.quantity(*a.value, kLength, "m", "probe_radius",
                                                    "the ball probe's radius");
        if (!q) {
          ok = false;
        } else if (!(q->si >= 0 && q->si <= 0.05)) {
          c_.error(a.value->span, cat("probe_radius: expected 0 to 50 mm, got ", q->text()));
          ok = false;
        } else {
          u.probe_radius = q->si;
        }
      } else if (a.name == "sensor_bias") {
        const Value v = c_.eval(*a.value);
        bool good = v.kind == Value::Kind::kVector && v.items.size() == 3;
        for (std::size_t i = 0; good && i < 3; ++i)
          good = v.items[i].has_unit && v.items[i].dim == kForce && std::isfinite(v.items[i].si) &&
                 std::abs(v.items[i].si) <= 10;
        if (!good) {
          if (v.kind != Value::Kind::kBad)
            c_.error(a.value->span,
                     cat("sensor_bias: expected a force vector within 10 N per axis, got ",
                         describe_value(v)),
                     "sensor_bias: (0.02, -0.01, 0.05) N");
          ok = false;
        } else {
          for (std::size_t i = 0; i < 3; ++i) u.sensor_bias[i] = v.items[i].si;
        }
      } else if (a.name == "method") {
        if (!u.method.empty()) {
          c_.error(a.name_span, "'method' is given twice");
          ok = false;
        }
        ok = method(*a.value, u) && ok;
      } else if (a.name == "from") {
        if (from != nullptr) {
          c_.error(a.name_span, "'from' is given twice");
          ok = false;
        }
        from = &a;
      } else {
        c_.error(a.name_span, cat("update() has no argument '", a.name, "'"),
                 "update(surface, curves on it..., from: mode, probe_radius: 3 mm, sensor_bias: (0, 0, 0) N, "
                 "method: surface)");
        ok = false;
      }
    }
    if (models.empty()) {
      c_.error(e.span, "update() needs the surface to update",
               "update(surface, curves on it..., from: mode)");
      ok = false;
    }
    for (std::size_t k = 0; k < models.size(); ++k) {
      const Expr& m = *models[k]->value;
      const SymKind want = k == 0 ? SymKind::kSurface : SymKind::kCurve;
      const std::string what =
          k == 0 ? "update() updates a surface model" : "update()'s further arguments are curves";
      if (m.kind != Expr::Kind::kName) {
        const Value v = c_.eval(m);
        if (v.kind != Value::Kind::kBad) c_.error(m.span, cat(what, ", got ", describe_value(v)));
        ok = false;
        continue;
      }
      Symbol* s = c_.resolve(NameRef{m.text, m.span}, want);
      if (s == nullptr || !c_.expect_kind(*s, m.span, want, what)) {
        ok = false;
        continue;
      }
      if (k == 0) {
        u.surface = s->name;
      } else {
        u.curves.push_back(s->name);
        if (!u.surface.empty() && !s->poisoned && s->on_surface != u.surface) {
          c_.error(
              m.span,
              cat("curve '", s->name, "' is not on '", u.surface, "'",
                  s->on_surface.empty() ? std::string() : cat(" (it is on '", s->on_surface, "')")),
              cat("update() moves a surface and the curves defined on it (curve(..., on: ",
                  u.surface, "))"));
          ok = false;
        }
      }
    }
    if (from == nullptr) {
      c_.error(e.span, "update() needs from: <mode>",
               "the mode whose exploration data deforms the model");
      ok = false;
    } else if (from->value->kind != Expr::Kind::kName) {
      c_.error(from->value->span, "from: expects a mode's name");
      ok = false;
    } else {
      u.from_mode = from->value->text;
      ok = resolve_mode(c_, NameRef{from->value->text, from->value->span}, "from:") && ok;
    }
    out_.actions.emplace_back(std::move(u));
    return ok;
  }

  // method: one of core's live registration methods, a bare name. A method
  // that exists but assumes the scan covers the whole organ (cpd_rigid,
  // cpd_affine) is named as such rather than "unknown".
  bool method(const Expr& e, UpdateAction& u) {
    std::vector<std::string_view> live;
    for (const RegisterMethodInfo& m : register_methods())
      if (m.live) live.push_back(m.name);
    if (e.kind == Expr::Kind::kName) {
      const std::optional<RegisterMethod> m = parse_register_method(e.text);
      if (m && e.text == name(*m) && !info(*m).live) {
        c_.error(e.span, cat("method ", name(*m), " is not offered to update()"),
                 "an exploration covers part of the organ: method is one of the live methods, e.g. "
                 "method: surface");
        return false;
      }
    }
    const std::optional<std::string> got = choice(c_, e, "method", live);
    if (!got) return false;
    u.method = *got;
    return true;
  }

  Checker& c_;
  const Stmt& s_;
  RuleSpec& out_;
};

}  // namespace

bool pedal_bit(Checker& c, const Expr& e, uint32_t& bit) {
  if (e.kind == Expr::Kind::kName && c.find(e.text) == nullptr) {
    c.error(e.span, cat("unknown identifier '", e.text, "'; text is quoted: \"", e.text, "\""));
    return false;
  }
  const Value v = c.eval(e);
  if (v.kind == Value::Kind::kBad) return false;
  std::vector<std::string_view> names;
  for (const Pedal& p : kPedals) names.push_back(p.name);
  if (v.kind != Value::Kind::kString) {
    c.error(e.span, cat("pedal() expects a pedal's name, got ", describe_value(v)),
            "pedal(\"coag\"); the pedals: clutch, coag, camera, bicoag, operator, gripper");
    return false;
  }
  for (const Pedal& p : kPedals)
    if (p.name == v.text) {
      bit = static_cast<uint32_t>(std::countr_zero(p.mask));
      return true;
    }
  const std::vector<std::string> near =
      v.text.size() <= 64 ? plugin::suggest_names(v.text, names) : std::vector<std::string>{};
  c.error(e.span, cat("unknown pedal \"", v.text, "\""),
          near.empty() ? "the pedals: clutch, coag, camera, bicoag, operator, gripper"
                       : cat("did you mean \"", near[0], "\"?"));
  return false;
}

bool compile_rule(Checker& c, const Stmt& s, RuleSpec& out) {
  out.origin = origin_of(c.sources(), s.keyword);
  return RuleCompiler(c, s, out).run();
}

}  // namespace vfix::dsl
