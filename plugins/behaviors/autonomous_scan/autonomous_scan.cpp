// autonomous_scan: the TeleOp's "special autonomous scanning behavior in
// which the slave is issued a series of admittance commands causing the
// slave manipulator to move at a constant velocity across a surface while
// exerting regulated force normal to the surface" (the paper's section 2;
// the pattern and speed of section 3.2: a raster at 1 mm/s, the normal from
// the filtered contact force, section 3.1).
//
// Phases: approach (no contact yet: the probe moves along the approach
// direction under force control until the filtered force says contact),
// scan (the raster's arc length advances at `speed` only while in contact,
// so a lost contact pauses the pattern instead of skipping it), done (the
// probe holds the last point, still force-regulated, and the behaviour says
// done). The master is held where it was on entering, or mirrors the slave.
//
// The pattern is either the rectangle of `corner`, `width`, `height` and
// `spacing`, or, with `pattern`, a curve model planned from a start point
// and via points (the paper's Fig. 9a; DSL `scan_plan(...)`,
// engine/explore/scan_plan.hpp), followed by arc length: its x and y are
// the command, z comes from the force control either way.
#include "common/raster.hpp"
#include "common/shared_params.hpp"

#include <vfix/sdk.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

namespace sdk = vfix::sdk;
namespace bh = vfix::behaviors;
using vfix::Mat3;
using vfix::Vec3;

class AutonomousScan final : public sdk::Behavior {
 public:
  static constexpr const char* kName = "autonomous_scan";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "The slave scans a raster at constant speed with a regulated normal force.";
  static constexpr double kMaxForce = 5.0;         // N
  static constexpr double kMaxHoldStiffness = 1000; // N/m
  static constexpr double kMaxHoldDamping = 20;     // N*s/m
  static constexpr auto kParams = bh::concat(
      bh::normal_params(),
      sdk::schema(
          sdk::vec3("corner", "m", 0, 0, 0, -1, 1,
                    "Start of the first raster line (x, y; z is the probe's own).", 0),
          sdk::boolean("start_at_slave", true,
                       "The raster starts where the slave is on entering, not at corner.", 0),
          sdk::real("width", "m", 0.02, 0, 0.5, "Length of a raster line, along +x.", 0),
          sdk::real("height", "m", 0.01, 0, 0.5, "Extent across the lines, along +y.", 0),
          sdk::real("spacing", "m", 0.002, 0.0002, 0.05, "Distance between raster lines.", 0),
          sdk::curve("pattern", "",
                     "A planned scan path to follow instead of the rectangle (\"\": none)."),
          // The paper's 1 mm/s: slow enough that the probe's inertia does
          // not disturb the force-based normal estimate.
          sdk::real("speed", "m/s", 0.001, 0.0001, 0.02, "Speed along the pattern."),
          sdk::real("force", "N", 0.7, 0, kMaxForce, "Normal force the probe applies."),
          sdk::real("admittance_gain", "m/(N*s)", 0, 0, 0.1,
                    "Velocity per newton of force error (0: the slave's own)."),
          sdk::integer("master", 0, 0, 1, "The master is held (0) or mirrors the slave (1)."),
          sdk::real("hold_stiffness", "N/m", 200, 0, kMaxHoldStiffness,
                    "Spring holding the master."),
          sdk::real("hold_damping", "N*s/m", 2, 0, kMaxHoldDamping, "Damping of that spring.")));
  static constexpr uint32_t kCorner = sdk::index_of(kParams, "corner");
  static constexpr uint32_t kStartAtSlave = sdk::index_of(kParams, "start_at_slave");
  static constexpr uint32_t kWidth = sdk::index_of(kParams, "width");
  static constexpr uint32_t kHeight = sdk::index_of(kParams, "height");
  static constexpr uint32_t kSpacing = sdk::index_of(kParams, "spacing");
  static constexpr uint32_t kPattern = sdk::index_of(kParams, "pattern");
  static constexpr uint32_t kSpeed = sdk::index_of(kParams, "speed");
  static constexpr uint32_t kForce = sdk::index_of(kParams, "force");
  static constexpr uint32_t kGain = sdk::index_of(kParams, "admittance_gain");
  static constexpr uint32_t kMaster = sdk::index_of(kParams, "master");
  static constexpr uint32_t kHoldK = sdk::index_of(kParams, "hold_stiffness");
  static constexpr uint32_t kHoldB = sdk::index_of(kParams, "hold_damping");

  explicit AutonomousScan(const sdk::Context& ctx) : Behavior(ctx) {
    bh::load_normal<AutonomousScan>(host(), params(), normal_);
    const std::string pattern = params().string(kPattern);
    if (!pattern.empty()) {
      pattern_ = sdk::CurveModel(host(), pattern);
      sdk::CurvePoint probe;
      if (!pattern_.at(0.0, probe))
        throw sdk::Error("pattern '" + pattern + "' cannot be followed: the engine offers no "
                         "curve_at (ABI 1.3) or the curve is empty");
    }
  }

  void enter(const sdk::BehaviorInput& in) override {
    const Vec3 corner =
        params().flag(kStartAtSlave) ? in.p_slave_W() : params().vector(kCorner);
    raster_.configure(corner, params().number(kWidth), params().number(kHeight),
                      params().number(kSpacing));
    length_ = raster_.length();
    sdk::CurvePoint cp;
    if (pattern_.bound() && pattern_.at(0.0, cp)) length_ = cp.length;
    normal_.reset();
    s_ = 0.0;
    touched_ = false;
    master_anchor_ = in.p_master_W();
  }

  void evaluate(const sdk::BehaviorInput& in, sdk::BehaviorOutput& out) override {
    hold_master(in, out);
    if (!in.has_slave()) return;
    const bh::NormalChoice n = normal_.update(in);
    const bool contact = normal_.in_contact();
    touched_ = touched_ || contact;
    const double speed = params().number(kSpeed);
    const bool scanning = contact && s_ < length_;
    const double dt = std::isfinite(in.dt) && in.dt > 0 ? in.dt : 0.0;
    if (scanning) s_ = std::min(length_, s_ + speed * dt);
    // x, y from the pattern; z from the probe, as the paper sends it: the
    // force loop finds the height.
    Vec3 p = raster_.point(s_), tangent = raster_.tangent(s_);
    sdk::CurvePoint cp;
    if (pattern_.bound() && pattern_.at(s_, cp)) {
      p = cp.p_W;
      tangent = Vec3(cp.tangent_W.x(), cp.tangent_W.y(), 0.0);
      const double len = tangent.norm();
      tangent = len > 1e-9 ? Vec3(tangent / len) : Vec3(Vec3::Zero());
    }
    p.z() = in.p_slave_W().z();
    const Vec3 v = scanning ? Vec3(speed * tangent) : Vec3(Vec3::Zero());
    out.slave_admittance(p, v, -n.n_W, params().number(kForce), params().number(kGain));
    if (touched_ && s_ >= length_) out.set_done();
  }

  vfix_behavior_info info() const override {
    return sdk::behavior_info(0, kMaxForce, 1, kMaxHoldStiffness, kMaxHoldDamping,
                              VFIX_BEHAVIOR_NEEDS_SLAVE);
  }

 private:
  // One element: a spring-damper on every axis to the anchor (held) or to
  // the slave's probe (mirror); the scene's fixtures are dropped, the
  // operator is not tracing anything.
  void hold_master(const sdk::BehaviorInput& in, sdk::BehaviorOutput& out) noexcept {
    out.clear_master_elements();
    const bool mirror = params().number(kMaster) >= 0.5 && in.has_slave();
    vfix_vf_element e =
        sdk::make_element(Mat3::Identity(), mirror ? in.p_slave_W() : master_anchor_);
    const double k = params().number(kHoldK), b = params().number(kHoldB);
    for (int i = 0; i < 3; ++i) {
      e.k_pos[i] = e.k_neg[i] = k;
      e.b_pos[i] = e.b_neg[i] = b;
    }
    out.add_master_element(e);
  }

  bh::Raster raster_;
  sdk::CurveModel pattern_;
  bh::SurfaceNormal normal_;
  double s_ = 0.0, length_ = 0.0;
  bool touched_ = false;
  Vec3 master_anchor_ = Vec3::Zero();
};

}  // namespace

VFIX_BEHAVIOR_PLUGIN(AutonomousScan)
