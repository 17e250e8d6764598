// A well-formed fixture for the loader and instance tests: a horizontal
// plane at z = height that pushes the tool back up with a spring and damper.
// It logs its creation and destruction so a test can see both happen.
#include <vfix/sdk.hpp>

namespace {

using vfix::sdk::boolean;
using vfix::sdk::real;
using vfix::sdk::text;

class TestWall final : public vfix::sdk::Fixture {
 public:
  static constexpr const char* kName = "test_wall";
  static constexpr const char* kVersion = "1.2.3";
  static constexpr const char* kDescription = "A horizontal plane the tool cannot enter.";
  static constexpr auto kParams = vfix::sdk::schema(
      real("stiffness", "N/m", 500, 0, 5000, "Spring pushing the tool out of the wall."),
      real("damping", "N*s/m", 0, 0, 100, "Damper against motion into the wall."),
      real("height", "m", 0, -1, 1, "Height of the plane in the world frame.", 0),
      boolean("enabled", true, "Whether the wall acts at all."),
      text("label", "wall", "A name for logs."));
  static constexpr uint32_t kStiffness = vfix::sdk::index_of(kParams, "stiffness");
  static constexpr uint32_t kDamping = vfix::sdk::index_of(kParams, "damping");
  static constexpr uint32_t kHeight = vfix::sdk::index_of(kParams, "height");
  static constexpr uint32_t kEnabled = vfix::sdk::index_of(kParams, "enabled");
  static constexpr uint32_t kLabel = vfix::sdk::index_of(kParams, "label");

  explicit TestWall(const vfix::sdk::Context& ctx) : Fixture(ctx) {
    log_line("create");
  }
  ~TestWall() override { log_line("destroy"); }
  TestWall(const TestWall&) = delete;
  TestWall& operator=(const TestWall&) = delete;

  uint32_t evaluate(const vfix::sdk::FixtureInput& in, vfix::sdk::Elements out) override {
    const double h = params().number(kHeight);
    if (!params().flag(kEnabled) || out.empty() || in.p_WT.z() >= h) return 0;
    vfix_vf_element e = vfix::sdk::make_element(vfix::Mat3::Identity(),
                                                vfix::Vec3(in.p_WT.x(), in.p_WT.y(), h));
    e.k_neg[2] = params().number(kStiffness);
    e.b_neg[2] = params().number(kDamping);
    out[0] = e;
    return 1;
  }

  vfix_fixture_info info() const override {
    return vfix::sdk::fixture_info(1, params().number(kStiffness), 0.0, 0.0);
  }

 private:
  void log_line(const char* what) const {
    char line[128];
    std::snprintf(line, sizeof line, "test_wall '%s': %s", params().string(kLabel).c_str(), what);
    vfix::sdk::log(host(), VFIX_LOG_INFO, line);
  }
};

}  // namespace

VFIX_FIXTURE_PLUGIN(TestWall)
