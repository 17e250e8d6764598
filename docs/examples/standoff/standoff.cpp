// standoff: holds the tool at a chosen height above a surface model.
//
// One Algorithm 1 element along the surface normal: a spring and damper
// towards the offset surface (height h above the model), with a deadband
// around it, and nothing tangentially, so the tool glides over the anatomy
// at a constant distance. Farther than `engage` above the offset surface the
// fixture lets go. The plugin guide (docs/plugin-guide.md) walks through it.
#include <vfix/sdk.hpp>

namespace sdk = vfix::sdk;

class Standoff final : public sdk::Fixture {
 public:
  static constexpr const char* kName = "standoff";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Holds the tool at a chosen height above a surface, free to slide along it.";

  // The ranges are the promises info() makes: nothing outside them reaches
  // evaluate (the host checks creation values, Params::set checks updates).
  static constexpr double kMaxStiffness = 2000.0;  // N/m
  static constexpr double kMaxDamping = 20.0;      // N*s/m
  static constexpr auto kParams = sdk::schema(
      sdk::model("surface", "surface", "The surface model the tool stands off from."),
      sdk::real("height", "m", 0.002, 0, 0.05, "Height above the surface the tool is held at."),
      sdk::real("deadband", "m", 0.0002, 0, 0.005,
                "Half-width of the band around that height where the spring is slack."),
      sdk::real("stiffness", "N/m", 300, 0, kMaxStiffness,
                "Spring towards the held height, on both sides of it."),
      sdk::real("damping", "N*s/m", 1, 0, kMaxDamping, "Damper along the surface normal."),
      sdk::real("engage", "m", 0.005, 0, 0.05,
                "How far above the held height the fixture still pulls; beyond, it is off."));
  static constexpr uint32_t kSurface = sdk::index_of(kParams, "surface");
  static constexpr uint32_t kHeight = sdk::index_of(kParams, "height");
  static constexpr uint32_t kDeadband = sdk::index_of(kParams, "deadband");
  static constexpr uint32_t kStiffness = sdk::index_of(kParams, "stiffness");
  static constexpr uint32_t kDamping = sdk::index_of(kParams, "damping");
  static constexpr uint32_t kEngage = sdk::index_of(kParams, "engage");

  // [main-thread] Binds the model once; throws sdk::Error (create fails with
  // "no surface model named ...") when the scene has none of that name.
  explicit Standoff(const sdk::Context& ctx)
      : Fixture(ctx), surface_(host(), params().string(kSurface)) {}

  // [haptic-thread] No allocation, lock, exception or unbounded loop here.
  uint32_t evaluate(const sdk::FixtureInput& in, sdk::Elements out) override {
    if (out.empty() || !in.p_WT.allFinite()) return 0;
    sdk::SurfacePoint s;
    if (!surface_.closest(in.p_WT, cache_, s) || !s.n_W.allFinite()) return 0;

    // Each parameter is read once, so one tick sees one value of each.
    const double height = params().number(kHeight);
    const double error = s.signed_distance - height;  // m, + above the held height
    if (error > params().number(kEngage)) return 0;   // too far above: let go

    // z: the direction the distance grows in, from the closest point to the
    // tool. (The pseudonormal n_W is constant over each edge's and corner's
    // region, so it would make the force jump where one begins; this turns
    // smoothly round them.) On the surface itself, where that direction is
    // lost in rounding, n_W.
    const vfix::Vec3 offset = in.p_WT - s.p_W;
    const double distance = offset.norm();
    const vfix::Vec3 z_W = distance > kOnSurface
                               ? offset * ((s.signed_distance < 0 ? -1.0 : 1.0) / distance)
                               : vfix::Vec3(s.n_W);

    // The frame sits on the offset surface right under (or over) the tool,
    // so the error in C is (0, 0, error): x and y carry no error and, with
    // zero gains, no force.
    const vfix::Vec3 p_WC = in.p_WT - z_W * error;
    vfix_vf_element& el = out[0];
    el = sdk::make_element(vfix::frame_from_z(z_W), p_WC);
    const double k = params().number(kStiffness);
    const double b = params().number(kDamping);
    const double band = params().number(kDeadband);
    el.k_pos[2] = el.k_neg[2] = k;          // above: pulled down; below: pushed up
    el.b_pos[2] = el.b_neg[2] = b;
    el.deadband_pos[2] = el.deadband_neg[2] = band;
    return 1;  // no bias: a tool at rest on the held height feels nothing
  }

  // [thread-safe] Honest bounds, from the schema's ranges. The force jumps
  // by up to stiffness * (engage - deadband) where the fixture lets go, so
  // it says it ENGAGES.
  vfix_fixture_info info() const override {
    return sdk::fixture_info(1, kMaxStiffness, kMaxDamping, 0.0, VFIX_FIXTURE_FLAG_ENGAGES);
  }

 private:
  static constexpr double kOnSurface = 1e-9;  // m
  sdk::SurfaceModel surface_;
  vfix_query_cache cache_{};  // the coherent query's memory, haptic thread only
};

VFIX_FIXTURE_PLUGIN(Standoff)
