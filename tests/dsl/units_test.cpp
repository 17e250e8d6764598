// Values with units, converted to SI through core/units.hpp, and the unit
// checks against plugin schemas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dsl/checker.hpp"
#include "dsl/lexer.hpp"
#include "dsl/parser.hpp"
#include "scene/scene_spec.hpp"
#include "support.hpp"

namespace vfix::dsl {
namespace {

constexpr units::Dimension kStiffness{0, 1, -2, 0};
constexpr units::Dimension kDamping{0, 1, -1, 0};
constexpr units::Dimension kAngle{0, 0, 0, 1};
constexpr units::Dimension kAdmittance{0, -1, 1, 0};

struct Evaluated {
  Value value;
  std::vector<Message> messages;
};

// The value of `expr` as the right-hand side of a let.
Evaluated eval_text(const std::string& expr) {
  SourceSet sources;
  sources.add("t.vfx", "/t.vfx", "let x = " + expr);
  Reporter reporter(sources, 50);
  const std::vector<Token> tokens = lex(sources, 0, &reporter);
  const std::vector<Stmt> stmts = parse(sources, tokens, &reporter);
  Evaluated out;
  if (stmts.size() == 1 && stmts[0].value) {
    Checker c(sources, reporter, test::bundled_plugins());
    out.value = c.eval(*stmts[0].value);
  }
  out.messages = reporter.take();
  return out;
}

Amount quantity(const std::string& expr) {
  const Evaluated e = eval_text(expr);
  EXPECT_TRUE(e.messages.empty()) << expr << ": "
                                  << (e.messages.empty() ? "" : e.messages[0].summary);
  EXPECT_EQ(e.value.kind, Value::Kind::kQuantity) << expr;
  return e.value.q;
}

TEST(Units, StiffnessPerMillimetreToPerMetre) {
  const Amount q = quantity("0.8 N/mm");
  EXPECT_DOUBLE_EQ(q.si, 800);
  EXPECT_EQ(q.dim, kStiffness);
  EXPECT_EQ(q.unit, "N/mm");
  EXPECT_DOUBLE_EQ(q.written, 0.8);
}

TEST(Units, DampingWithStarOrMiddleDot) {
  for (const char* e : {"2 N*s/m", "2 N\u00b7s/m"}) {
    const Amount q = quantity(e);
    EXPECT_DOUBLE_EQ(q.si, 2) << e;
    EXPECT_EQ(q.dim, kDamping) << e;
  }
}

TEST(Units, KilohertzAndDegrees) {
  EXPECT_DOUBLE_EQ(quantity("1 kHz").si, 1000);
  EXPECT_EQ(quantity("1 kHz").dim, kFrequency);
  const Amount d = quantity("90 deg");
  EXPECT_DOUBLE_EQ(d.si, std::numbers::pi / 2);
  EXPECT_EQ(d.dim, kAngle);
  EXPECT_DOUBLE_EQ(quantity("90 \u00b0").si, std::numbers::pi / 2);
}

TEST(Units, MicroInBothSpellings) {
  EXPECT_DOUBLE_EQ(quantity("5 \u00b5m").si, 5e-6);
  EXPECT_DOUBLE_EQ(quantity("5 \u03bcm").si, 5e-6);
  EXPECT_DOUBLE_EQ(quantity("5 um").si, 5e-6);
}

TEST(Units, QuotientsProductsPowers) {
  const Amount a = quantity("0.002 m/(N*s)");
  EXPECT_DOUBLE_EQ(a.si, 0.002);
  EXPECT_EQ(a.dim, kAdmittance);
  EXPECT_DOUBLE_EQ(quantity("1 mm/s").si, 1e-3);
  EXPECT_EQ(quantity("1 mm/s").dim, kVelocity);
  EXPECT_DOUBLE_EQ(quantity("3 mm^2").si, 3e-6);
  EXPECT_EQ(quantity("20 s^-1").dim, kFrequency);
}

TEST(Units, NumbersWithoutUnitsAreDimensionless) {
  const Amount q = quantity(".5");
  EXPECT_FALSE(q.has_unit);
  EXPECT_TRUE(q.dim.dimensionless());
  EXPECT_DOUBLE_EQ(q.si, 0.5);
  EXPECT_DOUBLE_EQ(quantity("-2.5E+2").si, -250);
}

TEST(Units, VectorsTakeOneUnitOrOneEach) {
  const Evaluated v = eval_text("(10, 31, 13.5) mm");
  ASSERT_EQ(v.value.kind, Value::Kind::kVector);
  EXPECT_TRUE(v.value.vector_unit);
  EXPECT_DOUBLE_EQ(v.value.items[0].si, 0.010);
  EXPECT_DOUBLE_EQ(v.value.items[2].si, 0.0135);

  const Evaluated w = eval_text("(1 mm, 2 cm, 3 m)");
  ASSERT_EQ(w.value.kind, Value::Kind::kVector);
  EXPECT_FALSE(w.value.vector_unit);
  EXPECT_DOUBLE_EQ(w.value.items[0].si, 1e-3);
  EXPECT_DOUBLE_EQ(w.value.items[1].si, 2e-2);
  EXPECT_DOUBLE_EQ(w.value.items[2].si, 3);

  const Evaluated n = eval_text("-(1, 2, 3) mm");
  ASSERT_EQ(n.value.kind, Value::Kind::kVector);
  EXPECT_DOUBLE_EQ(n.value.items[1].si, -2e-3);
}

TEST(Units, UnknownSymbolGetsADidYouMean) {
  const Evaluated e = eval_text("800 N/mmm");
  EXPECT_EQ(e.value.kind, Value::Kind::kBad);
  ASSERT_EQ(e.messages.size(), 1u);
  EXPECT_EQ(e.messages[0].summary, "unknown unit 'mmm'");
  EXPECT_EQ(e.messages[0].detail, "did you mean 'mm'?");
  EXPECT_EQ(e.messages[0].column, 15u);  // under "mmm"
}

TEST(Units, AUnitSymbolAloneIsNotAValue) {
  const Evaluated e = eval_text("\u00b5m");
  ASSERT_EQ(e.messages.size(), 1u);
  EXPECT_EQ(e.messages[0].summary, "'\u00b5m' is a unit symbol, not a value");
}

// Through a plugin's schema: what the spec receives is SI.
TEST(Units, SchemaUnitsConvert) {
  // A unit is not arithmetic: "60 mm/s / 60" is refused.
  const CompileResult r = test::compile(
      "device master = sim_master()\n"
      "mode free = autonomous_scan(speed: 60 mm/s / 60)\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.render().find("expected a unit symbol, got the number 60"), std::string::npos)
      << r.render();

  const CompileResult ok = test::compile(
      "include \"common/phantom.vfx\"\n"
      "device master = sim_master(point_a: (10, 31, 13.5) mm, period: 8000 ms)\n"
      "fixture hold = surface_following(surface, stiffness: 0.8 N/mm, damping: 2 N\u00b7s/m,\n"
      "                                 engage_distance: 2000 \u00b5m)\n"
      "mode free = autonomous_scan(surface, speed: 1 mm/s, admittance_gain: 0.002 m/(N*s),\n"
      "                            fixtures: hold)\n");
  ASSERT_TRUE(ok.ok()) << ok.render();
  const SceneSpec& s = *ok.spec;
  auto param = [](const PluginSpec& p, std::string_view name) -> const ParamValue* {
    for (const ParamValue& v : p.params)
      if (v.name == name) return &v;
    return nullptr;
  };
  const ParamValue* a = param(s.master->plugin, "point_a");
  ASSERT_NE(a, nullptr);
  EXPECT_DOUBLE_EQ(a->vec[0], 0.010);
  EXPECT_DOUBLE_EQ(a->vec[2], 0.0135);
  EXPECT_DOUBLE_EQ(param(s.master->plugin, "period")->number, 8);
  const PluginSpec& hold = s.fixtures.at(0).plugin;
  EXPECT_DOUBLE_EQ(param(hold, "stiffness")->number, 800);
  EXPECT_DOUBLE_EQ(param(hold, "damping")->number, 2);
  EXPECT_DOUBLE_EQ(param(hold, "engage_distance")->number, 0.002);
  EXPECT_EQ(param(hold, "surface")->text, "surface");
  EXPECT_EQ(param(hold, "surface")->type, static_cast<uint32_t>(VFIX_PARAM_MODEL));
  EXPECT_DOUBLE_EQ(param(s.modes.at(0).plugin, "speed")->number, 0.001);
  EXPECT_DOUBLE_EQ(param(s.modes.at(0).plugin, "admittance_gain")->number, 0.002);
}

}  // namespace
}  // namespace vfix::dsl
