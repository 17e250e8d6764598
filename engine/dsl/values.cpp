// Values and units: a literal (with the unit written after it) to a
// quantity in SI, a vector of three, a constant's value at its use, and
// the dimension checks every consumer of a quantity shares so that the
// messages read the same everywhere.
#include <array>
#include <cmath>

#include "dsl/checker.hpp"
#include "dsl/text.hpp"
#include "plugin/suggest.hpp"

namespace vfix::dsl {
namespace {

// The symbols core/units.hpp knows (its header lists them), for
// did-you-mean; kept only if they parse, so a stale entry is never proposed.
const std::vector<std::string_view>& unit_symbols() {
  static const std::vector<std::string_view> symbols = [] {
    constexpr std::array<std::string_view, 31> all{
        "m",      "km", "cm",  "mm",  "um",  "\u00b5m", "\u03bcm", "nm",
        "kg",     "g",  "mg",  "s",   "ms",  "us",      "\u00b5s", "\u03bcs",
        "N",      "kN", "mN",  "Hz",  "kHz", "rad",     "mrad",    "deg",
        "\u00b0", "Pa", "kPa", "MPa", "J",   "mJ",      "W"};
    std::vector<std::string_view> ok;
    for (std::string_view s : all)
      if (units::parse(s, nullptr)) ok.push_back(s);
    return ok;
  }();
  return symbols;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

}  // namespace

std::string Amount::number() const { return shown.empty() ? units::format_number(written) : shown; }

std::string Amount::text() const { return has_unit ? cat(number(), " ", unit) : number(); }

std::string describe_value(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kQuantity:
      return v.q.has_unit ? cat("a quantity (", v.q.text(), ")") : "a number";
    case Value::Kind::kVector: return "a vector";
    case Value::Kind::kString: return "a string";
    case Value::Kind::kBool: return v.flag ? "true" : "false";
    case Value::Kind::kSymbol:
      return v.symbol != nullptr
                 ? cat(kind_noun(v.symbol->kind).substr(2), " '", v.symbol->name, "'")
                 : "a name";
    case Value::Kind::kOther: return "an expression";
    case Value::Kind::kBad: break;
  }
  return "a value";
}

std::optional<units::Unit> Checker::parse_unit(const UnitText& u) {
  units::ParseError e;
  std::optional<units::Unit> unit = units::parse(u.text, e);
  if (unit) return unit;
  Span at = u.span;
  for (const auto& [offset, span] : u.pieces)
    if (offset <= e.offset) at = span;
  if (e.unknown_symbol) {
    std::string detail;
    if (e.symbol.size() <= 64) {
      const std::vector<std::string> near = plugin::suggest_names(e.symbol, unit_symbols());
      if (!near.empty()) detail = cat("did you mean ", quoted_list(near), "?");
    }
    if (detail.empty())
      detail =
          "units: m mm um, kg g, s ms, N mN, Hz kHz, rad deg, Pa kPa, J, W and their "
          "products (*, \u00b7), quotients (/) and powers (^)";
    error(at, cat("unknown unit '", e.symbol, "'"), std::move(detail));
  } else {
    error(at, cat("bad unit '", u.text, "': ", e.message));
  }
  return std::nullopt;
}

Value Checker::eval(const Expr& e) {
  Value v;
  v.span = e.span;
  switch (e.kind) {
    case Expr::Kind::kNumber: {
      Amount& q = v.q;
      q.written = e.number;
      q.si = e.number;
      q.span = e.span;
      if (e.unit.present()) {
        const std::optional<units::Unit> u = parse_unit(e.unit);
        if (!u) return v;  // kBad
        q.has_unit = true;
        q.unit = e.unit.text;
        q.dim = u->dim;
        q.si = e.number * u->scale;
        if (!std::isfinite(q.si)) {
          error(e.span, cat(q.text(), " is out of range in SI units"));
          return v;
        }
      }
      v.kind = Value::Kind::kQuantity;
      return v;
    }
    case Expr::Kind::kVector: return eval_vector(e);
    case Expr::Kind::kNegate: {
      v = eval_vector(*e.items[0]);
      v.span = e.span;
      for (Amount& q : v.items) {
        q.si = -q.si;
        q.written = -q.written;
      }
      return v;
    }
    case Expr::Kind::kString:
      v.kind = Value::Kind::kString;
      v.text = e.text;
      return v;
    case Expr::Kind::kBool:
      v.kind = Value::Kind::kBool;
      v.flag = e.flag;
      return v;
    case Expr::Kind::kName: {
      if (e.flag) {
        error(e.span, cat("'", e.text, "' is a unit symbol, not a value"),
              cat("a unit follows a number: 5 ", e.text));
        return v;
      }
      Symbol* s = resolve(NameRef{e.text, e.span});
      if (s == nullptr || s->poisoned) return v;
      if (s->kind == SymKind::kLet) {
        v = s->value;
        v.span = e.span;
        v.q.span = e.span;
        for (Amount& q : v.items) q.span = e.span;
        return v;
      }
      v.kind = Value::Kind::kSymbol;
      v.text = s->name;
      v.symbol = s;
      return v;
    }
    case Expr::Kind::kCall:
    case Expr::Kind::kSum: v.kind = Value::Kind::kOther; return v;
  }
  return v;
}

Value Checker::eval_vector(const Expr& e) {
  Value v;
  v.span = e.span;
  if (e.kind != Expr::Kind::kVector) return v;  // the parser negates only vectors
  std::optional<units::Unit> common;
  if (e.unit.present()) {
    common = parse_unit(e.unit);
    if (!common) return v;
  }
  if (e.items.size() != 3) {
    error(e.span, cat("a vector has three components, got ", std::to_string(e.items.size())),
          "write (x, y, z) with a unit after it or on each component: (10, 31, 13.5) mm");
    return v;
  }
  bool ok = true;
  for (const ExprPtr& item : e.items) {
    Value c = eval(*item);
    if (c.kind == Value::Kind::kBad) {
      ok = false;
      continue;
    }
    if (c.kind != Value::Kind::kQuantity) {
      error(item->span, cat("a vector's components are numbers, got ", describe_value(c)));
      ok = false;
      continue;
    }
    Amount q = c.q;
    if (common) {
      if (q.has_unit) {
        error(item->span,
              cat("this component has a unit and so has the vector ('", e.unit.text, "')"),
              "give the unit once after the vector, or on each component");
        ok = false;
        continue;
      }
      q.has_unit = true;
      q.unit = e.unit.text;
      q.dim = common->dim;
      q.si = q.written * common->scale;
    }
    v.items.push_back(std::move(q));
  }
  if (!ok) return v;
  v.kind = Value::Kind::kVector;
  v.vector_unit = common.has_value();
  return v;
}

bool Checker::check_dimension(const Amount& q, units::Dimension want, std::string_view want_unit,
                              const std::string& what, const std::string& detail) {
  if (want.dimensionless()) {
    if (!q.has_unit || q.dim.dimensionless()) return true;
    error(q.span, units::plain_number_message(what, q.dim, q.unit),
          detail.empty() ? "write it without a unit" : detail);
    return false;
  }
  const std::string number = q.number();
  if (!q.has_unit) {
    error(q.span, units::needs_unit_message(number, want, want_unit), detail);
    return false;
  }
  if (q.dim != want) {
    error(q.span, units::wrong_dimension_message(want, want_unit, q.dim, q.unit), detail);
    return false;
  }
  return true;
}

std::optional<Amount> Checker::quantity(const Expr& e, units::Dimension want,
                                        std::string_view want_unit, const std::string& what,
                                        const std::string& detail) {
  const Value v = eval(e);
  if (v.kind == Value::Kind::kBad) return std::nullopt;
  if (v.kind != Value::Kind::kQuantity) {
    const std::string expected =
        want.dimensionless() ? "a number" : cat(units::describe(want), " (", want_unit, ")");
    error(e.span, cat(what, " expects ", expected, ", got ", describe_value(v)), detail);
    return std::nullopt;
  }
  if (!check_dimension(v.q, want, want_unit, what, detail)) return std::nullopt;
  return v.q;
}

}  // namespace vfix::dsl
