#include "plugin/params.hpp"

#include "handmade.hpp"  // tests/plugins/broken: a valid hand-built descriptor

#include <vfix/sdk.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vfix::plugin {
namespace {

const vfix_param_desc kParams[] = {
    sdk::real("stiffness", "N/m", 500, 0, 5000, "A spring."),
    sdk::integer("count", 3, 0, 10, "How many."),
    sdk::boolean("enabled", true, "A switch."),
    sdk::text("label", "left", "A name."),
    sdk::vec3("offset", "m", 0, 0, 0.5, -1, 1, "An offset."),
    sdk::real("angle", "rad", 0, -3.2, 3.2, "An angle."),
};
enum : uint32_t { kStiffness, kCount, kEnabled, kLabel, kOffset, kAngle };

class ParamSetTest : public ::testing::Test {
 protected:
  vfix_plugin_descriptor desc_ = handmade::descriptor("wall", kParams, std::size(kParams));
  ParamSet set_{desc_};
  std::string error_;

  // The error of an assignment that must fail, and the value it must not change.
  std::string refused(std::string_view assignment) {
    const double before = set_.value(kStiffness).number;
    error_.clear();
    EXPECT_FALSE(set_.parse_assignment(assignment, &error_)) << assignment;
    EXPECT_EQ(set_.value(kStiffness).number, before) << assignment;
    return error_;
  }
  double accepted(std::string_view assignment, uint32_t index) {
    error_.clear();
    EXPECT_TRUE(set_.parse_assignment(assignment, &error_)) << assignment << ": " << error_;
    return set_.value(index).number;
  }
};

TEST_F(ParamSetTest, StartsAtTheDefaultsInSchemaOrder) {
  ASSERT_EQ(set_.size(), 6u);
  const vfix_param_value* v = set_.data();
  EXPECT_EQ(v[kStiffness].number, 500);
  EXPECT_EQ(v[kCount].number, 3);
  EXPECT_EQ(v[kEnabled].number, 1);
  EXPECT_STREQ(v[kLabel].string, "left");
  EXPECT_EQ(v[kOffset].vec[2], 0.5);
  EXPECT_EQ(v[kStiffness].string, nullptr);
  EXPECT_EQ(set_.index_of("offset"), kOffset);
  EXPECT_EQ(set_.index_of("nope"), std::nullopt);
}

TEST_F(ParamSetTest, RangeMessagesNameEverything) {
  EXPECT_TRUE(set_.set("stiffness", 800, &error_)) << error_;
  EXPECT_EQ(set_.value(kStiffness).number, 800);
  EXPECT_FALSE(set_.set("stiffness", 9000, &error_));
  EXPECT_EQ(error_, "wall.stiffness: 9000 N/m is outside [0, 5000] N/m");
  EXPECT_EQ(set_.value(kStiffness).number, 800);
  EXPECT_FALSE(set_.set("stiffness", -1, &error_));
  EXPECT_EQ(error_, "wall.stiffness: -1 N/m is outside [0, 5000] N/m");
  EXPECT_FALSE(set_.set("stiffness", std::nan(""), &error_));
  EXPECT_EQ(error_, "wall.stiffness: nan is not a finite number");
  EXPECT_TRUE(set_.set("stiffness", 5000, &error_));  // bounds are inclusive
  EXPECT_TRUE(set_.set("stiffness", 0, &error_));
}

TEST_F(ParamSetTest, IntegersAndBools) {
  EXPECT_FALSE(set_.set("count", 2.5, &error_));
  EXPECT_EQ(error_, "wall.count: 2.5 is not an integer");
  EXPECT_FALSE(set_.set_int("count", 12, &error_));
  EXPECT_EQ(error_, "wall.count: 12 is outside [0, 10]");
  EXPECT_TRUE(set_.set_int("count", 7, &error_));
  EXPECT_EQ(set_.value(kCount).number, 7);
  EXPECT_FALSE(set_.set("enabled", 2, &error_));
  EXPECT_EQ(error_, "wall.enabled: expected true or false, got 2");
  EXPECT_TRUE(set_.set_bool("enabled", false, &error_));
  EXPECT_EQ(set_.value(kEnabled).number, 0);
}

TEST_F(ParamSetTest, TypeMismatches) {
  EXPECT_FALSE(set_.set("label", 1, &error_));
  EXPECT_EQ(error_, "wall.label: expected a string, got a number");
  EXPECT_FALSE(set_.set_string("stiffness", "soft", &error_));
  EXPECT_EQ(error_, "wall.stiffness: expected a number in N/m, got 'soft'");
  EXPECT_FALSE(set_.set_bool("count", true, &error_));
  EXPECT_EQ(error_, "wall.count: expected an integer, got true");
  EXPECT_FALSE(set_.set_vec3("stiffness", {1, 2, 3}, &error_));
  EXPECT_EQ(error_, "wall.stiffness: expected a number in N/m, got three numbers");
  EXPECT_FALSE(set_.set("offset", 1, &error_));
  EXPECT_EQ(error_, "wall.offset: expected three numbers 'x, y, z' in m, got a number");
}

TEST_F(ParamSetTest, UnknownNamesGetSuggestions) {
  EXPECT_FALSE(set_.set("stifness", 1, &error_));
  EXPECT_EQ(error_, "wall: no parameter 'stifness' (did you mean 'stiffness'?)");
  EXPECT_FALSE(set_.set("zzz", 1, &error_));
  EXPECT_EQ(error_,
            "wall: no parameter 'zzz' (it has stiffness, count, enabled, label, offset, angle)");
  vfix_plugin_descriptor bare = handmade::descriptor("bare");
  ParamSet none(bare);
  EXPECT_FALSE(none.set("k", 1, &error_));
  EXPECT_EQ(error_, "bare: no parameter 'k' (it has none)");
}

TEST_F(ParamSetTest, Vectors) {
  EXPECT_TRUE(set_.set_vec3("offset", {0.1, -0.2, 0.3}, &error_)) << error_;
  EXPECT_EQ(set_.value(kOffset).vec[1], -0.2);
  EXPECT_FALSE(set_.set_vec3("offset", {0, 3, 0}, &error_));
  EXPECT_EQ(error_, "wall.offset: component y = 3 m is outside [-1, 1] m");
  EXPECT_EQ(set_.value(kOffset).vec[1], -0.2);  // all or nothing
}

TEST_F(ParamSetTest, AssignmentsConvertUnits) {
  EXPECT_EQ(accepted("stiffness=800", kStiffness), 800);
  EXPECT_EQ(accepted("stiffness=0.8N/mm", kStiffness), 800);
  EXPECT_EQ(accepted("wall.stiffness = 0.9 N/mm", kStiffness), 900);
  EXPECT_EQ(accepted("stiffness=1.5 kN/m", kStiffness), 1500);
  EXPECT_EQ(accepted("stiffness=+2e3", kStiffness), 2000);
  EXPECT_DOUBLE_EQ(accepted("angle=90deg", kAngle), std::numbers::pi / 2);
  EXPECT_EQ(accepted("count=4", kCount), 4);
  EXPECT_EQ(accepted("enabled=off", kEnabled), 0);
  EXPECT_EQ(accepted("enabled=true", kEnabled), 1);
  EXPECT_TRUE(set_.parse_assignment("offset=(0, 0, 5) mm", &error_)) << error_;
  EXPECT_DOUBLE_EQ(set_.value(kOffset).vec[2], 0.005);
  EXPECT_TRUE(set_.parse_assignment("offset=[1,0,0.5]", &error_)) << error_;
  EXPECT_EQ(set_.value(kOffset).vec[0], 1);
  EXPECT_TRUE(set_.parse_assignment("offset=-10, 20, 0 cm", &error_)) << error_;
  EXPECT_DOUBLE_EQ(set_.value(kOffset).vec[1], 0.2);
  EXPECT_TRUE(set_.parse_assignment("label=\"right side\"", &error_)) << error_;
  EXPECT_STREQ(set_.data()[kLabel].string, "right side");
  EXPECT_TRUE(set_.parse_assignment("label=plain", &error_)) << error_;
  EXPECT_STREQ(set_.data()[kLabel].string, "plain");
}

TEST_F(ParamSetTest, AssignmentErrors) {
  EXPECT_EQ(refused("stiffness=5mm"), "wall.stiffness: expected a stiffness (N/m), got a length (mm)");
  EXPECT_EQ(refused("stiffness=5 N"), "wall.stiffness: expected a stiffness (N/m), got a force (N)");
  EXPECT_EQ(refused("stiffness=9 N/mm"), "wall.stiffness: 9000 N/m is outside [0, 5000] N/m");
  EXPECT_EQ(refused("stiffness=abc"), "wall.stiffness: expected a number in N/m, got 'abc'");
  EXPECT_EQ(refused("stiffness=5 furlong"), "wall.stiffness: unit 'furlong' is unknown");
  EXPECT_EQ(refused("stiffness=5 N//m"),
            "wall.stiffness: bad unit 'N//m': expected a unit symbol, got '/'");
  EXPECT_EQ(refused("stiffness=inf"), "wall.stiffness: a number must be finite; inf is not a value");
  EXPECT_EQ(refused("stiffness="), "wall.stiffness: no value (expected a number in N/m)");
  EXPECT_EQ(refused("stiffness"), "expected name=value, got 'stiffness'");
  EXPECT_EQ(refused("=5"), "expected a parameter name before '=' in '=5'");
  EXPECT_EQ(refused("dev.stiffness=1"), "'dev.stiffness' names plugin 'dev', not 'wall'");
  EXPECT_EQ(refused("stifness=1"), "wall: no parameter 'stifness' (did you mean 'stiffness'?)");
  EXPECT_EQ(refused("angle=90 mm"), "wall.angle: expected an angle (rad), got a length (mm)");
  EXPECT_EQ(refused("count=4 mm"), "wall.count is a plain number, got a length (mm)");
  EXPECT_EQ(refused("count=2.5"), "wall.count: 2.5 is not an integer");
  EXPECT_EQ(refused("enabled=maybe"), "wall.enabled: expected true or false, got 'maybe'");
  EXPECT_EQ(refused("offset=1,2"), "wall.offset: expected three numbers 'x, y, z' in m, got '1,2'");
  EXPECT_EQ(refused("offset=(1,2,3"),
            "wall.offset: expected three numbers 'x, y, z' in m, got '(1,2,3'");
  EXPECT_EQ(refused("offset=[1,2,3]mm m"), "wall.offset: bad unit 'mm m': write a product with '*', as in 'N*m'");
  EXPECT_EQ(refused("offset=(0, 2, 0)"), "wall.offset: component y = 2 m is outside [-1, 1] m");
  EXPECT_EQ(refused("offset=(0, 0, 1) N"), "wall.offset: expected a length (m), got a force (N)");
}

// What a person types (vfix run --set) is held to the script's rule: a
// parameter with a unit needs one, in the DSL's words (units.hpp).
TEST_F(ParamSetTest, BareNumbersAreRefusedWhereAUnitIsNeeded) {
  auto refused_bare = [&](std::string_view assignment) {
    error_.clear();
    EXPECT_FALSE(set_.parse_assignment(assignment, &error_, BareNumber::kRefuse)) << assignment;
    return error_;
  };
  EXPECT_EQ(refused_bare("stiffness=800"),
            "wall.stiffness: 800 needs a unit: a stiffness, e.g. 800 N/m");
  EXPECT_EQ(refused_bare("stiffness=0"), "wall.stiffness: 0 needs a unit: a stiffness, e.g. 0 N/m");
  EXPECT_EQ(refused_bare("angle=1.5"), "wall.angle: 1.5 needs a unit: an angle, e.g. 1.5 rad");
  EXPECT_EQ(refused_bare("offset=[1,0,0.5]"),
            "wall.offset: (1, 0, 0.5) needs a unit: a length, e.g. (1, 0, 0.5) m");
  EXPECT_EQ(refused_bare("stiffness=nan"), "wall.stiffness: a number must be finite; nan is not a value");
  EXPECT_EQ(refused_bare("offset=(0, inf, 0) mm"),
            "wall.offset: a number must be finite; inf is not a value");
  EXPECT_EQ(set_.value(kStiffness).number, 500);
  EXPECT_EQ(set_.value(kOffset).vec[2], 0.5);
  // With the unit, and where the parameter has none, as before.
  EXPECT_TRUE(set_.parse_assignment("stiffness=800N/m", &error_, BareNumber::kRefuse)) << error_;
  EXPECT_EQ(set_.value(kStiffness).number, 800);
  EXPECT_TRUE(set_.parse_assignment("offset=(1, 0, 5) mm", &error_, BareNumber::kRefuse)) << error_;
  EXPECT_DOUBLE_EQ(set_.value(kOffset).vec[2], 0.005);
  EXPECT_TRUE(set_.parse_assignment("count=4", &error_, BareNumber::kRefuse)) << error_;
  EXPECT_TRUE(set_.parse_assignment("enabled=off", &error_, BareNumber::kRefuse)) << error_;
  EXPECT_TRUE(set_.parse_assignment("label=x", &error_, BareNumber::kRefuse)) << error_;
  // The C++ callers' default: SI.
  EXPECT_TRUE(set_.parse_assignment("stiffness=900", &error_)) << error_;
  EXPECT_EQ(set_.value(kStiffness).number, 900);
}

TEST_F(ParamSetTest, CopiesOwnTheirStrings) {
  ASSERT_TRUE(set_.set_string("label", "a label too long for the small-string buffer", &error_));
  ParamSet copy = set_;
  ASSERT_TRUE(set_.set_string("label", "changed", &error_));
  EXPECT_STREQ(copy.data()[kLabel].string, "a label too long for the small-string buffer");
  EXPECT_NE(copy.data()[kLabel].string, set_.data()[kLabel].string);

  ParamSet moved = std::move(copy);
  EXPECT_STREQ(moved.data()[kLabel].string, "a label too long for the small-string buffer");
  ParamSet assigned(desc_);
  assigned = moved;
  EXPECT_STREQ(assigned.data()[kLabel].string, "a label too long for the small-string buffer");
  EXPECT_NE(assigned.data()[kLabel].string, moved.data()[kLabel].string);

  ParamSet short_label(desc_);
  ASSERT_TRUE(short_label.set_string("label", "sso", &error_));
  ParamSet short_moved = std::move(short_label);
  EXPECT_STREQ(short_moved.data()[kLabel].string, "sso");
}

}  // namespace
}  // namespace vfix::plugin
