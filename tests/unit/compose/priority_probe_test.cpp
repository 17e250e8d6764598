// The check-time probe of priorities (issue 21): a child that returns an
// element at every sampled point (inside the models' bounds and far from
// them) is reported, naming the children it starves; a child that returns
// nothing somewhere is not.
#include "render/priority_probe.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace vfix::render {
namespace {

// Returns one element within `radius` of the origin (a region), and, when
// `inert_outside`, an element with every gain zero beyond it: the issue's
// plugin. radius < 0: everywhere.
struct Region {
  double radius = 0.01;
  bool inert_outside = false;
  int calls = 0;
  static uint32_t eval(void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                       uint32_t capacity) noexcept {
    auto* r = static_cast<Region*>(self);
    ++r->calls;
    if (capacity == 0) return 0;
    const double d = Vec3(in.p_WT[0], in.p_WT[1], in.p_WT[2]).norm();
    const bool inside = r->radius < 0 || d <= r->radius;
    if (!inside && !r->inert_outside) return 0;
    vfix_vf_element e{};
    for (int i = 0; i < 9; i += 4) e.R_WC[i] = 1;
    if (inside) e.k_pos[2] = e.k_neg[2] = 200;
    out[0] = e;
    return 1;
  }
  ElementSource source() { return ElementSource{this, &Region::eval}; }
};

const Vec3 kLo(-0.02, -0.02, -0.01), kHi(0.02, 0.02, 0.01);

TEST(PriorityProbe, AChildReturningAnInertElementOutsideItsRegionIsNamed) {
  Region bad{0.01, true}, surface{-1};
  Composition c;
  c.priority({c.leaf(bad.source(), "new_fixture"), c.leaf(surface.source(), "on_surface")});
  const auto found = probe_priorities(c, kLo, kHi);
  ASSERT_EQ(found.size(), 1u);
  const PriorityProbeFinding& f = found[0];
  EXPECT_EQ(f.child, 0u);
  EXPECT_EQ(f.child_text, "new_fixture");
  EXPECT_EQ(f.starved, std::vector<std::string>{"on_surface"});
  EXPECT_EQ(f.points, 5u * 5u * 5u + 14u);
  EXPECT_GT(f.inert_points, 100u) << "outside its 10 mm: inert";
  EXPECT_LT(f.inert_points, f.points) << "inside: a spring";
  EXPECT_EQ(f.message,
            "priority(new_fixture, on_surface): 'new_fixture' returned an element at every one "
            "of 139 points probed (a grid over the models and points far from them), so "
            "'on_surface' can never render; its elements were inert (every gain and bias zero) "
            "at " + std::to_string(f.inert_points) +
                " of them. Is 'new_fixture' returning an element outside its region? A fixture "
                "that does not apply returns no element.");
  EXPECT_EQ(surface.calls, 0) << "the last child is never probed";
}

TEST(PriorityProbe, TheFixedPluginAndTheLastChildAreQuiet) {
  Region good{0.01, false}, surface{-1};
  Composition c;
  c.priority({c.leaf(good.source(), "new_fixture"), c.leaf(surface.source(), "on_surface")});
  EXPECT_TRUE(probe_priorities(c, kLo, kHi).empty());
  // A region that covers the whole bounds still ends: the far points.
  Region big{0.5, false};
  Composition c2;
  c2.priority({c2.leaf(big.source(), "big"), c2.leaf(surface.source(), "on_surface")});
  EXPECT_TRUE(probe_priorities(c2, kLo, kHi).empty());
}

TEST(PriorityProbe, NestedPrioritiesAndCompositeChildren) {
  // priority(gate(everywhere) ... ) is fine: the gate lets go far away. A
  // sum containing an everywhere-fixture is not.
  Region everywhere{-1}, other{0.01}, last{-1};
  Composition c;
  const auto gated = c.gate(c.leaf(everywhere.source(), "all"), 0.005, 0.001);
  c.priority({gated, c.leaf(last.source(), "last")});
  EXPECT_TRUE(probe_priorities(c, kLo, kHi).empty()) << "the gate's frame is at the origin";
  Composition d;
  const auto sum = d.sum({d.leaf(other.source(), "other"), d.leaf(everywhere.source(), "all")});
  const auto inner = d.priority({sum, d.leaf(last.source(), "last")});
  d.priority({d.leaf(other.source(), "other2"), inner});
  const auto found = probe_priorities(d, Vec3(1, 1, 1), Vec3(0, 0, 0));  // no models: lo > hi
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].priority_text, "priority((other + all), last)");
  EXPECT_EQ(found[0].child_text, "(other + all)");
  EXPECT_EQ(found[0].inert_points, 0u);
  EXPECT_EQ(found[0].message.find("inert"), std::string::npos) << found[0].message;
}

}  // namespace
}  // namespace vfix::render
