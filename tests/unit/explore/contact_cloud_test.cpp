#include "explore/contact_cloud.hpp"
#include "explore/point_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vfix::explore {
namespace {

TEST(ContactCloud, KeepsContactsOnlyAndThinsToTheSpacing) {
  std::vector<ExplorationSample> s;
  for (int i = 0; i < 1000; ++i) {
    ExplorationSample x;
    x.in_contact = i % 10 != 0;  // every tenth out of contact
    x.contact_W = Vec3(i * 1e-5, 0, 0);  // 10 um apart: 10 mm in all
    s.push_back(x);
  }
  const std::vector<Vec3> c = contact_cloud(s, 0.001);
  ASSERT_GE(c.size(), 9u);
  ASSERT_LE(c.size(), 11u);
  // Local means of the contacts around seeds 1 mm apart: about 1 mm apart
  // themselves, on the line, and never from the samples out of contact
  // (which would not change a mean on a line: test the count instead).
  for (std::size_t i = 1; i < c.size(); ++i) EXPECT_GE((c[i] - c[i - 1]).norm(), 0.0007);
  for (const Vec3& p : c) EXPECT_NEAR(p.y(), 0.0, 1e-15);
  std::vector<ExplorationSample> none(s);
  for (auto& x : none) x.in_contact = false;
  EXPECT_TRUE(contact_cloud(none, 0.001).empty());
}

TEST(ContactCloud, AveragesTheNoiseOfAPass) {
  std::vector<ExplorationSample> s;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 1e-4);
  for (int i = 0; i < 10000; ++i) {
    ExplorationSample x;
    x.in_contact = true;
    x.contact_W = Vec3(i * 1e-6, 0, noise(rng));  // 10 mm, 0.1 mm of white noise in z
    s.push_back(x);
  }
  double sum2 = 0;
  const std::vector<Vec3> c = contact_cloud(s, 0.001);
  for (const Vec3& p : c) sum2 += p.z() * p.z();
  // A single pick per point keeps the 0.1 mm; a mean of its ~1000 readings
  // (the seeds themselves are noisy picks, which shifts who belongs to
  // whom) keeps well under a third of it.
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(c.size())), 3e-5);
}

TEST(ContactCloud, ReestimateAppliesANewProbeRadius) {
  std::vector<ExplorationSample> s(50);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i].t = static_cast<double>(i) * 1e-3;
    s[i].tool_W = Vec3(0, 0, 0.01);
    s[i].force_W = Vec3(0, 0, 0.7);
  }
  ContactEstimatorConfig c;
  c.probe_radius = 0.002;
  const auto r = reestimate(s, c);
  EXPECT_FALSE(r[5].in_contact);  // the window is not full yet
  ASSERT_TRUE(r.back().in_contact);
  EXPECT_NEAR(r.back().contact_W.z(), 0.008, 1e-12);
}

TEST(PointGrid, AnswersWithinTheCellRadius) {
  PointGrid g(0.001);
  g.insert(Vec3(0, 0, 0));
  EXPECT_TRUE(g.any_within(Vec3(0.0009, 0, 0)));
  EXPECT_FALSE(g.any_within(Vec3(0.0011, 0, 0)));
  EXPECT_FALSE(g.any_within(Vec3(-0.0007, -0.0007, -0.0007)));  // 1.2 mm away
  EXPECT_THROW(PointGrid(0), std::invalid_argument);
}

}  // namespace
}  // namespace vfix::explore
