#include "explore/contact_cloud.hpp"
#include "explore/point_grid.hpp"

#include <gtest/gtest.h>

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
  for (std::size_t i = 1; i < c.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((c[i] - c[j]).norm(), 0.001);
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
