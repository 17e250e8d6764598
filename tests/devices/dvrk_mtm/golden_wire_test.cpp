// The dVRK's real wire (issue 18): every datagram cisst's own serializers
// wrote (golden/dvrk-wire, see its README and PROVENANCE) through vfix's
// readers, each accepted or refused with the right reason; servo_ci as
// vfix writes it against the numbers cisst read back; and the emulator's
// writers (cisst's number format) reproducing every arm-to-vfix file byte
// for byte. A file in the directory that the table below does not list
// fails the test: "every datagram" stays true when files are added.
#include "devio/streamer_json.hpp"
#include "devio/streamer_json_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace vfix::devio {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = VFIX_DVRK_WIRE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in.good()) << p;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// What each file is, relative to the directory. "doc": not a datagram.
const std::map<std::string, std::string> kFiles = {
    {"README.md", "doc"},
    {"PROVENANCE", "doc"},
    {"cp.dgram", "arm"},
    {"cp_identity.dgram", "arm"},
    {"cp_denormal.dgram", "arm"},
    {"cp_invalid.dgram", "arm"},
    {"cp_nan.dgram", "arm"},
    {"cp_inf.dgram", "arm"},
    {"cv.dgram", "arm"},
    {"cv_invalid.dgram", "arm"},
    {"os_enabled.dgram", "arm"},
    {"os_disabled_busy.dgram", "arm"},
    {"os_fault.dgram", "arm"},
    {"button_pressed.dgram", "arm"},
    {"button_released.dgram", "arm"},
    {"mtsStdString.dgram", "client"},
    {"prmForceCartesianSet.dgram", "client"},
    {"prmPositionCartesianSet.dgram", "client"},
    {"prmCartesianImpedance.dgram", "client"},
    {"servo_ci/ci_element.json", "ci"},
    {"servo_ci/ci_fallback.json", "ci"},
    {"servo_ci/ci_long.json", "ci"},
    {"servo_ci/ci_stream.json", "ci"},
    {"servo_ci/ci_zero.json", "ci"},
    {"servo_ci/ci_element.expected", "expected"},
    {"servo_ci/ci_fallback.expected", "expected"},
    {"servo_ci/ci_long.expected", "expected"},
    {"servo_ci/ci_stream.expected", "expected"},
    {"servo_ci/ci_zero.expected", "expected"},
};

TEST(GoldenWire, EveryFileInTheDirectoryIsInTheTable) {
  ASSERT_TRUE(fs::is_directory(kDir)) << kDir;
  std::set<std::string> seen;
  for (const auto& e : fs::recursive_directory_iterator(kDir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), kDir).generic_string();
    EXPECT_TRUE(kFiles.count(rel) == 1) << rel << ": a golden file this test does not list";
    seen.insert(rel);
  }
  for (const auto& [name, kind] : kFiles) EXPECT_TRUE(seen.count(name) == 1) << name << " is missing";
}

StreamerMessage streamer(const std::string& name) {
  StreamerMessage m;
  ParseError e;
  EXPECT_TRUE(parse_streamer_datagram(slurp(kDir / name), m, e)) << name << ": " << e.field << ": " << e.what;
  return m;
}

void streamer_refused(const std::string& name, Reject reason, const char* field, const char* what) {
  StreamerMessage m;
  ParseError e;
  ASSERT_FALSE(parse_streamer_datagram(slurp(kDir / name), m, e)) << name;
  EXPECT_EQ(e.reason, reason) << name;
  EXPECT_STREQ(e.field, field) << name;
  EXPECT_STREQ(e.what, what) << name;
}

// Every file's trailing newline is jsoncpp FastWriter's, part of the datagram.
TEST(GoldenWire, ArmDatagramsEndInFastWritersNewline) {
  for (const auto& [name, kind] : kFiles) {
    if (kind != "arm" && kind != "client") continue;
    const std::string d = slurp(kDir / name);
    ASSERT_FALSE(d.empty()) << name;
    EXPECT_EQ(d.back(), '\n') << name;
    EXPECT_LE(d.size(), kMaxDatagram) << name;
  }
}

TEST(GoldenWire, MeasuredCp) {
  StreamerMessage m = streamer("cp.dgram");
  ASSERT_TRUE(m.has_cp);
  EXPECT_TRUE(m.cp.valid);
  EXPECT_EQ(m.cp.p[0], 0.0123456789);
  EXPECT_EQ(m.cp.p[1], -0.36449897370403511);
  EXPECT_EQ(m.cp.p[2], -0.12879999999811512);
  EXPECT_EQ(m.cp.R[0], 0.63788480834504446);  // row-major: row 0
  EXPECT_EQ(m.cp.R[1], -0.69050483335888246);
  EXPECT_EQ(m.cp.R[3], 0.60913063298698245);  // row 1, column 0
  EXPECT_EQ(m.cp.R[7], -0.00029396745056711748);
  EXPECT_EQ(m.cp.timestamp, 19.699094908999999);
  EXPECT_EQ(m.unknown_keys, 0u);

  m = streamer("cp_identity.dgram");
  ASSERT_TRUE(m.has_cp);
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(m.cp.R[i], I[i]);
  EXPECT_EQ(m.cp.p[0], 0.0);
  EXPECT_EQ(m.cp.p[1], 1.0);
  EXPECT_EQ(m.cp.p[2], -2.0);
  EXPECT_EQ(m.cp.timestamp, 20.0);

  // 4.67e-310: from_chars may give the denormal or report an underflow,
  // which the tokenizer maps to 0 (libstdc++ versions differ). Either is
  // harmless; both are accepted.
  m = streamer("cp_denormal.dgram");
  ASSERT_TRUE(m.has_cp);
  EXPECT_LT(std::fabs(m.cp.p[2]), 1e-300);
  EXPECT_EQ(m.cp.timestamp, 24.0);

  // Valid false: parsed, not Valid (the link takes no pose from it).
  m = streamer("cp_invalid.dgram");
  ASSERT_TRUE(m.has_cp);
  EXPECT_FALSE(m.cp.valid);
  EXPECT_EQ(m.cp.timestamp, 23.0);

  streamer_refused("cp_nan.dgram", Reject::kValue, "measured_cp.Position.Translation",
                   "a finite number (null: NaN)");
  streamer_refused("cp_inf.dgram", Reject::kValue, "measured_cp.Position.Translation", "a finite number");
}

TEST(GoldenWire, MeasuredCvAndOperatingState) {
  StreamerMessage m = streamer("cv.dgram");
  ASSERT_TRUE(m.has_cv);
  EXPECT_TRUE(m.cv.valid);
  EXPECT_EQ(m.cv.v[0], 0.01);
  EXPECT_EQ(m.cv.v[1], -0.02);
  EXPECT_EQ(m.cv.v[2], 0.029999999999999999);
  EXPECT_EQ(m.cv.w[0], 0.1);
  EXPECT_EQ(m.cv.w[1], 0.2);
  EXPECT_EQ(m.cv.w[2], -0.3);
  m = streamer("cv_invalid.dgram");
  ASSERT_TRUE(m.has_cv);
  EXPECT_FALSE(m.cv.valid);

  m = streamer("os_enabled.dgram");
  ASSERT_TRUE(m.has_operating_state);
  EXPECT_EQ(m.operating_state.state, OperatingState::kEnabled);
  EXPECT_TRUE(m.operating_state.is_homed);
  EXPECT_FALSE(m.operating_state.is_busy);
  m = streamer("os_disabled_busy.dgram");
  EXPECT_EQ(m.operating_state.state, OperatingState::kDisabled);
  EXPECT_FALSE(m.operating_state.is_homed);
  EXPECT_TRUE(m.operating_state.is_busy);
  m = streamer("os_fault.dgram");
  EXPECT_EQ(m.operating_state.state, OperatingState::kFault);
  EXPECT_TRUE(m.operating_state.is_homed);
  EXPECT_FALSE(m.operating_state.is_busy);
  EXPECT_EQ(m.unknown_keys, 0u);  // SubState is a field, not a key
}

TEST(GoldenWire, ButtonEventsCarryNoPressOrRelease) {
  const std::string pressed = slurp(kDir / "button_pressed.dgram");
  const std::string released = slurp(kDir / "button_released.dgram");
  EXPECT_EQ(pressed, released) << "a stock streamer cannot tell them apart";
  for (const char* name : {"button_pressed.dgram", "button_released.dgram"}) {
    const StreamerMessage m = streamer(name);
    ASSERT_EQ(m.button_count, 1u) << name;
    EXPECT_TRUE(m.buttons[0].generic);
    EXPECT_EQ(m.buttons[0].bit, 0u);
    EXPECT_EQ(m.buttons[0].event, ButtonEvent::kNoType);
  }
}

// What a client sends, as the streamer's side (vfix's reader of the
// streamer) sees it if one comes back: an unknown key, nothing else.
TEST(GoldenWire, ClientDatagramsReadAsUnknownKeysOnTheStreamerSide) {
  for (const auto& [name, kind] : kFiles) {
    if (kind != "client" && kind != "ci") continue;
    const StreamerMessage m = streamer(name);
    EXPECT_EQ(m.unknown_keys, 1u) << name;
    EXPECT_FALSE(m.has_cp || m.has_cv || m.has_operating_state) << name;
    EXPECT_EQ(m.button_count, 0u) << name;
  }
}

ClientMessage client(const std::string& name) {
  ClientMessage m;
  ParseError e;
  EXPECT_TRUE(parse_client_datagram(slurp(kDir / name), m, e)) << name << ": " << e.field << ": " << e.what;
  return m;
}

// The emulator's reader: as the stock streamer reads them.
TEST(GoldenWire, ClientDatagramsAsTheStreamerReadsThem) {
  // mtsStdString reads nothing from JSON: a state_command of any value
  // runs as '' on the arm.
  ClientMessage m = client("mtsStdString.dgram");
  EXPECT_TRUE(m.has_state_command);
  EXPECT_FALSE(m.has_servo_ci || m.has_servo_cf);
  m = client("prmForceCartesianSet.dgram");
  EXPECT_TRUE(m.has_servo_cf);
  EXPECT_FALSE(m.has_servo_ci || m.has_state_command);
  m = client("prmPositionCartesianSet.dgram");
  EXPECT_EQ(m.unknown_keys, 1u);
  EXPECT_FALSE(m.has_servo_ci || m.has_servo_cf || m.has_state_command);
  m = client("prmCartesianImpedance.dgram");
  ASSERT_TRUE(m.has_servo_ci);
  EXPECT_EQ(m.servo_ci.PositionNegative.P[0], -200.0);
  EXPECT_EQ(m.servo_ci.PositionNegative.P[2], -500.0);
  // Uninitialised memory in the reference (6.9e-310): denormal or 0.
  for (double x : m.servo_ci.ForcePosition) EXPECT_LT(std::fabs(x), 1e-300);
  // A state_command whatever its value: the value is never looked at.
  for (const char* d : {R"({"state_command":"enable"})", R"({"state_command":"launch"})",
                        R"({"state_command":{"x":1}})"}) {
    ParseError e;
    ASSERT_TRUE(parse_client_datagram(d, m, e)) << d;
    EXPECT_TRUE(m.has_state_command) << d;
  }
  // Arm-to-vfix datagrams sent to the streamer: unknown commands.
  for (const auto& [name, kind] : kFiles) {
    if (kind != "arm") continue;
    EXPECT_EQ(client(name).unknown_keys, 1u) << name;
  }
}

// The 69 numbers of a prmCartesianImpedance in the README's order.
std::vector<double*> slots(CartesianImpedance& ci) {
  std::vector<double*> s;
  for (double& x : ci.ForceOrientation) s.push_back(&x);
  for (double& x : ci.ForcePosition) s.push_back(&x);
  for (double& x : ci.TorqueOrientation) s.push_back(&x);
  for (HalfPlaneGains* h : {&ci.PositionPositive, &ci.PositionNegative, &ci.OrientationPositive,
                            &ci.OrientationNegative})
    for (double* v : {h->P, h->D, h->Bias, h->Deadband})
      for (int i = 0; i < 3; ++i) s.push_back(v + i);
  return s;
}

std::vector<double> expected(const std::string& name) {
  std::istringstream in(slurp(kDir / "servo_ci" / (name + ".expected")));
  std::vector<double> v;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) v.push_back(std::strtod(line.c_str(), nullptr));
  EXPECT_EQ(v.size(), 69u) << name;
  return v;
}

const char* const kCi[] = {"ci_element", "ci_fallback", "ci_long", "ci_stream", "ci_zero"};

TEST(GoldenWire, ServoCiReadsAsCisstReadIt) {
  for (const char* name : kCi) {
    const std::vector<double> want = expected(name);
    ClientMessage m = client(std::string("servo_ci/") + name + ".json");
    ASSERT_TRUE(m.has_servo_ci) << name;
    const std::vector<double*> got = slots(m.servo_ci);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      if (std::string(name) == "ci_fallback") {
        // ci_fallback.json holds 12 significant digits (the writer's
        // fallback: full precision would pass 1023 bytes), and its
        // .expected holds the writer's full-precision inputs, not a
        // read-back of that text: they differ by the 12-digit rounding,
        // at most half a unit in the 12th digit, 5e-12 relative (2.8e-12
        // measured).
        EXPECT_LE(std::fabs(*got[i] - want[i]), 5e-12 * std::fabs(want[i])) << name << " #" << i;
      } else {
        EXPECT_EQ(*got[i], want[i]) << name << " #" << i;
      }
    }
  }
}

TEST(GoldenWire, VfixsServoCiWriterReproducesWhatWasMeasured) {
  for (const char* name : kCi) {
    const std::vector<double> want = expected(name);
    CartesianImpedance ci;
    const std::vector<double*> s = slots(ci);
    for (std::size_t i = 0; i < s.size() && i < want.size(); ++i) *s[i] = want[i];
    char buf[kMaxDatagram + 1];
    int precision = -1;
    const std::size_t n = write_servo_ci(ci, std::span<char>(buf, sizeof buf), &precision);
    EXPECT_EQ(std::string(buf, n), slurp(kDir / "servo_ci" / (std::string(name) + ".json"))) << name;
    EXPECT_EQ(precision, std::string(name) == "ci_fallback" ? 12 : 0) << name;
  }
}

// The emulator's writers (cisst's number format), fed each file's values,
// write the file again, byte for byte.
std::string text(std::size_t n, const char* buf) { return std::string(buf, n); }

TEST(GoldenWire, EmulatorWritersReproduceEveryArmDatagram) {
  char buf[kMaxDatagram + 1];
  const std::span<char> out(buf, sizeof buf);
  const PoseMessage cp = streamer("cp.dgram").cp;
  EXPECT_EQ(text(write_measured_cp(cp, "MTMR", "MTMR_base", out), buf), slurp(kDir / "cp.dgram"));
  const PoseMessage id = streamer("cp_identity.dgram").cp;
  EXPECT_EQ(text(write_measured_cp(id, "MTMR", "MTMR_base", out), buf), slurp(kDir / "cp_identity.dgram"));
  PoseMessage p = cp;
  p.p[2] = std::strtod("4.6701996844274162e-310", nullptr);
  p.timestamp = 24.0;
  EXPECT_EQ(text(write_measured_cp(p, "MTMR", "MTMR_base", out), buf), slurp(kDir / "cp_denormal.dgram"));
  p = cp;
  p.valid = false;
  p.timestamp = 23.0;
  EXPECT_EQ(text(write_measured_cp(p, "MTMR", "MTMR_base", out), buf), slurp(kDir / "cp_invalid.dgram"));
  p = cp;
  p.p[0] = std::numeric_limits<double>::quiet_NaN();
  p.timestamp = 21.0;
  EXPECT_EQ(text(write_measured_cp(p, "MTMR", "MTMR_base", out), buf), slurp(kDir / "cp_nan.dgram"));
  p = cp;
  p.p[1] = std::numeric_limits<double>::infinity();
  p.timestamp = 22.0;
  EXPECT_EQ(text(write_measured_cp(p, "MTMR", "MTMR_base", out), buf), slurp(kDir / "cp_inf.dgram"));

  const TwistMessage cv = streamer("cv.dgram").cv;
  EXPECT_EQ(text(write_measured_cv(cv, 19.699094908999999, "MTMR", "MTMR_base", out), buf),
            slurp(kDir / "cv.dgram"));
  TwistMessage zero;
  zero.valid = false;
  EXPECT_EQ(text(write_measured_cv(zero, 0.0, "", "", out, true), buf), slurp(kDir / "cv_invalid.dgram"));

  for (const auto& [name, sub] : std::map<std::string, std::string>{
           {"os_enabled.dgram", ""}, {"os_disabled_busy.dgram", "HOMING"}, {"os_fault.dgram", ""}}) {
    const OperatingStateMessage os = streamer(name).operating_state;
    EXPECT_EQ(text(write_operating_state(os, sub, 0.0, true, out), buf), slurp(kDir / name)) << name;
  }
  EXPECT_EQ(text(write_button("Button", out), buf), slurp(kDir / "button_pressed.dgram"));
  EXPECT_EQ(text(write_button("Button", out), buf), slurp(kDir / "button_released.dgram"));
}

// jsoncpp's format on the cases the golden files do not show.
TEST(GoldenWire, CisstNumberFormatEdges) {
  char buf[kMaxDatagram + 1];
  PoseMessage p;
  p.p[0] = -0.0;  // %.17g "-0", then ".0"
  p.p[1] = -std::numeric_limits<double>::infinity();
  p.p[2] = 1e21;  // "1e+21": has an 'e', no ".0"
  p.timestamp = 0.1;
  const std::string s = text(write_measured_cp(p, "MTMR", "MTMR_base", std::span<char>(buf, sizeof buf)), buf);
  EXPECT_NE(s.find(R"("Translation":[-0.0,-1e+9999,1e+21])"), std::string::npos) << s;
  EXPECT_NE(s.find(R"("Timestamp":0.10000000000000001)"), std::string::npos) << s;
  // Never truncated: too small a buffer writes nothing.
  EXPECT_EQ(write_measured_cp(p, "MTMR", "MTMR_base", std::span<char>(buf, 50)), 0u);
}

}  // namespace
}  // namespace vfix::devio
