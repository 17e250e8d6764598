// Composition of fixtures: each operator against hand-worked element lists,
// rendered through Algorithm 1 where the force is the point.
#include "render/composition.hpp"

#include "core/check.hpp"
#include "core/rt_guard.hpp"
#include "render/algorithm1.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace vfix::render {
namespace {

// A source that returns `count` elements at `origin`, a z spring of `k`
// each, or nothing when count is 0. Tagged by its p_WC.x to tell them apart.
struct Fake {
  uint32_t count = 1;
  double x = 0;  // frame origin x (the tag)
  double k = 100;
  int calls = 0;
  static uint32_t eval(void* self, const vfix_fixture_input&, vfix_vf_element* out,
                       uint32_t capacity) noexcept {
    auto* f = static_cast<Fake*>(self);
    ++f->calls;
    uint32_t n = 0;
    for (; n < f->count && n < capacity; ++n) {
      vfix_vf_element e{};
      for (int i = 0; i < 9; i += 4) e.R_WC[i] = 1;
      e.p_WC[0] = f->x;
      e.k_pos[2] = e.k_neg[2] = f->k;
      e.b_neg[2] = 2;
      e.a_pos[2] = e.a_neg[2] = -0.5;
      out[n] = e;
    }
    return n;
  }
  ElementSource source() { return ElementSource{this, &Fake::eval}; }
};

vfix_fixture_input at(double x, double y, double z) {
  vfix_fixture_input in{};
  in.struct_size = sizeof in;
  in.p_WT[0] = x;
  in.p_WT[1] = y;
  in.p_WT[2] = z;
  for (int i = 0; i < 9; i += 4) in.R_WT[i] = 1;
  return in;
}

TEST(Composition, EmptyReturnsNothing) {
  Composition c;
  std::vector<vfix_vf_element> out(4);
  EXPECT_EQ(c.evaluate(at(0, 0, 0), out), 0u);
}

TEST(Composition, SumConcatenatesEveryChildInOrder) {
  Fake a{2, 1.0}, b{0, 2.0}, d{1, 3.0};
  Composition c;
  c.sum({c.leaf(a.source()), c.leaf(b.source()), c.leaf(d.source())});
  std::vector<vfix_vf_element> out(8);
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out), 3u);
  EXPECT_EQ(out[0].p_WC[0], 1.0);
  EXPECT_EQ(out[1].p_WC[0], 1.0);
  EXPECT_EQ(out[2].p_WC[0], 3.0);
}

TEST(Composition, SumTruncatesAtTheCapacity) {
  Fake a{3, 1.0}, b{3, 2.0};
  Composition c;
  c.sum({c.leaf(a.source()), c.leaf(b.source())});
  std::vector<vfix_vf_element> out(4);
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out), 4u);
  EXPECT_EQ(out[3].p_WC[0], 2.0);
  // b got the room that was left: one element.
}

TEST(Composition, PriorityTakesTheFirstChildWithElements) {
  Fake a{0, 1.0}, b{1, 2.0}, d{1, 3.0};
  Composition c;
  c.priority({c.leaf(a.source()), c.leaf(b.source()), c.leaf(d.source())});
  std::vector<vfix_vf_element> out(4);
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out), 1u);
  EXPECT_EQ(out[0].p_WC[0], 2.0);
  EXPECT_EQ(d.calls, 0) << "later children are not evaluated once one wins";
  a.count = 1;
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out), 1u);
  EXPECT_EQ(out[0].p_WC[0], 1.0);
  a.count = b.count = d.count = 0;
  EXPECT_EQ(c.evaluate(at(0, 0, 0), out), 0u);
}

TEST(Composition, GateEngagesWithinTheDistanceAndReleasesBeyondTheHysteresis) {
  Fake a{1, 0.0};  // frame at the origin
  Composition c;
  const auto g = c.gate(c.leaf(a.source()), 0.010, 0.002);
  std::vector<vfix_vf_element> out(2);
  EXPECT_EQ(c.evaluate(at(0, 0, 0.011), out), 0u) << "outside: not engaged";
  EXPECT_FALSE(c.gate_engaged(g));
  EXPECT_EQ(c.evaluate(at(0, 0, 0.010), out), 1u) << "at the distance: engaged";
  EXPECT_EQ(c.evaluate(at(0, 0, 0.0115), out), 1u) << "in the hysteresis band: held";
  EXPECT_EQ(c.evaluate(at(0, 0.0121, 0), out), 0u) << "beyond distance + hysteresis: released";
  EXPECT_EQ(c.evaluate(at(0, 0, 0.0115), out), 0u) << "in the band again, from outside: off";
  // Runtime change of the distance.
  EXPECT_TRUE(c.set_distance(g, 0.02));
  EXPECT_EQ(c.evaluate(at(0, 0, 0.0115), out), 1u);
  EXPECT_FALSE(c.set_distance(g, -1));
  EXPECT_FALSE(c.set_distance(g, NAN));
}

TEST(Composition, GateIgnoresANonFiniteTool) {
  Fake a{1, 0.0};
  Composition c;
  c.gate(c.leaf(a.source()), 0.010, 0.0);
  std::vector<vfix_vf_element> out(2);
  EXPECT_EQ(c.evaluate(at(NAN, 0, 0), out), 0u);
}

TEST(Composition, ScaleScalesTheRenderedForceExactly) {
  Fake a{1, 0.0, 400};
  Composition plain, half;
  plain.leaf(a.source());
  const auto s = half.scale(half.leaf(a.source()), 0.5);
  std::vector<vfix_vf_element> o1(1), o2(1);
  const Eigen::Vector3d p(0, 0, -0.003), v(0, 0, -0.01);
  ASSERT_EQ(plain.evaluate(at(p.x(), p.y(), p.z()), o1), 1u);
  ASSERT_EQ(half.evaluate(at(p.x(), p.y(), p.z()), o2), 1u);
  const Eigen::Vector3d f1 = render(o1, p, v, 100).f_T_W;
  const Eigen::Vector3d f2 = render(o2, p, v, 100).f_T_W;
  // By hand: g_z = a - k e - b v = -0.5 + 400 * 0.003 + 2 * 0.01 = 0.72 N.
  EXPECT_NEAR(f1.z(), 0.72, 1e-12);
  EXPECT_NEAR(f2.z(), 0.36, 1e-12);
  EXPECT_TRUE(half.set_factor(s, 0.0));
  ASSERT_EQ(half.evaluate(at(p.x(), p.y(), p.z()), o2), 1u);
  EXPECT_EQ(render(o2, p, v, 100).f_T_W.norm(), 0.0);
  EXPECT_FALSE(half.set_factor(s, 11));
  EXPECT_FALSE(half.set_factor(s, -0.1));
  EXPECT_FALSE(half.set_distance(s, 1.0)) << "a scale node is not a gate";
}

TEST(Composition, NestsPriorityOfGatedSums) {
  // Curve following, gated close to the curve, wins over plain surface
  // following: the DSL's typical tree.
  Fake curve{1, 0.0}, surface{1, 5.0};
  Composition c;
  const auto near_curve = c.gate(c.leaf(curve.source()), 0.004, 0.001);
  c.priority({near_curve, c.leaf(surface.source())});
  std::vector<vfix_vf_element> out(4);
  ASSERT_EQ(c.evaluate(at(0.002, 0, 0), out), 1u);
  EXPECT_EQ(out[0].p_WC[0], 0.0);
  ASSERT_EQ(c.evaluate(at(0.010, 0, 0), out), 1u);
  EXPECT_EQ(out[0].p_WC[0], 5.0);
}

TEST(Composition, RefusesBadTrees) {
  Composition c;
  EXPECT_THROW(c.leaf(ElementSource{}), std::invalid_argument);
  EXPECT_THROW(c.sum({3}), std::invalid_argument);
  Fake a;
  const auto l = c.leaf(a.source());
  EXPECT_THROW(c.gate(l, 0, 0), std::invalid_argument);
  EXPECT_THROW(c.gate(l, 0.01, -1), std::invalid_argument);
  EXPECT_THROW(c.scale(l, NAN), std::invalid_argument);
  EXPECT_THROW(c.set_root(9), std::invalid_argument);
}

TEST(Composition, ATreeDeeperThanItRendersIsRefusedWhenBuilt) {
  // A script can chain named fixtures (b = scale(a), c = scale(b), ...) as
  // deep as it likes without nesting an expression: the builder says so,
  // instead of the evaluation silently rendering nothing.
  Fake a{1, 1.0};
  Composition c;
  Composition::NodeId top = c.leaf(a.source(), "a");  // depth 1
  for (int level = 2; level <= 64; ++level) top = c.scale(top, 1.0);
  std::vector<vfix_vf_element> out(2);
  EXPECT_EQ(c.evaluate(at(0, 0, 0), out), 1u) << "64 levels render";
  try {
    c.scale(top, 1.0);
    FAIL() << "65 levels were accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "composition: node 64 would make the tree 65 levels deep; at most 64 "
                           "are allowed");
  }
  EXPECT_EQ(c.node_count(), 64u) << "the refused node is not added";
}

TEST(CompositionDeathTest, EvaluatingFromANodeItNeverMadeIsTheEnginesBug) {
  // ModeSet hands the scene node ids the builder made; any other is an
  // engine invariant broken (on the haptic thread it stops the loop, see
  // tests/unit/loop/invariant_loop_test.cpp; here it aborts).
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Fake a{1, 1.0};
  Composition c;
  c.leaf(a.source(), "a");
  std::vector<vfix_vf_element> out(2);
  EXPECT_DEATH((void)c.evaluate_from(7, at(0, 0, 0), out),
               "invariant failed at engine/render/composition.cpp:[0-9]+: id < nodes_.size\\(\\) "
               "\\(composition node 7 of 1\\)");
}

TEST(Composition, EvaluateAllocatesNothing) {
  Fake a{2, 0.0}, b{1, 1.0};
  Composition c;
  const auto g = c.gate(c.leaf(a.source()), 0.01, 0.001);
  c.scale(c.priority({g, c.sum({c.leaf(b.source())})}), 0.7);
  std::vector<vfix_vf_element> out(8);
  ASSERT_TRUE(rt::available());
  rt::reset();
  uint32_t total = 0;
  {
    rt::ScopedArm arm;
    for (int i = 0; i < 1000; ++i) total += c.evaluate(at(0.0001 * i, 0, 0), out);
  }
  EXPECT_GT(total, 0u);
  EXPECT_EQ(rt::counts().allocations, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(rt::counts().locks, 0u);
  }
}

// Leaf attribution: the stamps say which leaf wrote each element, through
// every operator, so a recorder can split the force among the fixtures.

TEST(CompositionLeaves, LeavesAreNumberedInTheOrderMadeWithTheirLabels) {
  Fake a, b;
  Composition c;
  const auto la = c.leaf(a.source(), "surface");
  const auto g = c.gate(la, 0.01, 0.0);
  const auto lb = c.leaf(b.source(), "curve");
  c.sum({g, lb});
  ASSERT_EQ(c.leaf_count(), 2u);
  EXPECT_EQ(c.leaf_label(0), "surface");
  EXPECT_EQ(c.leaf_label(1), "curve");
  EXPECT_EQ(c.leaf_label(2), "");
  EXPECT_EQ(c.leaf_node(0), la);
  EXPECT_EQ(c.leaf_node(1), lb);
}

TEST(CompositionLeaves, SumStampsEachChildsElements) {
  Fake a{2, 1.0}, b{0, 2.0}, d{1, 3.0};
  Composition c;
  c.sum({c.leaf(a.source(), "a"), c.leaf(b.source(), "b"), c.leaf(d.source(), "d")});
  std::vector<vfix_vf_element> out(8);
  std::vector<uint16_t> leaf(8, 99);
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out, leaf), 3u);
  EXPECT_EQ(leaf[0], 0u);
  EXPECT_EQ(leaf[1], 0u);
  EXPECT_EQ(leaf[2], 2u);
  EXPECT_EQ(leaf[3], 99u) << "nothing past the returned elements is written";
}

TEST(CompositionLeaves, PriorityStampsTheLeafThatWon) {
  Fake a{0, 1.0}, b{2, 2.0}, d{1, 3.0};
  Composition c;
  c.priority({c.leaf(a.source(), "a"), c.leaf(b.source(), "b"), c.leaf(d.source(), "d")});
  std::vector<vfix_vf_element> out(4);
  std::vector<uint16_t> leaf(4, 99);
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out, leaf), 2u);
  EXPECT_EQ(leaf[0], 1u);
  EXPECT_EQ(leaf[1], 1u);
  a.count = 1;
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out, leaf), 1u);
  EXPECT_EQ(leaf[0], 0u);
}

TEST(CompositionLeaves, AGateThatDropsItsChildLeavesTheOthersStampsAligned) {
  // sum(gate(a), b): with the gate off, b's elements come first and carry
  // b's stamp, not a's stale one.
  Fake a{2, 0.0}, b{1, 5.0};
  Composition c;
  const auto g = c.gate(c.leaf(a.source(), "a"), 0.004, 0.0);
  c.sum({g, c.leaf(b.source(), "b")});
  std::vector<vfix_vf_element> out(4);
  std::vector<uint16_t> leaf(4, 99);
  ASSERT_EQ(c.evaluate(at(0.002, 0, 0), out, leaf), 3u) << "engaged";
  EXPECT_EQ(leaf[0], 0u);
  EXPECT_EQ(leaf[1], 0u);
  EXPECT_EQ(leaf[2], 1u);
  ASSERT_EQ(c.evaluate(at(0.010, 0, 0), out, leaf), 1u) << "released";
  EXPECT_EQ(out[0].p_WC[0], 5.0);
  EXPECT_EQ(leaf[0], 1u);
}

TEST(CompositionLeaves, ATooShortStampArrayIsIgnored) {
  Fake a{2, 0.0};
  Composition c;
  c.leaf(a.source(), "a");
  std::vector<vfix_vf_element> out(4);
  std::vector<uint16_t> leaf(3, 99);
  ASSERT_EQ(c.evaluate(at(0, 0, 0), out, leaf), 2u);
  EXPECT_EQ(leaf[0], 99u);
}

TEST(CompositionLeaves, PerLeafForcesSumToTheTotalForALinearCase) {
  // Below saturation Algorithm 1 is a sum over elements, so the forces of
  // each leaf's elements rendered alone add up to the whole render.
  Fake a{2, 0.0, 300}, b{1, 1.0, 120}, d{1, 2.0, 50};
  Composition c;
  c.sum({c.scale(c.leaf(a.source(), "a"), 0.5), c.leaf(b.source(), "b"),
         c.gate(c.leaf(d.source(), "d"), 10.0, 0.0)});
  std::vector<vfix_vf_element> out(8);
  std::vector<uint16_t> leaf(8);
  const Eigen::Vector3d p(0.1, 0, -0.004), v(0, 0, -0.02);
  const uint32_t n = c.evaluate(at(p.x(), p.y(), p.z()), out, leaf);
  ASSERT_EQ(n, 4u);
  const Eigen::Vector3d total =
      render(std::span<const vfix_vf_element>(out.data(), n), p, v, 100).f_T_W;
  Eigen::Vector3d per[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::Zero()};
  for (uint32_t i = 0; i < n; ++i) {
    ASSERT_LT(leaf[i], 3u);
    per[leaf[i]] += element_force(out[i], p, v);
  }
  EXPECT_GT(total.norm(), 0.1);
  EXPECT_NEAR((per[0] + per[1] + per[2] - total).norm(), 0.0, 1e-12);
  // And each leaf's share is its own: a's two springs at half stiffness.
  // g_z = a - k e - b v = -0.25 + 150 * 0.004 + 1 * 0.02 = 0.37 N each.
  EXPECT_NEAR(per[0].z(), 2 * 0.5 * (-0.5) + 2 * (150 * 0.004 + 0.5 * 2 * 0.02), 1e-12);
}

TEST(CompositionLeaves, StampingAllocatesNothing) {
  Fake a{2, 0.0}, b{1, 1.0};
  Composition c;
  const auto g = c.gate(c.leaf(a.source(), "a"), 0.01, 0.001);
  c.scale(c.priority({g, c.sum({c.leaf(b.source(), "b")})}), 0.7);
  std::vector<vfix_vf_element> out(8);
  std::vector<uint16_t> leaf(8);
  ASSERT_TRUE(rt::available());
  rt::reset();
  uint32_t total = 0;
  {
    rt::ScopedArm arm;
    for (int i = 0; i < 1000; ++i) total += c.evaluate(at(0.0001 * i, 0, 0), out, leaf);
  }
  EXPECT_GT(total, 0u);
  EXPECT_EQ(rt::counts().allocations, 0u);
}

// Observed evaluations (issue 21): what each leaf returned, which child
// each priority chose, and the per-child counters the report warns from.
TEST(CompositionObserved, RecordsLeavesAndCountsPriorityChoices) {
  Fake a{0, 1.0}, b{2, 2.0}, d{1, 3.0};
  Composition c;
  const auto p =
      c.priority({c.leaf(a.source(), "a"), c.leaf(b.source(), "b"), c.leaf(d.source(), "d")});
  ASSERT_EQ(c.priority_count(), 1u);
  EXPECT_EQ(c.priority_node(0), p);
  EXPECT_EQ(c.describe(p), "priority(a, b, d)");
  std::vector<vfix_vf_element> out(4);
  std::vector<uint16_t> leaf(4);
  ASSERT_EQ(c.evaluate_observed(p, at(0, 0, 0), out, leaf), 2u);
  EXPECT_EQ(c.priority_choice(p), 1u);
  EXPECT_EQ(c.leaf_returned(0), 0u) << "asked, returned nothing";
  EXPECT_EQ(c.leaf_returned(1), 2u);
  EXPECT_EQ(c.leaf_returned(2), 0u) << "never asked: b won";
  EXPECT_EQ(d.calls, 0);
  a.count = 1;
  ASSERT_EQ(c.evaluate_observed(p, at(0, 0, 0), out, leaf), 1u);
  EXPECT_EQ(c.priority_choice(p), 0u);
  EXPECT_EQ(c.leaf_returned(1), 0u) << "last tick's record is cleared";
  a.count = b.count = d.count = 0;
  ASSERT_EQ(c.evaluate_observed(p, at(0, 0, 0), out, leaf), 0u);
  EXPECT_EQ(c.priority_choice(p), Composition::kNoChoice);
  // An unobserved evaluation (a fading mode's, a probe's) changes nothing.
  a.count = 1;
  (void)c.evaluate(at(0, 0, 0), out, leaf);
  EXPECT_EQ(c.priority_evaluations(p), 3u);
  const auto chosen = c.priority_chosen(p);
  ASSERT_EQ(chosen.size(), 3u);
  EXPECT_EQ(chosen[0], 1u);
  EXPECT_EQ(chosen[1], 1u);
  EXPECT_EQ(chosen[2], 0u);
  EXPECT_EQ(c.priority_choice(p), Composition::kNoChoice);
  c.clear_observation();
  EXPECT_EQ(c.leaf_returned(0), 0u);
  EXPECT_TRUE(c.priority_chosen(c.leaf_node(0)).empty()) << "a leaf is no priority";
}

TEST(CompositionObserved, CountsAChosenChildWhoseElementsAreInert) {
  // The failure: a fixture returning an element with every gain
  // zero wins the priority and renders nothing.
  Fake inert{1, 1.0, 0}, surface{1, 2.0};
  Composition c;
  const auto p = c.priority({c.leaf(inert.source(), "new"), c.leaf(surface.source(), "surf")});
  std::vector<vfix_vf_element> out(4);
  // Fake's element has a bias and a damper: make it inert entirely.
  struct Zero {
    static uint32_t eval(void*, const vfix_fixture_input&, vfix_vf_element* o,
                         uint32_t cap) noexcept {
      if (cap == 0) return 0;
      o[0] = vfix_vf_element{};
      for (int i = 0; i < 9; i += 4) o[0].R_WC[i] = 1;
      return 1;
    }
  };
  Composition z;
  const auto zp = z.priority({z.leaf(ElementSource{nullptr, &Zero::eval}, "new"),
                              z.leaf(surface.source(), "surf")});
  for (int i = 0; i < 5; ++i) ASSERT_EQ(z.evaluate_observed(zp, at(0, 0, 0), out), 1u);
  EXPECT_EQ(z.priority_chosen(zp)[0], 5u);
  EXPECT_EQ(z.priority_chosen_inert(zp)[0], 5u);
  EXPECT_EQ(z.priority_chosen(zp)[1], 0u);
  EXPECT_EQ(surface.calls, 0) << "starved";
  // A live element (a spring) is not inert, even with k = 0 and a bias.
  for (int i = 0; i < 3; ++i) ASSERT_EQ(c.evaluate_observed(p, at(0, 0, 0), out), 1u);
  EXPECT_EQ(c.priority_chosen(p)[0], 3u);
  EXPECT_EQ(c.priority_chosen_inert(p)[0], 0u);
  vfix_vf_element e{};
  EXPECT_TRUE(element_inert(e));
  e.deadband_pos[0] = 1;  // a deadband alone renders nothing either
  EXPECT_TRUE(element_inert(e));
  e.a_neg[2] = -0.1;
  EXPECT_FALSE(element_inert(e));
}

TEST(CompositionObserved, DescribesNestedNodes) {
  Fake a, b, d;
  Composition c;
  const auto s = c.sum({c.leaf(a.source(), "a"), c.gate(c.leaf(b.source(), "b"), 0.01, 0)});
  const auto p = c.priority({s, c.scale(c.leaf(d.source(), "d"), 0.5)});
  EXPECT_EQ(c.describe(p), "priority((a + gate(b)), scale(d))");
  EXPECT_EQ(c.leaf_index_of(c.leaf_node(2)), 2u);
  EXPECT_EQ(c.leaf_index_of(p), ~0u);
  ASSERT_EQ(c.children(p).size(), 2u);
  EXPECT_EQ(c.children(p)[0], s);
}

TEST(CompositionObserved, ObservingAllocatesNothing) {
  Fake a{2, 0.0}, b{1, 1.0};
  Composition c;
  const auto g = c.gate(c.leaf(a.source(), "a"), 0.01, 0.001);
  const auto root = c.scale(c.priority({g, c.sum({c.leaf(b.source(), "b")})}), 0.7);
  std::vector<vfix_vf_element> out(8);
  std::vector<uint16_t> leaf(8);
  ASSERT_TRUE(rt::available());
  rt::reset();
  uint32_t total = 0;
  {
    rt::ScopedArm arm;
    for (int i = 0; i < 1000; ++i)
      total += c.evaluate_observed(root, at(0.0001 * i, 0, 0), out, leaf);
  }
  EXPECT_GT(total, 0u);
  EXPECT_EQ(rt::counts().allocations, 0u);
  EXPECT_EQ(c.priority_evaluations(c.priority_node(0)), 1000u);
}

}  // namespace
}  // namespace vfix::render
