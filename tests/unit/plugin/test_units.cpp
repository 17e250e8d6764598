#include "core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vfix::units {
namespace {

constexpr Dimension kLength{1, 0, 0, 0};
constexpr Dimension kStiffness{0, 1, -2, 0};
constexpr Dimension kForce{1, 1, -2, 0};

Unit ok(std::string_view expr) {
  std::string error;
  std::optional<Unit> u = parse(expr, &error);
  EXPECT_TRUE(u.has_value()) << "'" << expr << "': " << error;
  return u.value_or(Unit{std::nan(""), {}});
}

std::string bad(std::string_view expr) {
  std::string error;
  EXPECT_FALSE(parse(expr, &error).has_value()) << "'" << expr << "' parsed";
  return error;
}

TEST(Units, BaseSymbols) {
  EXPECT_EQ(ok("m").dim, kLength);
  EXPECT_EQ(ok("kg").dim, (Dimension{0, 1, 0, 0}));
  EXPECT_EQ(ok("s").dim, (Dimension{0, 0, 1, 0}));
  EXPECT_EQ(ok("rad").dim, (Dimension{0, 0, 0, 1}));
  EXPECT_EQ(ok("N").dim, kForce);
  EXPECT_EQ(ok("Hz").dim, (Dimension{0, 0, -1, 0}));
  EXPECT_EQ(ok("Pa").dim, (Dimension{-1, 1, -2, 0}));
  EXPECT_EQ(ok("J").dim, (Dimension{2, 1, -2, 0}));
  for (const char* coherent : {"m", "kg", "s", "rad", "N", "Hz", "Pa", "J"})
    EXPECT_EQ(ok(coherent).scale, 1.0) << coherent;
}

TEST(Units, PrefixedScales) {
  EXPECT_DOUBLE_EQ(ok("mm").scale, 1e-3);
  EXPECT_DOUBLE_EQ(ok("cm").scale, 1e-2);
  EXPECT_DOUBLE_EQ(ok("um").scale, 1e-6);
  EXPECT_DOUBLE_EQ(ok("\u00b5m").scale, 1e-6);
  EXPECT_DOUBLE_EQ(ok("g").scale, 1e-3);
  EXPECT_EQ(ok("g").dim, (Dimension{0, 1, 0, 0}));
  EXPECT_DOUBLE_EQ(ok("ms").scale, 1e-3);
  EXPECT_DOUBLE_EQ(ok("us").scale, 1e-6);
  EXPECT_DOUBLE_EQ(ok("mN").scale, 1e-3);
  EXPECT_DOUBLE_EQ(ok("kHz").scale, 1e3);
  EXPECT_DOUBLE_EQ(ok("kPa").scale, 1e3);
  EXPECT_DOUBLE_EQ(ok("deg").scale, std::numbers::pi / 180.0);
  EXPECT_EQ(ok("\u00b0").scale, ok("deg").scale);
  EXPECT_DOUBLE_EQ(ok("\u00b5s").scale, 1e-6);
  EXPECT_DOUBLE_EQ(ok("\u03bcm").scale, 1e-6);
  EXPECT_DOUBLE_EQ(ok("MPa").scale, 1e6);
  EXPECT_DOUBLE_EQ(ok("km").scale, 1e3);
  EXPECT_EQ(ok("W").dim, (Dimension{2, 1, -3, 0}));
  EXPECT_EQ(ok("deg").dim, (Dimension{0, 0, 0, 1}));
}

TEST(Units, ProductsQuotientsAndPowers) {
  EXPECT_EQ(ok("N/m").dim, kStiffness);
  EXPECT_EQ(ok("N/m").scale, 1.0);
  EXPECT_DOUBLE_EQ(ok("N/mm").scale, 1e3);
  EXPECT_EQ(ok("N*s/m").dim, (Dimension{0, 1, -1, 0}));
  EXPECT_EQ(ok("N\u00b7s/m").dim, (Dimension{0, 1, -1, 0}));
  EXPECT_EQ(ok("kg*m/s^2").dim, kForce);
  EXPECT_EQ(ok("kg\u00b7m\u00b7s^-2").dim, kForce);
  EXPECT_EQ(ok("m^2").dim, (Dimension{2, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(ok("mm^2").scale, 1e-6);
  EXPECT_DOUBLE_EQ(ok("mm^-1").scale, 1e3);
  EXPECT_EQ(ok("s^-1").dim, ok("Hz").dim);
  EXPECT_EQ(ok("s^+1").dim, ok("s").dim);
  EXPECT_EQ(ok("rad/s").dim, (Dimension{0, 0, -1, 1}));
  EXPECT_EQ(ok("mm/s").dim, (Dimension{1, 0, -1, 0}));
  EXPECT_DOUBLE_EQ(ok("mm/s").scale, 1e-3);
}

TEST(Units, QuotientsAssociateLeftAndParenthesesGroup) {
  EXPECT_EQ(ok("kg/m/s").dim, (Dimension{-1, 1, -1, 0}));
  EXPECT_EQ(ok("kg/(m*s)").dim, (Dimension{-1, 1, -1, 0}));
  EXPECT_EQ(ok("kg/(m*s)^2").dim, (Dimension{-2, 1, -2, 0}));
  EXPECT_DOUBLE_EQ(ok("(mm/ms)^2").scale, 1.0);
  EXPECT_EQ(ok("1/s").dim, ok("Hz").dim);
}

TEST(Units, DimensionlessAndSpaces) {
  EXPECT_TRUE(ok("").dim.dimensionless());
  EXPECT_EQ(ok("").scale, 1.0);
  EXPECT_TRUE(ok("1").dim.dimensionless());
  EXPECT_TRUE(ok("  ").dim.dimensionless());
  EXPECT_EQ(ok(" N / m ").dim, kStiffness);
  EXPECT_EQ(ok("N * s / m").dim, (Dimension{0, 1, -1, 0}));
  EXPECT_TRUE(ok("m/m").dim.dimensionless());
}

TEST(Units, AngleIsNotDimensionless) {
  EXPECT_FALSE(ok("rad").dim.dimensionless());
  EXPECT_NE(ok("deg").dim, ok("m").dim);
}

TEST(Units, UnknownSymbolsAreFlagged) {
  ParseError e;
  EXPECT_FALSE(parse("furlong", e).has_value());
  EXPECT_TRUE(e.unknown_symbol);
  EXPECT_EQ(e.symbol, "furlong");
  EXPECT_EQ(e.message, "'furlong' is not a unit symbol");
  EXPECT_EQ(e.offset, 0u);

  EXPECT_FALSE(parse("N/furlong", e).has_value());
  EXPECT_TRUE(e.unknown_symbol);
  EXPECT_EQ(e.offset, 2u);

  // Prefixes are not composed.
  EXPECT_EQ(bad("kmm"), "'kmm' is not a unit symbol");
  EXPECT_EQ(bad("M"), "'M' is not a unit symbol");
  EXPECT_EQ(bad("KG"), "'KG' is not a unit symbol");
}

TEST(Units, SyntaxErrorsSaySomethingUseful) {
  EXPECT_EQ(bad("N/"), "expected a unit after '/'");
  EXPECT_EQ(bad("N*"), "expected a unit after '*'");
  EXPECT_EQ(bad("N\u00b7"), "expected a unit after '\u00b7'");
  EXPECT_EQ(bad("N//m"), "expected a unit symbol, got '/'");
  EXPECT_EQ(bad("*m"), "expected a unit symbol, got '*'");
  EXPECT_EQ(bad("m^"), "expected an integer exponent after '^'");
  EXPECT_EQ(bad("m^x"), "expected an integer exponent after '^'");
  EXPECT_EQ(bad("m2"), "write a power with '^', as in 'm^2'");
  EXPECT_EQ(bad("N m"), "write a product with '*', as in 'N*m'");
  EXPECT_EQ(bad("(N/m"), "expected ')'");
  EXPECT_EQ(bad("N/m)"), "unmatched ')'");
  EXPECT_EQ(bad("1000*m"), "a number is not a unit (only '1' is allowed)");
  EXPECT_EQ(bad("2"), "a number is not a unit (only '1' is allowed)");
  EXPECT_EQ(bad("m^1000"), "exponent out of range");
  EXPECT_EQ(bad("m-1"), "expected '*', '/', '^' or the end, got '-'");
  EXPECT_EQ(bad("Nm"), "'Nm' is not a unit symbol");
  EXPECT_EQ(bad("1m"), "expected '*', '/', '^' or the end, got 'm'");
  EXPECT_EQ(bad(std::string(10000, '(')), "parentheses nested too deeply");
  EXPECT_EQ(ok("((((m))))").dim, kLength);
}

TEST(Units, ErrorOffsetPointsAtTheProblem) {
  ParseError e;
  EXPECT_FALSE(parse("N/m s", e).has_value());
  EXPECT_EQ(e.offset, 4u);
  EXPECT_FALSE(parse("N/", e).has_value());
  EXPECT_EQ(e.offset, 1u);
  EXPECT_FALSE(e.unknown_symbol);
}

TEST(Units, CoherentSi) {
  EXPECT_TRUE(is_coherent_si(ok("N/m")));
  EXPECT_TRUE(is_coherent_si(ok("N*s/m")));
  EXPECT_TRUE(is_coherent_si(ok("")));
  EXPECT_TRUE(is_coherent_si(ok("rad/s")));
  EXPECT_FALSE(is_coherent_si(ok("N/mm")));
  EXPECT_FALSE(is_coherent_si(ok("mm")));
  EXPECT_FALSE(is_coherent_si(ok("deg")));
  EXPECT_FALSE(is_coherent_si(ok("g")));
}

TEST(Units, Canonical) {
  EXPECT_EQ(canonical(Dimension{}), "1");
  EXPECT_EQ(canonical(kLength), "m");
  EXPECT_EQ(canonical(kStiffness), "kg/s^2");
  EXPECT_EQ(canonical(kForce), "kg*m/s^2");
  EXPECT_EQ(canonical(ok("Pa").dim), "kg/(m*s^2)");
  EXPECT_EQ(canonical(ok("Hz").dim), "1/s");
  EXPECT_EQ(canonical(ok("N*m/rad").dim), "kg*m^2/(s^2*rad)");
  // canonical() reads back through parse().
  for (const char* e : {"N/m", "Pa", "N*m/rad", "Hz", "kg*m^3", "1", "rad/s^2", "s/kg"}) {
    const Dimension d = ok(e).dim;
    EXPECT_EQ(ok(canonical(d)).dim, d) << e;
  }
}

TEST(Units, NamesForMessages) {
  EXPECT_EQ(describe(kLength), "a length");
  EXPECT_EQ(describe(kStiffness), "a stiffness");
  EXPECT_EQ(describe(kForce), "a force");
  EXPECT_EQ(describe(ok("deg").dim), "an angle");
  EXPECT_EQ(describe(ok("kg*m^3").dim), "a quantity in kg*m^3");
  EXPECT_EQ(si_name(ok("N/mm").dim), "N/m");
  EXPECT_EQ(si_name(ok("kg*m^3").dim), "kg*m^3");
}

TEST(Units, FormatNumber) {
  EXPECT_EQ(format_number(9000), "9000");
  EXPECT_EQ(format_number(0.0007), "0.0007");
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(-2.5), "-2.5");
  EXPECT_EQ(format_number(1e-9), "1e-09");
  EXPECT_EQ(format_number(1e20), "1e+20");
  EXPECT_EQ(format_number(123456.75), "123456.75");
  EXPECT_EQ(format_quantity(800, "N/m"), "800 N/m");
  EXPECT_EQ(format_quantity(3, ""), "3");
  EXPECT_EQ(format_quantity(3, "1"), "3");
}

}  // namespace
}  // namespace vfix::units
