// Issue 21's starved priority, end to end: a fixture plugin of the kind a
// new user writes from docs/plugin-guide.md (tests/plugins/starve), built in
// the tree, that returns an inert element outside its region, composed
// priority(new_fixture, on_surface) on the phantom. `vfix run --sim-time`'s
// report must say that priority always chose it and surface following never
// rendered, naming it; the fixed plugin (no element outside) must not draw
// the warning. And the check-time probe finds the same on the plugin alone.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

#include "geometry/mesh.hpp"
#include "model/model_library.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "render/composition.hpp"
#include "scene/priority_check.hpp"

namespace {

using namespace vfix;

std::string script() { return std::string(VFIX_SOURCE_DIR) + "/tests/integration/starve/starve.vfx"; }
std::string plugin_dir(const char* which) {
  return std::string(VFIX_TEST_PLUGIN_DIR) + "/starve/" + which;
}

// Both runs at once (each is mostly start-up): the test takes one's time.
struct VfixRun {
  FILE* pipe = nullptr;
  std::string out;
  int code = -1;
  explicit VfixRun(const std::string& args) {
    pipe = popen((std::string(VFIX_BINARY) + " " + args + " 2>&1").c_str(), "r");
  }
  void finish() {
    if (pipe == nullptr) return;
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
    const int status = pclose(pipe);
    pipe = nullptr;
    code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

TEST(PriorityStarvation, TheReportWarnsAndNamesTheFixtureAndTheFixedPluginDoesNot) {
  const std::string common = "run " + script() + " --sim-time --plugins ";
  VfixRun inert_text(common + plugin_dir("inert"));
  VfixRun fixed_json(common + plugin_dir("fixed") + " --json");
  inert_text.finish();
  fixed_json.finish();

  ASSERT_EQ(inert_text.code, 0) << inert_text.out;
  const std::string& t = inert_text.out;
  EXPECT_NE(t.find("  warning: priority(new_fixture, on_surface): 'new_fixture' was chosen on "
                   "100 % of ticks, so 'on_surface' never rendered. Is 'new_fixture' returning an "
                   "element outside its region? A fixture that does not apply returns no "
                   "element.\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("  warning: priority(new_fixture, on_surface): 'new_fixture' was chosen with "
                   "inert elements (every gain and bias zero) on "),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("chose new_fixture 100 %, on_surface 0 %"), std::string::npos) << t;

  ASSERT_EQ(fixed_json.code, 0) << fixed_json.out;
  const std::size_t brace = fixed_json.out.find('{');
  ASSERT_NE(brace, std::string::npos) << fixed_json.out;
  const auto j = nlohmann::json::parse(fixed_json.out.substr(brace));
  const auto& scene = j["scene"];
  EXPECT_TRUE(scene["warnings"].empty()) << scene["warnings"].dump();
  ASSERT_EQ(scene["priorities"].size(), 1u);
  const auto& children = scene["priorities"][0]["children"];
  ASSERT_EQ(children.size(), 2u);
  EXPECT_EQ(children[1]["name"], "on_surface");
  EXPECT_GT(children[1]["chosen_ticks"].get<uint64_t>(), 0u) << "surface following renders";
  EXPECT_GT(children[0]["chosen_ticks"].get<uint64_t>(), 0u) << "the zone, where it applies";
  EXPECT_EQ(children[0]["chosen_inert_ticks"], 0);
  EXPECT_GT(scene["master_force_mean_N"].get<double>(), 0.05);
}

// A closed box [0, s]^3 (a model for the probe's bounds).
geometry::TriangleMesh box(double s) {
  geometry::TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(s * (i & 1), s * ((i >> 1) & 1), s * (i >> 2));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

uint32_t everywhere(void*, const vfix_fixture_input&, vfix_vf_element* out,
                    uint32_t capacity) noexcept {
  if (capacity == 0) return 0;
  out[0] = vfix_vf_element{};
  for (int i = 0; i < 9; i += 4) out[0].R_WC[i] = 1;
  out[0].k_pos[2] = out[0].k_neg[2] = 100;
  return 1;
}

uint32_t evaluate_instance(void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                           uint32_t capacity) noexcept {
  return static_cast<plugin::FixtureInstance*>(self)->evaluate(in, out, capacity);
}

// What `vfix check` runs on a prepared scene: the real plugin, probed.
std::vector<render::PriorityProbeFinding> probe(const char* which) {
  plugin::Registry registry;
  registry.scan_directory(plugin_dir(which));
  const plugin::PluginEntry* e = registry.find(VFIX_KIND_FIXTURE, "press_zone");
  EXPECT_NE(e, nullptr) << which;
  if (e == nullptr) return {};
  model::ModelLibrary models;
  std::string error;
  EXPECT_NE(models.add_surface("surface", box(0.06), model::SurfaceBackend::kVfix, &error),
            nullptr)
      << error;
  plugin::Host host;
  host.set_models(&models);
  plugin::ParamSet ps(*e->desc);
  EXPECT_TRUE(ps.parse_assignment("centre=(30, 30, 30) mm", &error)) << error;
  EXPECT_TRUE(ps.parse_assignment("radius=3 mm", &error)) << error;
  auto zone = plugin::FixtureInstance::create(*e, ps, host, &error);
  EXPECT_TRUE(zone) << error;
  if (!zone) return {};
  render::Composition c;
  c.priority({c.leaf({&*zone, &evaluate_instance}, "new_fixture"),
              c.leaf({nullptr, &everywhere}, "on_surface")});
  return probe_scene_priorities(c, models, 8);
}

TEST(PriorityStarvation, TheCheckProbeFindsTheInertPluginAndNotTheFixedOne) {
  const auto found = probe("inert");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].child_text, "new_fixture");
  EXPECT_EQ(found[0].starved, std::vector<std::string>{"on_surface"});
  EXPECT_GT(found[0].inert_points, 0u);
  EXPECT_NE(found[0].message.find("'new_fixture' returned an element at every one of"),
            std::string::npos)
      << found[0].message;
  EXPECT_TRUE(probe("fixed").empty());
}

TEST(PriorityStarvation, ModelBoundsCoverSurfacesAndAreFalseWithoutModels) {
  model::ModelLibrary models;
  Vec3 lo = Vec3::Constant(7), hi = Vec3::Constant(7);
  EXPECT_FALSE(model_bounds(models, lo, hi));
  EXPECT_EQ(lo, Vec3::Constant(7));
  std::string error;
  ASSERT_NE(models.add_surface("s", box(0.06), model::SurfaceBackend::kVfix, &error), nullptr)
      << error;
  ASSERT_TRUE(model_bounds(models, lo, hi));
  EXPECT_EQ(lo, Vec3::Zero());
  EXPECT_EQ(hi, Vec3::Constant(0.06));
}

}  // namespace
