#include "dsl/plugin_call.hpp"
#include "dsl/text.hpp"

#include <array>

#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "plugin/suggest.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::dsl {
namespace {

constexpr std::array<vfix_kind, 3> kKinds{VFIX_KIND_FIXTURE, VFIX_KIND_BEHAVIOR, VFIX_KIND_DEVICE};

std::string needs(vfix_kind kind) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return "a fixture expression needs a fixture plugin";
    case VFIX_KIND_BEHAVIOR: return "a mode needs a behaviour plugin";
    default: return "a device needs a device plugin";
  }
}

// The language's own functions, for a clearer message than "unknown
// plugin" when one is used where it does not belong.
std::string builtin_hint(std::string_view name) {
  if (name == "mesh") return "mesh() makes a surface model: model NAME = mesh(\"file\", units: mm)";
  if (name == "curve")
    return "curve() makes a curve model: curve NAME = curve(\"file\", units: mm)";
  if (name == "scan_plan")
    return "scan_plan() makes a curve model: curve NAME = scan_plan(\"region.csv\", units: mm, "
           "spacing: 2 mm)";
  if (name == "priority" || name == "gate" || name == "scale")
    return cat(name, "() composes fixtures: fixture NAME = ", name, "(...)");
  if (name == "pedal" || name == "button" || name == "done" || name == "timer" || name == "force" ||
      name == "distance" || name == "speed")
    return cat(name, "() is a rule's trigger: on ", name, "(...) -> ...");
  if (name == "update") return "update() is a rule's action: on ... -> update(model, from: mode)";
  return {};
}

std::string join_names(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  return out;
}

std::string did_you_mean(const std::vector<std::string>& names) {
  if (names.empty()) return {};
  std::string out = "did you mean ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += "'" + names[i] + "'";
  }
  out += "?";
  return out;
}

const plugin::PluginEntry* find_plugin(Checker& c, const Expr& call, vfix_kind kind) {
  const plugin::Registry& reg = c.registry();
  if (const plugin::PluginEntry* e = reg.find(kind, call.text)) return e;
  for (const vfix_kind other : kKinds) {
    if (other == kind || reg.find(other, call.text) == nullptr) continue;
    c.error(call.name_span,
            cat("'", call.text, "' is a ", kind_word(other), " plugin; ", needs(kind)));
    return nullptr;
  }
  std::string detail = builtin_hint(call.text);
  if (detail.empty() && call.text.size() <= 64) detail = did_you_mean(reg.suggest(kind, call.text));
  if (detail.empty()) {
    std::vector<std::string_view> names;
    for (const plugin::PluginEntry* e : reg.entries())
      if (e->kind == kind) names.emplace_back(e->desc->name);
    detail = names.empty() ? cat("no ", kind_word(kind),
                                 " plugin is loaded (a `plugins \"dir\"` statement says where "
                                 "they are)")
                           : cat("the ", kind_word(kind), " plugins are: ", join_names(names));
  }
  c.error(call.name_span, cat("unknown ", kind_word(kind), " plugin '", call.text, "'"),
          std::move(detail));
  return nullptr;
}

// Converts and sets one argument; every failure reported.
class ArgBinder {
 public:
  ArgBinder(Checker& c, const vfix_plugin_descriptor& desc, plugin::ParamSet& set)
      : c_(c), desc_(desc), set_(set) {}

  bool bind(uint32_t i, const Arg& arg, ParamValue& out) {
    const vfix_param_desc& q = set_.schema(i);
    index_ = i;
    who_ = cat(desc_.name, ".", q.name);
    doc_ = q.doc != nullptr && *q.doc != '\0' ? cat(who_, ": ", q.doc) : std::string();
    out.name = q.name;
    out.type = q.type;
    out.origin = origin_of(c_.sources(), arg.span);
    const Expr& e = *arg.value;
    switch (q.type) {
      case VFIX_PARAM_REAL:
      case VFIX_PARAM_INT: return number(i, e, out);
      case VFIX_PARAM_BOOL: return boolean(e, out);
      case VFIX_PARAM_STRING: return text(e, out);
      case VFIX_PARAM_VEC3: return vec3(i, e, out);
      case VFIX_PARAM_MODEL: return model(e, SymKind::kSurface, out);
      case VFIX_PARAM_CURVE: return model(e, SymKind::kCurve, out);
      default:
        c_.error(arg.span, cat(who_, " has a type this vfix cannot set from a script"));
        return false;
    }
  }

 private:
  units::Dimension dimension(const vfix_param_desc& q) const {
    const std::optional<units::Unit> u = units::parse(q.unit != nullptr ? q.unit : "", nullptr);
    return u ? u->dim : units::Dimension{};
  }
  std::string unit(const vfix_param_desc& q) const { return q.unit != nullptr ? q.unit : ""; }

  std::string expectation(const vfix_param_desc& q) const {
    const units::Dimension d = dimension(q);
    switch (q.type) {
      case VFIX_PARAM_INT: return "an integer";
      case VFIX_PARAM_BOOL: return "true or false";
      case VFIX_PARAM_STRING: return "a string";
      case VFIX_PARAM_VEC3:
        return d.dimensionless() ? "a vector (x, y, z)" : cat("a vector (x, y, z) in ", unit(q));
      case VFIX_PARAM_MODEL: return "a surface model";
      case VFIX_PARAM_CURVE: return "a curve";
      default: return d.dimensionless() ? "a number" : cat(units::describe(d), " (", unit(q), ")");
    }
  }

  bool wrong(const Expr& e, const Value& v) {
    c_.error(e.span,
             cat(who_, " expects ", expectation(set_.schema(index_)), ", got ", describe_value(v)),
             doc_);
    return false;
  }

  // The value of `e`; an unknown bare name where text is expected gets the
  // hint that text is quoted.
  Value value(const Expr& e, bool text_expected) {
    if (text_expected && e.kind == Expr::Kind::kName && c_.find(e.text) == nullptr) {
      c_.error(e.span, cat("unknown identifier '", e.text, "'; text is quoted: \"", e.text, "\""),
               doc_);
      return Value{};
    }
    return c_.eval(e);
  }

  bool number(uint32_t i, const Expr& e, ParamValue& out) {
    const vfix_param_desc& q = set_.schema(i);
    const Value v = value(e, false);
    if (v.kind == Value::Kind::kBad) return false;
    if (v.kind != Value::Kind::kQuantity) return wrong(e, v);
    if (!c_.check_dimension(v.q, dimension(q), unit(q), who_, doc_)) return false;
    std::string why;
    if (!set_.set(q.name, v.q.si, &why)) {
      std::string detail;
      if (v.q.has_unit && v.q.si != v.q.written)
        detail = cat(v.q.text(), " is ", units::format_quantity(v.q.si, unit(q)));
      c_.error(e.span, std::move(why), std::move(detail));
      return false;
    }
    out.number = v.q.si;
    return true;
  }

  bool boolean(const Expr& e, ParamValue& out) {
    const Value v = value(e, false);
    if (v.kind == Value::Kind::kBad) return false;
    if (v.kind != Value::Kind::kBool) return wrong(e, v);
    set_.set_bool(out.name, v.flag, nullptr);
    out.number = v.flag ? 1 : 0;
    return true;
  }

  bool text(const Expr& e, ParamValue& out) {
    const Value v = value(e, true);
    if (v.kind == Value::Kind::kBad) return false;
    if (v.kind != Value::Kind::kString) return wrong(e, v);
    std::string why;
    if (!set_.set_string(out.name, v.text, &why)) {
      c_.error(e.span, std::move(why), doc_);
      return false;
    }
    out.text = v.text;
    return true;
  }

  bool vec3(uint32_t i, const Expr& e, ParamValue& out) {
    const vfix_param_desc& q = set_.schema(i);
    const Value v = value(e, false);
    if (v.kind == Value::Kind::kBad) return false;
    if (v.kind != Value::Kind::kVector) return wrong(e, v);
    bool ok = true;
    std::array<double, 3> si{};
    bool any_unit = false;
    for (const Amount& x : v.items) any_unit = any_unit || x.has_unit;
    if (v.vector_unit || !any_unit) {
      // One unit for the three (or none): one message for the vector.
      Amount whole = v.items[0];
      whole.span = e.span;
      whole.shown =
          cat("(", v.items[0].number(), ", ", v.items[1].number(), ", ", v.items[2].number(), ")");
      ok = c_.check_dimension(whole, dimension(q), unit(q), who_, doc_);
    } else {
      for (const Amount& x : v.items)
        ok = c_.check_dimension(x, dimension(q), unit(q), who_, doc_) && ok;
    }
    for (std::size_t k = 0; k < 3; ++k) si[k] = v.items[k].si;
    if (!ok) return false;
    std::string why;
    if (!set_.set_vec3(q.name, si, &why)) {
      c_.error(e.span, std::move(why), doc_);
      return false;
    }
    out.vec = si;
    return true;
  }

  bool model(const Expr& e, SymKind want, ParamValue& out) {
    const std::string what = want == SymKind::kSurface ? "a surface model" : "a curve";
    if (e.kind == Expr::Kind::kString) {
      c_.error(e.span, cat(who_, " expects ", what, ", named without quotes"),
               cat("write ", out.name, ": ", e.text));
      return false;
    }
    if (e.kind != Expr::Kind::kName) {
      const Value v = c_.eval(e);
      if (v.kind == Value::Kind::kBad) return false;
      c_.error(e.span, cat(who_, " expects ", what, ", got ", describe_value(v)), doc_);
      return false;
    }
    Symbol* s = c_.resolve(NameRef{e.text, e.span}, want);
    if (s == nullptr) return false;
    if (!c_.expect_kind(*s, e.span, want, cat(out.name, " expects ", what))) return false;
    if (s->poisoned) return false;
    set_.set_string(out.name, s->name, nullptr);
    out.text = s->name;
    return true;
  }

  Checker& c_;
  const vfix_plugin_descriptor& desc_;
  plugin::ParamSet& set_;
  uint32_t index_ = 0;
  std::string who_;
  std::string doc_;
};

// For a positional quantity with a unit: the parameter it was probably
// meant for, the first of the same dimension ("name it: stiffness: 800 N/m").
std::string name_for(Checker& c, const plugin::ParamSet& set, const Expr& e) {
  if (e.kind != Expr::Kind::kNumber || !e.unit.present()) return {};
  const std::optional<units::Unit> u = units::parse(e.unit.text, nullptr);
  if (!u) return {};
  for (uint32_t i = 0; i < set.size(); ++i) {
    const vfix_param_desc& q = set.schema(i);
    if (q.type != VFIX_PARAM_REAL && q.type != VFIX_PARAM_VEC3) continue;
    const std::optional<units::Unit> d = units::parse(q.unit != nullptr ? q.unit : "", nullptr);
    if (d && d->dim == u->dim && !u->dim.dimensionless())
      return cat("name it: ", q.name, ": ", c.text(e.span));
  }
  return {};
}

// One argument without a name: a model or curve, bound to the first
// parameter of its kind not bound yet. False after reporting.
bool bind_positional(Checker& c, const vfix_plugin_descriptor& desc, const plugin::ParamSet& set,
                     const std::string& all, const Arg& a, std::vector<const Arg*>& bound) {
  const Expr& e = *a.value;
  Symbol* s = e.kind == Expr::Kind::kName ? c.find(e.text) : nullptr;
  if (e.kind == Expr::Kind::kName && s == nullptr) {
    c.resolve(NameRef{e.text, e.span});  // reports the unknown name
    return false;
  }
  if (s == nullptr || (s->kind != SymKind::kSurface && s->kind != SymKind::kCurve)) {
    std::string hint = name_for(c, set, e);
    if (hint.empty()) hint = cat("give the others as name: value (", all, ")");
    c.error(e.span, "an argument without a name must be a model or a curve", std::move(hint));
    return false;
  }
  const uint32_t want = s->kind == SymKind::kSurface ? VFIX_PARAM_MODEL : VFIX_PARAM_CURVE;
  bool has_kind = false;
  uint32_t other = set.size();  // the first free parameter of the other kind
  for (uint32_t i = 0; i < set.size(); ++i) {
    const uint32_t type = set.schema(i).type;
    if (type == want && bound[i] == nullptr) {
      bound[i] = &a;
      return true;
    }
    has_kind = has_kind || type == want;
    if (other == set.size() && bound[i] == nullptr &&
        (type == VFIX_PARAM_MODEL || type == VFIX_PARAM_CURVE))
      other = i;
  }
  s->used = true;
  if (!has_kind && other < set.size()) {
    // A curve where only a surface fits (or the reverse): say what the
    // free parameter expects.
    const bool surface = set.schema(other).type == VFIX_PARAM_MODEL;
    c.expect_kind(
        *s, e.span, surface ? SymKind::kSurface : SymKind::kCurve,
        cat(set.schema(other).name, " expects ", surface ? "a surface model" : "a curve"));
    return false;
  }
  c.error(e.span,
          cat(desc.name, " has no ", want == VFIX_PARAM_MODEL ? "surface" : "curve",
              " parameter left for '", s->name, "'"),
          all);
  return false;
}

}  // namespace

SpecOrigin origin_of(const SourceSet& sources, Span at) {
  const SourceFile& f = sources[at.file];
  const Position p = f.position(at.begin);
  return SpecOrigin{f.display, p.line, p.column, f.span_length(at.begin, at.end)};
}

std::string kind_word(vfix_kind kind) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return "fixture";
    case VFIX_KIND_BEHAVIOR: return "behaviour";
    case VFIX_KIND_DEVICE: return "device";
  }
  return "unknown";
}

bool bind_plugin_call(Checker& c, const Expr& call, PluginCall& how, PluginSpec& out) {
  out.plugin = call.text;
  out.origin = origin_of(c.sources(), call.name_span);
  const plugin::PluginEntry* entry = find_plugin(c, call, how.kind);
  if (entry == nullptr) {
    // The names it uses are used, whatever the plugin: no second message
    // ("defined but never used") for a typo in the plugin's name.
    c.mark_used(call);
    return false;
  }
  const vfix_plugin_descriptor& desc = *entry->desc;
  plugin::ParamSet set(desc);
  std::vector<const Arg*> bound(set.size(), nullptr);
  bool ok = true;

  std::vector<std::string_view> names;
  for (uint32_t i = 0; i < set.size(); ++i) names.emplace_back(set.schema(i).name);
  const std::string all =
      names.empty() ? std::string("it takes none") : cat("its parameters: ", join_names(names));

  for (const Arg& a : call.args) {
    if (a.name.empty()) continue;
    if (!how.reserved.empty() && a.name == how.reserved) {
      if (how.reserved_arg != nullptr) {
        c.error(a.name_span, cat("'", a.name, "' is given twice"),
                cat("first at ", c.sources().where(how.reserved_arg->name_span, a.name_span.file)));
        ok = false;
        continue;
      }
      how.reserved_arg = &a;
      continue;
    }
    const std::optional<uint32_t> i = set.index_of(a.name);
    if (!i) {
      std::string detail =
          a.name.size() <= 64 ? did_you_mean(plugin::suggest_names(a.name, names)) : std::string();
      c.error(a.name_span, cat(desc.name, " has no parameter '", a.name, "'"),
              detail.empty() ? all : detail);
      ok = false;
      continue;
    }
    if (bound[*i] != nullptr) {
      c.error(a.name_span, cat("'", a.name, "' is given twice"),
              cat("first at ", c.sources().where(bound[*i]->span, a.name_span.file)));
      ok = false;
      continue;
    }
    bound[*i] = &a;
  }

  // A positional argument that failed may have been meant for a model
  // parameter: its default is then not reported missing as well.
  bool positional_failed = false;
  for (const Arg& a : call.args) {
    if (!a.name.empty()) continue;
    if (!bind_positional(c, desc, set, all, a, bound)) positional_failed = true;
  }

  ArgBinder binder(c, desc, set);
  for (uint32_t i = 0; i < set.size(); ++i) {
    if (bound[i] == nullptr) continue;
    ParamValue v;
    if (binder.bind(i, *bound[i], v)) {
      out.params.push_back(std::move(v));
    } else {
      ok = false;
    }
  }

  // A MODEL or CURVE parameter left to its default looks the default's
  // name up among the scene's models when the plugin is created: a default
  // that names no model of this script is a missing argument now, not a
  // refusal at run time. "" binds none.
  ok = ok && !positional_failed;
  for (uint32_t i = 0; i < set.size() && !positional_failed; ++i) {
    const vfix_param_desc& q = set.schema(i);
    if (bound[i] != nullptr || (q.type != VFIX_PARAM_MODEL && q.type != VFIX_PARAM_CURVE)) continue;
    const std::string def = q.default_string != nullptr ? q.default_string : "";
    if (def.empty()) continue;
    const SymKind want = q.type == VFIX_PARAM_MODEL ? SymKind::kSurface : SymKind::kCurve;
    const std::string what = want == SymKind::kSurface ? "a surface model" : "a curve";
    Symbol* s = c.find(def);
    if (s != nullptr && s->kind == want) {
      s->used = true;
      continue;
    }
    const std::string why = s == nullptr ? "names no model of this script"
                                         : cat("is ", kind_noun(s->kind), " here, not ", what);
    c.error(call.name_span, cat("missing argument '", q.name, "' of ", desc.name),
            cat("its default, '", def, "', ", why, "; pass ", what, ": ", q.name, ": NAME"));
    ok = false;
  }
  return ok;
}

}  // namespace vfix::dsl
