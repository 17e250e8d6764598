// The streamer's JSON: real-shaped payloads parse; every refusal has its
// reason and field; servo_ci fits 1023 bytes for the worst numbers and
// reads back.
#include "devio/streamer_json.hpp"
#include "devio/streamer_json_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace vfix::devio {
namespace {

// measured_cp as cisst writes it: the golden file (golden_wire_test.cpp
// checks every one of them).
std::string real_cp() {
  std::ifstream in(std::filesystem::path(VFIX_DVRK_WIRE_DIR) / "cp.dgram", std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StreamerJson, ParsesTheOldAllInOneDatagramSkippingOtherCommands) {
  // Older streamers put every read-command in one object; measured_js has
  // a null and a denormal, neither of which vfix reads. (A tolerance:
  // sawSocketStreamer 1.2.0 sends one datagram per command.)
  const std::string d =
      std::string(R"({"gripper/measured_js":{"Effort":null,"Position":[4.6701996844274162e-310]},)") +
      real_cp().substr(1);
  StreamerMessage m;
  ParseError e;
  ASSERT_TRUE(parse_streamer_datagram(d, m, e)) << e.field << ": " << e.what;
  EXPECT_TRUE(m.has_cp);
  EXPECT_EQ(m.unknown_keys, 1u);
}

// Tolerances beyond what cisst fe84bf0 writes (unverified against a real
// console): the Eigen 6-vector Velocity, State by number, typed button
// payloads. A stock streamer's own shapes are the golden files.
TEST(StreamerJson, ParsesTwistBothShapesStateAndButtons) {
  StreamerMessage m;
  ParseError e;
  ASSERT_TRUE(parse_streamer_datagram(
      R"({"measured_cv":{"AutomaticTimestamp":false,"MovingFrame":"MTMR","ReferenceFrame":"MTMR_base",)"
      R"("Timestamp":1.5,"Valid":true,"VelocityAngular":[0.1,0.2,0.3],"VelocityLinear":[0.01,-0.02,0.03]}})",
      m, e)) << e.field;
  EXPECT_DOUBLE_EQ(m.cv.v[1], -0.02);
  EXPECT_DOUBLE_EQ(m.cv.w[2], 0.3);
  ASSERT_TRUE(parse_streamer_datagram(R"({"measured_cv":{"Velocity":[1,2,3,4,5,6],"Valid":true}})", m, e));
  EXPECT_DOUBLE_EQ(m.cv.v[2], 3);
  EXPECT_DOUBLE_EQ(m.cv.w[0], 4);
  ASSERT_TRUE(parse_streamer_datagram(
      R"({"operating_state":{"AutomaticTimestamp":true,"IsBusy":false,"IsHomed":true,"State":"ENABLED","Timestamp":0,"Valid":true}})",
      m, e));
  EXPECT_EQ(m.operating_state.state, OperatingState::kEnabled);
  EXPECT_TRUE(m.operating_state.is_homed);
  ASSERT_TRUE(parse_streamer_datagram(R"({"operating_state":{"State":4,"IsHomed":false}})", m, e));
  EXPECT_EQ(m.operating_state.state, OperatingState::kFault);
  ASSERT_TRUE(parse_streamer_datagram(R"({"Clutch":{"Timestamp":3,"Type":"PRESSED","Valid":true}})", m, e));
  ASSERT_EQ(m.button_count, 1u);
  EXPECT_EQ(m.buttons[0].bit, static_cast<uint32_t>(VFIX_BUTTON_CLUTCH));
  EXPECT_EQ(m.buttons[0].event, ButtonEvent::kPressed);
  // Without a Type (what a stock console would give under such a key):
  // no press, no release.
  ASSERT_TRUE(parse_streamer_datagram(R"({"coag":null})", m, e));
  EXPECT_EQ(m.buttons[0].bit, static_cast<uint32_t>(VFIX_BUTTON_COAG));
  EXPECT_EQ(m.buttons[0].event, ButtonEvent::kNoType);
  ASSERT_TRUE(parse_streamer_datagram(R"({"Headlights":{"Type":"RELEASED"}})", m, e));
  EXPECT_EQ(m.button_count, 0u);
  EXPECT_EQ(m.unknown_keys, 1u);
}

struct Bad {
  const char* json;
  Reject reason;
  const char* field;  // prefix of the reported field
};

class StreamerJsonRefuses : public ::testing::TestWithParam<Bad> {};

TEST_P(StreamerJsonRefuses, WithReasonAndField) {
  const Bad& b = GetParam();
  StreamerMessage m;
  ParseError e;
  EXPECT_FALSE(parse_streamer_datagram(b.json, m, e)) << b.json;
  EXPECT_EQ(e.reason, b.reason) << b.json << " -> " << e.field << ": " << e.what;
  EXPECT_EQ(std::string(e.field).rfind(b.field, 0), 0u) << b.json << " -> '" << e.field << "'";
  EXPECT_STRNE(e.what, "");
}

constexpr const char* kRot = R"("Rotation":[[1,0,0],[0,1,0],[0,0,1]])";

INSTANTIATE_TEST_SUITE_P(
    Cases, StreamerJsonRefuses,
    ::testing::Values(
        Bad{"", Reject::kMalformed, ""},
        Bad{"   ", Reject::kMalformed, ""},
        Bad{"[1,2,3]", Reject::kMalformed, "(datagram)"},
        Bad{"{\"measured_cp\":", Reject::kMalformed, "measured_cp"},
        Bad{"{\"measured_cp\":{}} trailing", Reject::kMalformed, "measured_cp"},
        Bad{"{\"a\":1,}", Reject::kMalformed, "a"},
        Bad{"{\"a\" 1}", Reject::kMalformed, "a"},
        Bad{"{\"a\":[1,2,]}", Reject::kMalformed, "a"},
        Bad{"{\"a\":\"bad\\q\"}", Reject::kMalformed, "a"},
        Bad{"{\"a\":\"ctl\x01\"}", Reject::kMalformed, "a"},
        Bad{"{\"a\":01}", Reject::kMalformed, "a"},
        Bad{"{\"a\":1.}", Reject::kMalformed, "a"},
        Bad{"{\"a\":NaN}", Reject::kMalformed, "a"},
        Bad{"{\"a\":Infinity}", Reject::kMalformed, "a"},
        Bad{"{\"a\":[[[[[[[1]]]]]]]}", Reject::kMalformed, "a"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[1,0,0],[0,1,0]],\"Translation\":[0,0,0]}}}",
            Reject::kMalformed, "measured_cp.Position.Rotation"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[1,0,0],[0,1,0],[0,0,1]]}}}",
            Reject::kMalformed, "measured_cp.Position"},
        Bad{"{\"measured_cp\":{\"Valid\":true}}", Reject::kMalformed, "measured_cp"},
        Bad{"{\"measured_cp\":{\"Valid\":1,\"Position\":{}}}", Reject::kMalformed, "Valid"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[1,0,0],[0,1,0],[0,0,1]],\"Translation\":[0,\"0\",0]}}}",
            Reject::kMalformed, "measured_cp.Position.Translation"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[1,0,0],[0,1,0],[0,0,1]],\"Translation\":[0,null,0]}}}",
            Reject::kValue, "measured_cp.Position.Translation"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[1,0,0],[0,1,0],[0,0,1]],\"Translation\":[1e+9999,0,0]}}}",
            Reject::kValue, "measured_cp.Position.Translation"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[1,0,0],[0,1,0],[0,0,1]],\"Translation\":[50,0,0]}}}",
            Reject::kValue, "measured_cp.Position.Translation"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[2,0,0],[0,1,0],[0,0,1]],\"Translation\":[0,0,0]}}}",
            Reject::kValue, "measured_cp.Position.Rotation"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[-1,0,0],[0,1,0],[0,0,1]],\"Translation\":[0,0,0]}}}",
            Reject::kValue, "measured_cp.Position.Rotation"},
        Bad{"{\"measured_cp\":{\"Position\":{\"Rotation\":[[1,0,0],[0,1,0],[0,0,1]],\"Translation\":[0,0,0]}},"
            "\"measured_cp\":{}}",
            Reject::kMalformed, "measured_cp"},
        Bad{"{\"measured_cv\":{\"VelocityLinear\":[0,0,0]}}", Reject::kMalformed, "measured_cv"},
        Bad{"{\"measured_cv\":{\"VelocityLinear\":[99,0,0],\"VelocityAngular\":[0,0,0]}}", Reject::kValue,
            "measured_cv.VelocityLinear"},
        Bad{"{\"measured_cv\":{\"Velocity\":[1,2,3]}}", Reject::kMalformed, "measured_cv.Velocity"},
        Bad{"{\"operating_state\":{\"State\":\"ON\",\"IsHomed\":true}}", Reject::kValue, "operating_state.State"},
        Bad{"{\"operating_state\":{\"State\":7,\"IsHomed\":true}}", Reject::kValue, "operating_state.State"},
        Bad{"{\"operating_state\":{\"State\":\"ENABLED\"}}", Reject::kMalformed, "operating_state"},
        Bad{"{\"operating_state\":{\"State\":\"ENABLED\",\"IsHomed\":\"yes\"}}", Reject::kMalformed,
            "operating_state.IsHomed"},
        Bad{"{\"Clutch\":{\"Type\":\"SQUEEZED\"}}", Reject::kValue, "Clutch"},
        Bad{"{\"Clutch\":[1]}", Reject::kMalformed, "Clutch"}));

TEST(StreamerJson, RefusesOversizeAndTooManyTokens) {
  std::string big = "{\"pad\":\"" + std::string(1100, 'x') + "\"}";
  StreamerMessage m;
  ParseError e;
  EXPECT_FALSE(parse_streamer_datagram(big, m, e));
  EXPECT_EQ(e.reason, Reject::kOversize);
  std::string many = "{\"a\":[";
  for (int i = 0; i < 300; ++i) many += i == 0 ? "0" : ",0";
  many += "]}";
  ASSERT_LE(many.size(), kMaxDatagram);
  EXPECT_FALSE(parse_streamer_datagram(many, m, e));
  EXPECT_EQ(e.reason, Reject::kMalformed);
  EXPECT_NE(std::string(e.what).find("256 tokens"), std::string::npos);
}

CartesianImpedance worst_case() {
  // Every number as long as a double's shortest text gets.
  CartesianImpedance ci;
  const double ugly = -2.2250738585072014e-308 * 1e10;  // 24-ish characters
  double* fields[] = {ci.ForcePosition};
  (void)fields;
  for (double& x : ci.ForceOrientation) x = -0.12345678901234567;
  for (double& x : ci.ForcePosition) x = ugly;
  for (double& x : ci.TorqueOrientation) x = -0.98765432109876543;
  for (HalfPlaneGains* g : {&ci.PositionPositive, &ci.PositionNegative, &ci.OrientationPositive,
                            &ci.OrientationNegative})
    for (int i = 0; i < 3; ++i) {
      g->P[i] = -123456.78901234567;
      g->D[i] = -1.2345678901234567e-123;
      g->Bias[i] = ugly;
      g->Deadband[i] = 1.0000000000000002;
    }
  return ci;
}

TEST(StreamerJson, ServoCiReadsBackExactlyAtFullPrecision) {
  vfix_vf_element el{};
  const double R[9] = {0.36, 0.48, -0.8, -0.8, 0.6, 0.0, 0.48, 0.64, 0.6};
  std::memcpy(el.R_WC, R, sizeof R);
  const double p[3] = {0.1234567890123, -0.3644989737040351, -0.1287999999981151};
  std::memcpy(el.p_WC, p, sizeof p);
  for (int i = 0; i < 3; ++i) {
    el.k_pos[i] = 200.0 / 3.0;
    el.k_neg[i] = 0.0;
    el.b_pos[i] = 5.0 / 7.0;
    el.a_neg[i] = 1.0 / 3.0;
    el.deadband_pos[i] = 1e-4;
  }
  const CartesianImpedance ci = impedance_from_element(el);
  char buf[kMaxDatagram + 1];
  int precision = -1;
  const std::size_t n = write_servo_ci(ci, std::span<char>(buf, sizeof buf), &precision);
  ASSERT_GT(n, 0u);
  EXPECT_LE(n, kMaxDatagram);
  EXPECT_EQ(precision, 0);
  ClientMessage m;
  ParseError e;
  ASSERT_TRUE(parse_client_datagram(std::string_view(buf, n), m, e)) << e.field << ": " << e.what;
  ASSERT_TRUE(m.has_servo_ci);
  EXPECT_TRUE(m.servo_ci == ci) << std::string(buf, n);
}

TEST(StreamerJson, ServoCiFitsForTheWorstNumbersAndReadsBackClose) {
  const CartesianImpedance ci = worst_case();
  char buf[2 * kMaxDatagram];
  int precision = -1;
  const std::size_t n = write_servo_ci(ci, std::span<char>(buf, sizeof buf), &precision);
  ASSERT_GT(n, 0u);
  EXPECT_LE(n, kMaxDatagram);
  EXPECT_GT(precision, 0);  // it had to shorten
  ClientMessage m;
  ParseError e;
  // The rotations are not rotations: the reader (the emulator's) says so.
  EXPECT_FALSE(parse_client_datagram(std::string_view(buf, n), m, e));
  EXPECT_EQ(e.reason, Reject::kValue);
  // With real rotations, every number comes back to the digits kept.
  CartesianImpedance ok = ci;
  const CartesianImpedance id;
  std::memcpy(ok.ForceOrientation, id.ForceOrientation, sizeof ok.ForceOrientation);
  std::memcpy(ok.TorqueOrientation, id.TorqueOrientation, sizeof ok.TorqueOrientation);
  const std::size_t n2 = write_servo_ci(ok, std::span<char>(buf, sizeof buf), &precision);
  ASSERT_GT(n2, 0u);
  EXPECT_LE(n2, kMaxDatagram);
  ASSERT_TRUE(parse_client_datagram(std::string_view(buf, n2), m, e)) << e.field << ": " << e.what;
  const double rel = std::pow(10.0, -(precision - 1));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.servo_ci.PositionPositive.P[i], ok.PositionPositive.P[i], std::fabs(ok.PositionPositive.P[i]) * rel);
    EXPECT_NEAR(m.servo_ci.OrientationNegative.Deadband[i], ok.OrientationNegative.Deadband[i], rel);
  }
}

TEST(StreamerJson, ServoCiRefusesNonFiniteAndSmallBuffers) {
  CartesianImpedance ci;
  ci.PositionPositive.P[1] = std::numeric_limits<double>::quiet_NaN();
  char buf[kMaxDatagram + 1];
  EXPECT_EQ(write_servo_ci(ci, std::span<char>(buf, sizeof buf)), 0u);
  EXPECT_EQ(write_servo_ci(zero_impedance(), std::span<char>(buf, 100)), 0u);
}

// The names the ROS 1 link sends (crtk_msgs/StringStamped); over the
// streamer a state_command's value is never read (golden_wire_test).
TEST(StreamerJson, StateCommandNames) {
  for (int c = 0; c < 6; ++c) {
    StateCommand back{};
    ASSERT_TRUE(state_command_from_name(state_command_name(static_cast<StateCommand>(c)), back));
    EXPECT_EQ(static_cast<int>(back), c);
  }
  StateCommand ignored{};
  EXPECT_FALSE(state_command_from_name("", ignored));
  EXPECT_FALSE(state_command_from_name("launch", ignored));
  EXPECT_STREQ(state_command_name(StateCommand::kHome), "home");
}

TEST(StreamerJson, ServoCiMissingAFieldIsRefused) {
  char buf[kMaxDatagram + 1];
  const std::size_t n = write_servo_ci(zero_impedance(), std::span<char>(buf, sizeof buf));
  std::string s(buf, n);
  const std::size_t at = s.find(",\"TorqueOrientation\"");
  ASSERT_NE(at, std::string::npos);
  s = s.substr(0, at) + "}}";
  ClientMessage m;
  ParseError e;
  EXPECT_FALSE(parse_client_datagram(s, m, e));
  EXPECT_EQ(e.reason, Reject::kMalformed);
  EXPECT_STREQ(e.field, "servo_ci");
  const std::size_t d = std::string(buf, n).find("\"Deadband\"");
  std::string s2 = std::string(buf, n);
  s2.replace(d, 10, "\"Deadbant\"");
  EXPECT_FALSE(parse_client_datagram(s2, m, e));
  EXPECT_EQ(std::string(e.field).rfind("servo_ci.", 0), 0u);
}

}  // namespace
}  // namespace vfix::devio
