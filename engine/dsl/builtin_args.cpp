#include "dsl/builtins.hpp"
#include "dsl/text.hpp"
#include "plugin/suggest.hpp"

namespace vfix::dsl {
namespace {

std::string quoted_names(const std::vector<std::string>& names, std::string_view last_joiner) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? last_joiner : std::string_view(", ");
    out += cat("'", names[i], "'");
  }
  return out;
}

std::string builtin_params_text(std::span<const BuiltinParam> params) {
  std::string out;
  for (const BuiltinParam& p : params) {
    if (!out.empty()) out += ", ";
    out += p.positional ? cat("[", p.name, ":] ", p.name) : cat(p.name, ": ...");
  }
  return out;
}

}  // namespace

bool bind_builtin(Checker& c, const Expr& call, std::span<const BuiltinParam> params,
                  std::vector<const Arg*>& out) {
  out.assign(params.size(), nullptr);
  bool ok = true;
  const std::string fn = cat(call.text, "()");
  for (const Arg& a : call.args) {
    if (a.name.empty()) continue;
    std::size_t i = 0;
    while (i < params.size() && params[i].name != a.name) ++i;
    if (i == params.size()) {
      std::vector<std::string_view> names;
      for (const BuiltinParam& p : params) names.push_back(p.name);
      const std::vector<std::string> near =
          a.name.size() <= 64 ? plugin::suggest_names(a.name, names) : std::vector<std::string>{};
      c.error(a.name_span, cat(fn, " has no argument '", a.name, "'"),
              near.empty() ? cat(fn, " takes ", builtin_params_text(params))
                           : cat("did you mean ", quoted_names(near, " or "), "?"));
      ok = false;
      continue;
    }
    if (out[i] != nullptr) {
      c.error(a.name_span, cat("'", a.name, "' is given twice"),
              cat("first at ", c.sources().where(out[i]->span, a.name_span.file)));
      ok = false;
      continue;
    }
    out[i] = &a;
  }
  for (const Arg& a : call.args) {
    if (!a.name.empty()) continue;
    std::size_t i = 0;
    while (i < params.size() && (!params[i].positional || out[i] != nullptr)) ++i;
    if (i == params.size()) {
      c.error(a.span, cat("too many arguments without a name for ", fn),
              cat(fn, " takes ", builtin_params_text(params)));
      ok = false;
      continue;
    }
    out[i] = &a;
  }
  return ok;
}

bool resolve_mode(Checker& c, const NameRef& name, const std::string& where) {
  Symbol* s = c.find(name.name);
  if (s == nullptr) {
    std::string detail = c.suggest_name(name.name, SymKind::kMode);
    if (detail.empty()) {
      std::vector<std::string> modes;
      for (const auto& sym : c.symbols())
        if (sym->kind == SymKind::kMode) modes.push_back(sym->name);
      detail = modes.empty() ? "the script defines no mode"
                             : cat("the modes are ", quoted_names(modes, " and "));
    }
    c.error(name.span, cat("unknown mode '", name.name, "'"), std::move(detail));
    return false;
  }
  s->used = true;
  return c.expect_kind(*s, name.span, SymKind::kMode, cat(where, " needs a mode"));
}

Symbol* resolve_device(Checker& c, const Expr& e, const std::string& where) {
  if (e.kind != Expr::Kind::kName) {
    const Value v = c.eval(e);
    if (v.kind != Value::Kind::kBad)
      c.error(e.span, cat(where, " expects a device (master or slave), got ", describe_value(v)));
    return nullptr;
  }
  Symbol* s = c.find(e.text);
  if (s == nullptr) {
    if (e.text == "master" || e.text == "slave") {
      c.error(e.span, cat("the scene has no ", e.text, " device"),
              cat("define it: device ", e.text, " = <device plugin>(...)"));
    } else {
      c.error(e.span, cat("'", e.text, "' is not a device"), cat(where, " names master or slave"));
    }
    return nullptr;
  }
  s->used = true;
  if (!c.expect_kind(*s, e.span, SymKind::kDevice,
                     cat(where, " expects a device (master or slave)")))
    return nullptr;
  return s->poisoned ? nullptr : s;
}

}  // namespace vfix::dsl
