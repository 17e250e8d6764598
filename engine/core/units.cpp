#include "core/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>

namespace vfix::units {
namespace {

// Appends instead of operator+, which trips g++ 12's -Wrestrict false positive.
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out.append(std::string_view(parts)), ...);
  return out;
}

struct Symbol {
  std::string_view name;
  double scale;
  Dimension dim;
};

constexpr Dimension kLength{1, 0, 0, 0};
constexpr Dimension kMass{0, 1, 0, 0};
constexpr Dimension kTime{0, 0, 1, 0};
constexpr Dimension kAngle{0, 0, 0, 1};
constexpr Dimension kFrequency{0, 0, -1, 0};
constexpr Dimension kForce{1, 1, -2, 0};
constexpr Dimension kPressure{-1, 1, -2, 0};
constexpr Dimension kEnergy{2, 1, -2, 0};
constexpr Dimension kPower{2, 1, -3, 0};

// Whole symbols only: prefixes are not composed, so "kmm" or "mkg" stay
// unknown instead of meaning something surprising.
constexpr std::array kSymbols{
    Symbol{"m", 1.0, kLength},         Symbol{"km", 1e3, kLength},
    Symbol{"cm", 1e-2, kLength},       Symbol{"mm", 1e-3, kLength},
    Symbol{"um", 1e-6, kLength},       Symbol{"\u00b5m", 1e-6, kLength},
    Symbol{"\u03bcm", 1e-6, kLength},  Symbol{"nm", 1e-9, kLength},
    Symbol{"kg", 1.0, kMass},          Symbol{"g", 1e-3, kMass},
    Symbol{"mg", 1e-6, kMass},         Symbol{"s", 1.0, kTime},
    Symbol{"ms", 1e-3, kTime},         Symbol{"us", 1e-6, kTime},
    Symbol{"\u00b5s", 1e-6, kTime},    Symbol{"\u03bcs", 1e-6, kTime},
    Symbol{"N", 1.0, kForce},          Symbol{"kN", 1e3, kForce},
    Symbol{"mN", 1e-3, kForce},        Symbol{"Hz", 1.0, kFrequency},
    Symbol{"kHz", 1e3, kFrequency},    Symbol{"rad", 1.0, kAngle},
    Symbol{"mrad", 1e-3, kAngle},      Symbol{"deg", std::numbers::pi / 180.0, kAngle},
    Symbol{"\u00b0", std::numbers::pi / 180.0, kAngle},
    Symbol{"Pa", 1.0, kPressure},      Symbol{"kPa", 1e3, kPressure},
    Symbol{"MPa", 1e6, kPressure},     Symbol{"J", 1.0, kEnergy},
    Symbol{"mJ", 1e-3, kEnergy},       Symbol{"W", 1.0, kPower},
};

struct Named {
  Dimension dim;
  std::string_view what;
  std::string_view si;
};

constexpr std::array kNamed{
    Named{{0, 0, 0, 0}, "a dimensionless number", "1"},
    Named{kLength, "a length", "m"},
    Named{kMass, "a mass", "kg"},
    Named{kTime, "a time", "s"},
    Named{kAngle, "an angle", "rad"},
    Named{kFrequency, "a frequency", "Hz"},
    Named{{1, 0, -1, 0}, "a velocity", "m/s"},
    Named{{1, 0, -2, 0}, "an acceleration", "m/s^2"},
    Named{{0, 0, -1, 1}, "an angular velocity", "rad/s"},
    Named{kForce, "a force", "N"},
    Named{{0, 1, -2, 0}, "a stiffness", "N/m"},
    Named{{0, 1, -1, 0}, "a damping", "N*s/m"},
    Named{{0, -1, 2, 0}, "a compliance", "m/N"},
    Named{{0, -1, 1, 0}, "an admittance", "m/(N*s)"},
    Named{kPressure, "a pressure", "Pa"},
    Named{kEnergy, "a torque or energy", "N*m"},
    Named{{2, 1, -2, -1}, "a rotational stiffness", "N*m/rad"},
    Named{{2, 1, -1, -1}, "a rotational damping", "N*m*s/rad"},
    Named{kPower, "a power", "W"},
    Named{{2, 0, 0, 0}, "an area", "m^2"},
    Named{{3, 0, 0, 0}, "a volume", "m^3"},
};

const Named* named(Dimension d) {
  for (const Named& n : kNamed)
    if (n.dim == d) return &n;
  return nullptr;
}

constexpr int kMaxExponent = 100;

bool combine(Dimension& into, Dimension d, int sign) {
  const int m = into.m + sign * d.m;
  const int kg = into.kg + sign * d.kg;
  const int s = into.s + sign * d.s;
  const int rad = into.rad + sign * d.rad;
  for (int e : {m, kg, s, rad})
    if (e > kMaxExponent || e < -kMaxExponent) return false;
  into = Dimension{static_cast<int8_t>(m), static_cast<int8_t>(kg), static_cast<int8_t>(s),
                   static_cast<int8_t>(rad)};
  return true;
}

// Recursive descent over:  expr := term (('*' | '·' | '/') term)*
//                           term := factor ('^' ['-'|'+'] digits)?
//                         factor := symbol | '1' | '(' expr ')'
class Parser {
 public:
  Parser(std::string_view text, ParseError& error) : text_(text), error_(error) {}

  std::optional<Unit> parse_all() {
    skip_spaces();
    if (at_end()) return Unit{};
    std::optional<Unit> u = expr();
    if (!u) return std::nullopt;
    const bool spaced = skip_spaces();
    if (!at_end()) {
      if (peek() == ')') return fail("unmatched ')'");
      return fail_after_term(spaced);
    }
    return u;
  }

 private:
  std::optional<Unit> expr() {
    std::optional<Unit> acc = term();
    if (!acc) return std::nullopt;
    for (;;) {
      const std::size_t before_spaces = pos_;
      skip_spaces();
      int sign = 0;
      const std::size_t op_at = pos_;
      std::string_view op;
      if (eat("*")) {
        sign = 1;
        op = "*";
      } else if (eat("\u00b7")) {
        sign = 1;
        op = "\u00b7";
      } else if (eat("/")) {
        sign = -1;
        op = "/";
      } else {
        pos_ = before_spaces;  // the caller decides what may follow
        return acc;
      }
      skip_spaces();
      if (at_end()) {
        pos_ = op_at;
        return fail(cat("expected a unit after '", op, "'"));
      }
      std::optional<Unit> rhs = term();
      if (!rhs) return std::nullopt;
      if (!combine(acc->dim, rhs->dim, sign)) return fail("exponent out of range");
      acc->scale = sign > 0 ? acc->scale * rhs->scale : acc->scale / rhs->scale;
    }
  }

  std::optional<Unit> term() {
    std::optional<Unit> base = factor();
    if (!base) return std::nullopt;
    if (!eat("^")) return base;
    int sign = 1;
    if (eat("-")) {
      sign = -1;
    } else {
      eat("+");
    }
    const std::size_t start = pos_;
    int n = 0;
    while (!at_end() && peek() >= '0' && peek() <= '9') {
      n = n * 10 + (peek() - '0');
      if (n > kMaxExponent) return fail("exponent out of range");
      ++pos_;
    }
    if (pos_ == start) return fail("expected an integer exponent after '^'");
    Unit powered{1.0, {}};
    for (int i = 0; i < n; ++i) {
      if (!combine(powered.dim, base->dim, sign)) return fail("exponent out of range");
      powered.scale = sign > 0 ? powered.scale * base->scale : powered.scale / base->scale;
    }
    return powered;
  }

  std::optional<Unit> factor() {
    if (at_end()) return fail("expected a unit");
    if (eat("(")) {
      // Bounded, so that hostile input (a fuzzer's, a script's) cannot
      // exhaust the stack.
      if (++depth_ > kMaxDepth) return fail("parentheses nested too deeply");
      skip_spaces();
      std::optional<Unit> inner = expr();
      --depth_;
      if (!inner) return std::nullopt;
      const bool spaced = skip_spaces();
      if (!eat(")")) return at_end() ? fail("expected ')'") : fail_after_term(spaced);
      return inner;
    }
    if (peek() == '1') {
      ++pos_;
      if (!at_end() && peek() >= '0' && peek() <= '9') {
        --pos_;
        return fail("a number is not a unit (only '1' is allowed)");
      }
      return Unit{};
    }
    const std::size_t start = pos_;
    while (!at_end() && is_symbol_byte()) ++pos_;
    if (pos_ == start) {
      if (peek() >= '0' && peek() <= '9') return fail("a number is not a unit (only '1' is allowed)");
      return fail(cat("expected a unit symbol, got '", text_.substr(pos_, 1), "'"));
    }
    const std::string_view name = text_.substr(start, pos_ - start);
    for (const Symbol& s : kSymbols)
      if (s.name == name) return Unit{s.scale, s.dim};
    pos_ = start;
    error_.unknown_symbol = true;
    error_.symbol = std::string(name);
    return fail(cat("'", name, "' is not a unit symbol"));
  }

  // Letters and any non-ASCII byte (µ, °), except the middle dot operator.
  bool is_symbol_byte() const {
    const auto c = static_cast<unsigned char>(peek());
    if (c == 0xC2 && pos_ + 1 < text_.size() && static_cast<unsigned char>(text_[pos_ + 1]) == 0xB7)
      return false;
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c >= 0x80;
  }

  std::optional<Unit> fail_after_term(bool spaced) {
    const char c = peek();
    if (spaced) return fail("write a product with '*', as in 'N*m'");
    if (c >= '0' && c <= '9') return fail("write a power with '^', as in 'm^2'");
    return fail(cat("expected '*', '/', '^' or the end, got '", text_.substr(pos_, 1), "'"));
  }

  std::optional<Unit> fail(std::string message) {
    error_.message = std::move(message);
    error_.offset = pos_;
    return std::nullopt;
  }

  // Returns whether any space was skipped, so that "N m" can be told apart
  // from "Nm" in the message.
  bool skip_spaces() {
    const std::size_t from = pos_;
    while (!at_end() && (peek() == ' ' || peek() == '\t')) ++pos_;
    return pos_ != from;
  }

  bool eat(std::string_view s) {
    if (!text_.substr(pos_).starts_with(s)) return false;
    pos_ += s.size();
    return true;
  }
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }

  static constexpr int kMaxDepth = 16;

  std::string_view text_;
  ParseError& error_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

void append_factor(std::string& out, std::string_view symbol, int exponent) {
  if (!out.empty()) out += '*';
  out += symbol;
  if (exponent != 1) {
    out += '^';
    out += std::to_string(exponent);
  }
}

}  // namespace

std::optional<Unit> parse(std::string_view expr, ParseError& error) {
  error = ParseError{};
  return Parser(expr, error).parse_all();
}

std::optional<Unit> parse(std::string_view expr, std::string* error) {
  ParseError e;
  std::optional<Unit> u = parse(expr, e);
  if (!u && error != nullptr) *error = e.message;
  return u;
}

bool is_coherent_si(const Unit& u) { return u.scale == 1.0; }

std::string canonical(Dimension d) {
  const std::array<std::pair<std::string_view, int>, 4> parts{
      {{"kg", d.kg}, {"m", d.m}, {"s", d.s}, {"rad", d.rad}}};
  std::string num;
  std::string den;
  int den_factors = 0;
  for (const auto& [symbol, e] : parts) {
    if (e > 0) append_factor(num, symbol, e);
    if (e < 0) {
      append_factor(den, symbol, -e);
      ++den_factors;
    }
  }
  if (num.empty()) num.push_back('1');
  if (den.empty()) return num;
  return den_factors > 1 ? cat(num, "/(", den, ")") : cat(num, "/", den);
}

std::string si_name(Dimension d) {
  const Named* n = named(d);
  return n != nullptr ? std::string(n->si) : canonical(d);
}

std::string describe(Dimension d) {
  const Named* n = named(d);
  return n != nullptr ? std::string(n->what) : cat("a quantity in ", canonical(d));
}

std::string format_number(double x) {
  if (x == 0.0) return "0";  // also folds -0
  // Plain decimals where people write them so ("0.0007", not "7e-04").
  const double a = std::fabs(x);
  const auto format = (a >= 1e-5 && a < 1e15) ? std::chars_format::fixed : std::chars_format::general;
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, format);
  return std::string(buf, r.ptr);
}

std::string format_quantity(double value, std::string_view unit) {
  std::string s = format_number(value);
  if (!unit.empty() && unit != "1") {
    s += ' ';
    s += unit;
  }
  return s;
}

std::string needs_unit_message(std::string_view number, Dimension want,
                               std::string_view want_unit) {
  std::string s(number);
  s += " needs a unit: ";
  s += describe(want);
  s += ", e.g. ";
  s += number;
  s += ' ';
  s += want_unit;
  return s;
}

std::string wrong_dimension_message(Dimension want, std::string_view want_unit, Dimension got,
                                    std::string_view got_unit) {
  std::string s = "expected " + describe(want) + " (";
  s += want_unit;
  s += "), got " + describe(got) + " (";
  s += got_unit;
  s += ')';
  return s;
}

std::string plain_number_message(std::string_view what, Dimension got, std::string_view got_unit) {
  std::string s(what);
  s += " is a plain number, got " + describe(got) + " (";
  s += got_unit;
  s += ')';
  return s;
}

std::string non_finite_message(std::string_view written) {
  std::string s = "a number must be finite; ";
  s += written;
  s += " is not a value";
  return s;
}

}  // namespace vfix::units
