// The plugin guide's example fixture (docs/examples/standoff), built in the
// tree with the project's warnings, loaded by the engine and evaluated
// against a model: what the guide says it does, it does.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "core/rt_guard.hpp"
#include "geometry/mesh.hpp"
#include "model/model_library.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "render/algorithm1.hpp"
#include "render/composition.hpp"
#include "scene/priority_check.hpp"

#include <vfix/frames.hpp>

namespace {

using namespace vfix;
using namespace vfix::plugin;

// A closed, outward-oriented axis-aligned box [0, s]^3.
geometry::TriangleMesh box(double s) {
  geometry::TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(s * (i & 1), s * ((i >> 1) & 1), s * (i >> 2));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

constexpr double kSide = 0.1;  // m

struct Rig {
  Registry registry;
  model::ModelLibrary models;
  Host host;
  const PluginEntry* entry = nullptr;

  Rig() {
    EXPECT_TRUE(registry.load_file(VFIX_STANDOFF_SO));
    entry = registry.find(VFIX_KIND_FIXTURE, "standoff");
    std::string error;
    EXPECT_NE(models.add_surface("surface", box(kSide), model::SurfaceBackend::kVfix, &error),
              nullptr)
        << error;
    host.set_models(&models);
  }
  std::optional<FixtureInstance> make(const ParamSet& params, std::string* error) {
    return FixtureInstance::create(*entry, params, host, error);
  }
};

vfix_fixture_input at(const Vec3& p, const Vec3& v = Vec3::Zero()) {
  vfix_fixture_input in{};
  in.struct_size = sizeof in;
  store(p, in.p_WT);
  store_identity(in.R_WT);
  store(v, in.v_WT_W);
  return in;
}

// The rendered force at p (velocity v), or nullopt when the fixture is off.
std::optional<Vec3> force(FixtureInstance& f, const Vec3& p, const Vec3& v = Vec3::Zero()) {
  std::array<vfix_vf_element, 2> el{};
  const vfix_fixture_input in = at(p, v);
  const uint32_t n = f.evaluate(in, el.data(), 2);
  if (n == 0) return std::nullopt;
  return render::render(std::span(el.data(), n), p, v, 100.0).f_T_W;
}

TEST(StandoffExample, HoldsTheHeightWithADeadbandAndIsFreeTangentially) {
  Rig rig;
  ASSERT_NE(rig.entry, nullptr);
  ParamSet p(*rig.entry->desc);
  std::string error;
  ASSERT_TRUE(p.parse_assignment("height=2mm", &error)) << error;
  ASSERT_TRUE(p.parse_assignment("deadband=0.2mm", &error)) << error;
  ASSERT_TRUE(p.parse_assignment("stiffness=300", &error)) << error;
  ASSERT_TRUE(p.parse_assignment("damping=1", &error)) << error;
  ASSERT_TRUE(p.parse_assignment("engage=5mm", &error)) << error;
  auto f = rig.make(p, &error);
  ASSERT_TRUE(f) << error;
  const double top = kSide;
  // 4 mm above the top: 2 mm above the held height, pulled down.
  Vec3 g = *force(*f, Vec3(0.05, 0.05, top + 0.004));
  EXPECT_LT((g - Vec3(0, 0, -300 * (0.002 - 0.0002))).norm(), 1e-9) << g.transpose();
  // 1 mm above: pushed up.
  g = *force(*f, Vec3(0.05, 0.05, top + 0.001));
  EXPECT_LT((g - Vec3(0, 0, 300 * (0.001 - 0.0002))).norm(), 1e-9) << g.transpose();
  // Inside the box, 3 mm deep: pushed out harder.
  g = *force(*f, Vec3(0.05, 0.05, top - 0.003));
  EXPECT_LT((g - Vec3(0, 0, 300 * (0.005 - 0.0002))).norm(), 1e-9) << g.transpose();
  // In the deadband, sliding sideways: nothing (the damper is along z only).
  g = *force(*f, Vec3(0.05, 0.05, top + 0.0021), Vec3(0.05, -0.02, 0));
  EXPECT_LT(g.norm(), 1e-12) << g.transpose();
  // Sinking at 1 cm/s through the held height: the damper alone.
  g = *force(*f, Vec3(0.05, 0.05, top + 0.002), Vec3(0, 0, -0.01));
  EXPECT_LT((g - Vec3(0, 0, 0.01)).norm(), 1e-9) << g.transpose();
  // Beyond height + engage: off.
  EXPECT_FALSE(force(*f, Vec3(0.05, 0.05, top + 0.0071)));
  EXPECT_TRUE(force(*f, Vec3(0.05, 0.05, top + 0.0069)));
  // Beside the box, 4 mm off its side: along that side's normal.
  g = *force(*f, Vec3(kSide + 0.004, 0.05, 0.05));
  EXPECT_LT((g - Vec3(-300 * 0.0018, 0, 0)).norm(), 1e-9) << g.transpose();
}

TEST(StandoffExample, ForceTurnsContinuouslyRoundAnEdge) {
  Rig rig;
  ASSERT_NE(rig.entry, nullptr);
  std::string error;
  auto f = rig.make(ParamSet(*rig.entry->desc), &error);  // defaults: 2 mm, 300 N/m
  ASSERT_TRUE(f) << error;
  // A quarter circle of radius 3 mm round the box's edge (x = z = side),
  // from above the top face to beside the side face: the closest point goes
  // from a face to the edge and on to the other face.
  std::optional<Vec3> last;
  double worst = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double a = (std::numbers::pi / 2) * i / 2000.0;
    const Vec3 p(kSide + 0.003 * std::sin(a), 0.05, kSide + 0.003 * std::cos(a));
    const auto g = force(*f, p);
    ASSERT_TRUE(g) << i;
    // 1 mm beyond the held height everywhere on the arc: the same pull,
    // towards the edge.
    const Vec3 towards = (Vec3(kSide, 0.05, kSide) - p).normalized();
    EXPECT_LT((*g - 300 * (0.001 - 0.0002) * towards).norm(), 1e-9) << i << ": " << g->transpose();
    if (last) worst = std::max(worst, (*g - *last).norm());
    last = g;
  }
  EXPECT_LT(worst, 1e-3);  // N between samples 4.7 um apart
}

TEST(StandoffExample, NaNToolRuntimeParamsInfoAndAMissingModel) {
  Rig rig;
  ASSERT_NE(rig.entry, nullptr);
  std::string error;
  auto f = rig.make(ParamSet(*rig.entry->desc), &error);
  ASSERT_TRUE(f) << error;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(force(*f, Vec3(kNaN, 0.05, 0.11)));
  EXPECT_FALSE(force(*f, Vec3(0.05, 0.05, std::numeric_limits<double>::infinity())));
  // Runtime: the held height moves; a value out of range is refused.
  ASSERT_TRUE(f->set_param("height=5mm", &error)) << error;
  EXPECT_LT(force(*f, Vec3(0.05, 0.05, kSide + 0.005))->norm(), 1e-12);
  EXPECT_FALSE(f->set_param("height=1m", &error));
  EXPECT_NE(error.find("height"), std::string::npos) << error;
  // info(): one element, the schema's maxima, no bias, engages.
  const vfix_fixture_info i = f->info();
  EXPECT_EQ(i.max_elements, 1u);
  EXPECT_EQ(i.max_stiffness, 2000.0);
  EXPECT_EQ(i.max_damping, 20.0);
  EXPECT_EQ(i.max_force, 0.0);
  EXPECT_EQ(i.flags & VFIX_FIXTURE_FLAG_ENGAGES, VFIX_FIXTURE_FLAG_ENGAGES);
  // No model of that name: creation fails and says which.
  ParamSet other(*rig.entry->desc);
  ASSERT_TRUE(other.parse_assignment("surface=\"liver\"", &error)) << error;
  EXPECT_FALSE(rig.make(other, &error));
  EXPECT_NE(error.find("liver"), std::string::npos) << error;
}

TEST(StandoffExample, EvaluateNeitherAllocatesNorLocksNorThrows) {
  if (!rt::available()) GTEST_SKIP() << "allocation counting unavailable in this build";
  Rig rig;
  ASSERT_NE(rig.entry, nullptr);
  std::string error;
  auto f = rig.make(ParamSet(*rig.entry->desc), &error);
  ASSERT_TRUE(f) << error;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Above, inside, round an edge, far away, jumping across the box, NaN:
  // every branch of evaluate, the first query from scratch among them.
  std::array<Vec3, 8> points = {Vec3(0.05, 0.05, 0.104), Vec3(0.05, 0.05, 0.097),
                                Vec3(0.102, 0.05, 0.102), Vec3(0.05, 0.05, 0.5),
                                Vec3(-0.004, 0.02, 0.03), Vec3(0.05, 0.104, 0.05),
                                Vec3(kNaN, 0, 0), Vec3(0.05, 0.05, 0.1)};
  std::array<vfix_vf_element, 2> el{};
  uint32_t active = 0;
  rt::reset();
  {
    rt::ScopedArm arm;
    for (int round = 0; round < 100; ++round)
      for (const Vec3& p : points) {
        const vfix_fixture_input in = at(p + Vec3(1e-5 * round, 0, 0), Vec3(0.01, 0, -0.01));
        active += f->evaluate(in, el.data(), 2);
      }
  }
  const rt::Counts c = rt::counts();
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_EQ(c.frees, 0u);
  EXPECT_EQ(c.locks, 0u);
  EXPECT_EQ(c.throws, 0u);
  EXPECT_EQ(active, 600u);  // all but the far point and the NaN
}

// The guide's example is the well-behaved kind (issue 21): where it does
// not apply (farther than `engage` above the held height) it returns no
// element, so first in a priority it starves nothing: the check's probe
// finds no point set where it answers everywhere.
uint32_t evaluate_instance(void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                           uint32_t capacity) noexcept {
  return static_cast<FixtureInstance*>(self)->evaluate(in, out, capacity);
}

TEST(StandoffExample, FirstInAPriorityItStarvesNothing) {
  Rig rig;
  std::string error;
  auto f = rig.make(ParamSet(*rig.entry->desc), &error);
  ASSERT_TRUE(f) << error;
  render::Composition c;
  auto last = [](void*, const vfix_fixture_input&, vfix_vf_element*, uint32_t) noexcept {
    return uint32_t{0};
  };
  c.priority({c.leaf({&*f, &evaluate_instance}, "standoff"), c.leaf({nullptr, last}, "after")});
  const auto found = probe_scene_priorities(c, rig.models, 2);
  EXPECT_TRUE(found.empty()) << found.front().message;
}

}  // namespace
