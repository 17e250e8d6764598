// The behaviours' shared pieces: the paper's contact-normal filter, the
// master-slave map and its clutch, the raster pattern.
#include "common/contact_normal.hpp"
#include "common/raster.hpp"
#include "common/teleop_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vfix::behaviors {
namespace {

TEST(ContactNormal, AveragesThirtySamplesAndFindsTheNormal) {
  ContactNormal c;
  c.configure(30, 0.2, 0.1);
  const Vec3 n = Vec3(0.2, -0.1, 1.0).normalized();
  // Alternating noise across the normal cancels in the mean.
  for (int i = 0; i < 30; ++i) c.add(0.7 * n + (i % 2 ? 0.05 : -0.05) * Vec3::UnitX());
  EXPECT_TRUE(c.in_contact());
  EXPECT_LT((c.normal() - n).norm(), 1e-12);
  EXPECT_NEAR(c.mean_force().norm(), 0.7, 1e-12);
}

TEST(ContactNormal, ForgetsSamplesOlderThanTheWidth) {
  ContactNormal c;
  c.configure(30, 0.2, 0.1);
  for (int i = 0; i < 30; ++i) c.add(Vec3(0, 0, 5));
  for (int i = 0; i < 30; ++i) c.add(Vec3(0, 1, 0));
  EXPECT_LT((c.mean_force() - Vec3(0, 1, 0)).norm(), 1e-12);
}

TEST(ContactNormal, HasHysteresisAndSkipsNonFiniteReadings) {
  ContactNormal c;
  c.configure(1, 0.2, 0.1);
  c.add(Vec3(0, 0, 0.15));
  EXPECT_FALSE(c.in_contact());  // below engage
  c.add(Vec3(0, 0, 0.25));
  EXPECT_TRUE(c.in_contact());
  c.add(Vec3(0, 0, 0.15));
  EXPECT_TRUE(c.in_contact());  // above release
  c.add(Vec3(0, 0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(c.in_contact());
  EXPECT_TRUE(c.mean_force().allFinite());
  c.add(Vec3(0, 0, 0.05));
  EXPECT_FALSE(c.in_contact());
}

TEST(ContactNormal, RunningSumDoesNotDriftOverManyLaps) {
  ContactNormal c;
  c.configure(30, 0.2, 0.1);
  for (int i = 0; i < 100000; ++i) c.add(Vec3(1e3 * std::sin(i), 0.3, 1e-3 * i));
  for (int i = 0; i < 30; ++i) c.add(Vec3(0, 0, 1));
  EXPECT_LT((c.mean_force() - Vec3(0, 0, 1)).norm(), 1e-9);
}

TEST(TeleopMap, ScalesAndOffsets) {
  TeleopMap m;
  m.configure(0.5, Vec3(0.01, 0, 0));
  m.enter(Vec3::Zero(), Vec3(9, 9, 9), false);
  EXPECT_LT((m.target(Vec3(0.02, 0.04, 0), false) - Vec3(0.02, 0.02, 0)).norm(), 1e-15);
  EXPECT_LT((m.velocity(Vec3(0.1, 0, 0)) - Vec3(0.05, 0, 0)).norm(), 1e-15);
}

TEST(TeleopMap, AnchorStartsFromTheSlave) {
  TeleopMap m;
  m.configure(2.0, Vec3::Zero());
  m.enter(Vec3(0.01, 0, 0), Vec3(0.1, 0.2, 0.3), true);
  EXPECT_LT((m.target(Vec3(0.01, 0, 0), false) - Vec3(0.1, 0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT((m.target(Vec3(0.02, 0, 0), false) - Vec3(0.12, 0.2, 0.3)).norm(), 1e-15);
}

TEST(TeleopMap, ClutchHoldsAndResumesWithoutAJump) {
  TeleopMap m;
  m.configure(1.0, Vec3::Zero());
  m.enter(Vec3::Zero(), Vec3::Zero(), false);
  const Vec3 before = m.target(Vec3(0.01, 0, 0), false);
  // Clutched: the master moves 5 cm, the target stays.
  EXPECT_LT((m.target(Vec3(0.06, 0, 0), true) - before).norm(), 1e-15);
  EXPECT_TRUE(m.clutched());
  EXPECT_EQ(m.velocity(Vec3(1, 0, 0)), Vec3::Zero());
  // Released: continues from where it stopped, then follows increments.
  EXPECT_LT((m.target(Vec3(0.06, 0, 0), false) - before).norm(), 1e-15);
  EXPECT_LT((m.target(Vec3(0.07, 0, 0), false) - (before + Vec3(0.01, 0, 0))).norm(), 1e-15);
}

TEST(TeleopMap, ButtonBits) {
  EXPECT_TRUE(button_pressed(0b100, 2));
  EXPECT_FALSE(button_pressed(0b100, 1));
  EXPECT_FALSE(button_pressed(~0u, -1));
  EXPECT_FALSE(button_pressed(~0u, 32));
}

TEST(Raster, BoustrophedonByArcLength) {
  Raster r;
  r.configure(Vec3(0.01, 0.02, 0.5), 0.02, 0.004, 0.002);
  ASSERT_EQ(r.lines(), 3u);
  EXPECT_NEAR(r.length(), 3 * 0.02 + 2 * 0.002, 1e-15);
  EXPECT_LT((r.point(0) - Vec3(0.01, 0.02, 0)).norm(), 1e-15);
  EXPECT_LT((r.point(0.01) - Vec3(0.02, 0.02, 0)).norm(), 1e-15);
  EXPECT_LT((r.tangent(0.01) - Vec3::UnitX()).norm(), 1e-15);
  // The step up, then the second line backwards.
  EXPECT_LT((r.point(0.021) - Vec3(0.03, 0.021, 0)).norm(), 1e-15);
  EXPECT_LT((r.tangent(0.021) - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((r.point(0.032) - Vec3(0.02, 0.022, 0)).norm(), 1e-15);
  EXPECT_LT((r.tangent(0.032) + Vec3::UnitX()).norm(), 1e-15);
  // The end, and clamping beyond it.
  EXPECT_LT((r.point(r.length()) - Vec3(0.03, 0.024, 0)).norm(), 1e-12);
  EXPECT_LT((r.point(1.0) - r.point(r.length())).norm(), 1e-15);
  EXPECT_LT((r.point(-1.0) - r.point(0)).norm(), 1e-15);
}

TEST(Raster, IsContinuousAndUnitSpeed) {
  Raster r;
  r.configure(Vec3::Zero(), 0.013, 0.0071, 0.0015);
  const double ds = 1e-5;
  for (double s = 0; s + ds <= r.length(); s += ds) {
    const double step = (r.point(s + ds) - r.point(s)).norm();
    ASSERT_LE(step, ds * (1 + 1e-9)) << "at s = " << s;
    ASSERT_NEAR(r.tangent(s).norm(), 1.0, 1e-15);
  }
}

TEST(Raster, DegenerateSizesAreSafe) {
  Raster r;
  r.configure(Vec3::Zero(), 0.0, 0.0, 0.002);
  EXPECT_EQ(r.lines(), 1u);
  EXPECT_EQ(r.length(), 0.0);
  EXPECT_TRUE(r.point(0.1).allFinite());
  r.configure(Vec3::Zero(), std::nan(""), -1, 0);
  EXPECT_TRUE(r.point(0.1).allFinite());
  EXPECT_TRUE(std::isfinite(r.length()));
}

}  // namespace
}  // namespace vfix::behaviors
