#include "explore/contact_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vfix::explore {
namespace {

TEST(ContactEstimator, BallOnAPlaneGivesTheContactPointAndNormal) {
  ContactEstimatorConfig c;
  c.probe_radius = 0.003;
  ContactEstimator e(c);
  // A ball resting on a plane tilted 30 degrees about x, pressed at 0.7 N.
  const double a = 30.0 * M_PI / 180.0;
  const Vec3 n(0, -std::sin(a), std::cos(a));
  const Vec3 centre(0.01, 0.02, 0.03);
  for (int i = 0; i < 40; ++i) e.add(i * 1e-3, centre, 0.7 * n);
  ASSERT_TRUE(e.estimate().in_contact);
  EXPECT_TRUE(e.settled());
  EXPECT_NEAR((e.estimate().normal_W - n).norm(), 0, 1e-12);
  EXPECT_NEAR((e.estimate().contact_W - (centre - 0.003 * n)).norm(), 0, 1e-12);
}

TEST(ContactEstimator, AveragesPositionOverTheSameWindowAsTheForce) {
  ContactEstimatorConfig c;
  c.width = 30;
  ContactEstimator e(c);
  // Moving at 10 mm/s along x: the point is the window's middle, 14.5 ticks back.
  for (int i = 0; i < 100; ++i) e.add(i * 1e-3, Vec3(0.01 * i * 1e-3, 0, 0), Vec3(0, 0, 1));
  EXPECT_NEAR(e.estimate().tool_W.x(), 0.01 * (99 - 14.5) * 1e-3, 1e-12);
  EXPECT_NEAR(e.estimate().t, (99 - 14.5) * 1e-3, 1e-12);
}

TEST(ContactEstimator, HysteresisHoldsContactBetweenTheThresholds) {
  ContactEstimatorConfig c;
  c.width = 1;
  c.engage_force = 0.2;
  c.release_force = 0.1;
  ContactEstimator e(c);
  e.add(0, Vec3::Zero(), Vec3(0, 0, 0.15));
  EXPECT_FALSE(e.estimate().in_contact);  // below engage
  e.add(0, Vec3::Zero(), Vec3(0, 0, 0.25));
  EXPECT_TRUE(e.estimate().in_contact);
  e.add(0, Vec3::Zero(), Vec3(0, 0, 0.15));
  EXPECT_TRUE(e.estimate().in_contact);  // above release: held
  e.add(0, Vec3::Zero(), Vec3(0, 0, 0.05));
  EXPECT_FALSE(e.estimate().in_contact);
}

TEST(ContactEstimator, SubtractsTheSensorBiasAndSkipsNonFiniteReadings) {
  ContactEstimatorConfig c;
  c.width = 4;
  c.sensor_bias = Vec3(0.3, 0, 0);
  ContactEstimator e(c);
  for (int i = 0; i < 4; ++i) e.add(i, Vec3::Zero(), Vec3(0.3, 0, 0.7));
  EXPECT_FALSE(e.add(5, Vec3::Zero(), Vec3(NAN, 0, 0)));
  EXPECT_NEAR((e.estimate().normal_W - Vec3::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR(e.estimate().force_W.z(), 0.7, 1e-12);
}

TEST(ContactEstimator, NoiseAveragesDownBySqrtWidth) {
  ContactEstimatorConfig c;
  c.width = 30;
  ContactEstimator e(c);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.005);
  double worst = 0;
  for (int i = 0; i < 3000; ++i) {
    e.add(i * 1e-3, Vec3::Zero(), Vec3(noise(rng), noise(rng), 0.7 + noise(rng)));
    if (i >= 30) worst = std::max(worst, std::acos(std::min(1.0, e.estimate().normal_W.z())));
  }
  // 0.005 N / sqrt(30) / 0.7 N = 1.3 mrad per axis; 5 sigma of the angle.
  EXPECT_LT(worst, 5 * std::sqrt(2.0) * 0.005 / std::sqrt(30.0) / 0.7);
  EXPECT_GT(worst, 0.0);
}

TEST(ContactEstimator, ValidateNamesTheBadField) {
  ContactEstimatorConfig c;
  EXPECT_STREQ(ContactEstimator::validate(c), "");
  c.width = 0;
  EXPECT_NE(std::string(ContactEstimator::validate(c)).find("width"), std::string::npos);
  c = {};
  c.release_force = 1.0;
  EXPECT_NE(std::string(ContactEstimator::validate(c)).find("release_force"), std::string::npos);
}

}  // namespace
}  // namespace vfix::explore
