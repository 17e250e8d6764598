// Unit expressions ("800 N/m", "5 mm", "N*s/m", "kg·m/s^2") for the whole
// engine: the DSL converts script values with them, plugin schemas declare
// their units with them. Main thread only (parsing allocates error strings).
//
// A Unit is a scale to SI and a dimension: value_si = value * scale. The angle
// is a base dimension of its own (not dimensionless, as strict SI would have
// it), so that "5 deg" where a length is expected is caught as a mismatch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vfix::units {

// Exponents of the base dimensions: length, mass, time, angle.
struct Dimension {
  int8_t m = 0;
  int8_t kg = 0;
  int8_t s = 0;
  int8_t rad = 0;

  constexpr bool operator==(const Dimension&) const = default;
  constexpr bool dimensionless() const { return m == 0 && kg == 0 && s == 0 && rad == 0; }
};

struct Unit {
  double scale = 1.0;  // value_si = value * scale
  Dimension dim;
};

struct ParseError {
  std::string message;         // a sentence, without the expression itself
  std::size_t offset = 0;      // byte offset into the expression (for a caret)
  bool unknown_symbol = false; // the text is well formed but names no unit
  std::string symbol;          // the unknown symbol, when unknown_symbol
};

// Symbols: m km cm mm um µm nm, kg g mg, s ms us µs, N kN mN, Hz kHz,
// rad mrad deg °, Pa kPa MPa, J mJ, W. Products with '*' or '·' (U+00B7),
// quotients with '/', left to right ("kg/m/s" is kg/(m*s)), parentheses,
// integer powers "^2", "^-1". "" and "1" are dimensionless. Spaces are allowed
// around operators only. Returns nullopt and a sentence in `error` (if given).
std::optional<Unit> parse(std::string_view expr, std::string* error);
std::optional<Unit> parse(std::string_view expr, ParseError& error);

// Scale exactly 1: a unit a plugin schema may declare ("N/m", not "N/mm").
bool is_coherent_si(const Unit& u);

// The dimension in base units, parseable by parse(): "kg/s^2", "kg*m^2/(s^2*rad)";
// "1" when dimensionless.
std::string canonical(Dimension d);

// The usual SI name for a dimension ("N/m" for kg/s^2), or canonical(d).
std::string si_name(Dimension d);

// What a dimension measures, with an article, for error messages:
// "a length", "a stiffness", "a quantity in kg*m^3" when it has no name.
std::string describe(Dimension d);

// The shortest text that reads back to the same double ("9000", "0.0007").
std::string format_number(double x);

// "9000 N/m"; a dimensionless "" or "1" unit gives just the number.
std::string format_quantity(double value, std::string_view unit);

// The messages a value of the wrong dimension gets, worded once so that a
// script (the DSL's checker) and the command line (`--set`, ParamSet) say
// the same words. `number` is the value as written ("800", "(1, 2, 3)"),
// `want_unit` the coherent SI spelling of `want` ("N/m").
// "800 needs a unit: a stiffness, e.g. 800 N/m"
std::string needs_unit_message(std::string_view number, Dimension want,
                               std::string_view want_unit);
// "expected a stiffness (N/m), got a length (mm)"
std::string wrong_dimension_message(Dimension want, std::string_view want_unit, Dimension got,
                                    std::string_view got_unit);
// "<what> is a plain number, got a length (mm)"
std::string plain_number_message(std::string_view what, Dimension got, std::string_view got_unit);
// "a number must be finite; nan is not a value", for nan, inf and infinity
// as written.
std::string non_finite_message(std::string_view written);

}  // namespace vfix::units
