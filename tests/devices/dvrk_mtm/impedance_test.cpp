// The osaCartesianImpedanceController law under vfix's mapping (P = -k,
// D = -b, Bias = a) is vfix's own Algorithm 1, element by element; and the
// plugin's choice between the element and the force stream.
#include "devio/cartesian_impedance.hpp"
#include "render/algorithm1.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace vfix::devio {
namespace {

vfix_vf_element random_element(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  vfix_vf_element e{};
  const Eigen::Quaterniond q = Eigen::Quaterniond(u(g), u(g), u(g), u(g)).normalized();
  store(Mat3(q.toRotationMatrix()), e.R_WC);
  store(Vec3(0.05 * u(g), 0.05 * u(g), 0.05 * u(g)), e.p_WC);
  for (int i = 0; i < 3; ++i) {
    e.k_pos[i] = 1000 * pos(g);
    e.k_neg[i] = 1000 * pos(g);
    e.b_pos[i] = 10 * pos(g);
    e.b_neg[i] = 10 * pos(g);
    e.a_pos[i] = 3 * u(g);
    e.a_neg[i] = 3 * u(g);
    // Some deadbands larger than the errors, some zero.
    e.deadband_pos[i] = pos(g) < 0.3 ? 0.0 : 0.02 * pos(g);
    e.deadband_neg[i] = pos(g) < 0.3 ? 0.0 : 0.02 * pos(g);
  }
  return e;
}

TEST(CartesianImpedance, EqualsAlgorithm1OnRandomElements) {
  std::mt19937_64 g(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const vfix_vf_element e = random_element(g);
    const Vec3 p(0.05 * u(g), 0.05 * u(g), 0.05 * u(g));
    const Vec3 v(0.3 * u(g), 0.3 * u(g), 0.3 * u(g));
    const Vec3 f_dvrk = impedance_force(impedance_from_element(e), p, v);
    const Vec3 f_vfix = render::element_force(e, p, v);
    const double err = (f_dvrk - f_vfix).norm();
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-9 * (1.0 + f_vfix.norm())) << "case " << n;
  }
  RecordProperty("worst_newtons", std::to_string(worst));
}

TEST(CartesianImpedance, OnTheBoundaryTheNegativeHalfAppliesAsInAlgorithm1) {
  vfix_vf_element e{};
  store_identity(e.R_WC);
  e.a_pos[2] = 1.0;
  e.a_neg[2] = -2.0;
  const Vec3 f = impedance_force(impedance_from_element(e), Vec3::Zero(), Vec3::Zero());
  EXPECT_DOUBLE_EQ(f.z(), -2.0);
  EXPECT_DOUBLE_EQ(render::element_force(e, Vec3::Zero(), Vec3::Zero()).z(), -2.0);
}

TEST(CartesianImpedance, ZeroAndConstantForce) {
  EXPECT_EQ(impedance_force(zero_impedance(), Vec3(1, 2, 3), Vec3(4, 5, 6)), Vec3::Zero());
  const Vec3 f(1.5, -2, 0.25);
  EXPECT_TRUE(impedance_force(constant_force(f), Vec3(0.1, -0.3, 2), Vec3(3, 0, 1)).isApprox(f));
  CartesianImpedance bad;
  bad.PositionNegative.D[0] = std::nan("");
  EXPECT_EQ(impedance_force(bad, Vec3::Zero(), Vec3::Zero()), Vec3::Zero());
  EXPECT_FALSE(impedance_finite(bad));
}

vfix_device_command command(uint32_t mode, uint32_t flags, uint32_t count, const Vec3& f) {
  vfix_device_command c{};
  c.struct_size = sizeof c;
  c.mode = mode;
  c.ci_flags = flags;
  c.ci_count = count;
  store(f, c.f_T_W);
  for (uint32_t i = 0; i < VFIX_MAX_CI_ELEMENTS; ++i) store_identity(c.ci[i].R_WC);
  return c;
}

TEST(ChooseImpedance, ExactOnlyForOneExactElementWithinTheHeadroom) {
  vfix_device_command c = command(VFIX_CMD_SERVO_CI, VFIX_CI_EXACT, 1, Vec3(0, 0, 1));
  c.ci[0].k_neg[2] = 100;  // a floor at z = 0 under a tool at z = -0.01: 1 N up
  const Vec3 p(0, 0, -0.01);
  CiChoice ch = choose_impedance(c, p, Vec3::Zero(), 5.0, 0.8);
  EXPECT_EQ(ch.kind, CiKind::kExact);
  EXPECT_FALSE(ch.fallback);
  EXPECT_NEAR(ch.predicted, 1.0, 1e-12);
  EXPECT_TRUE(ch.ci == impedance_from_element(c.ci[0]));
  // Deeper: 4.5 N > 0.8 * 5 N: the saturated force stream.
  c.f_T_W[2] = 4.5;
  ch = choose_impedance(c, Vec3(0, 0, -0.045), Vec3::Zero(), 5.0, 0.8);
  EXPECT_EQ(ch.kind, CiKind::kStream);
  EXPECT_TRUE(ch.fallback);
  EXPECT_TRUE(ch.ci == constant_force(Vec3(0, 0, 4.5)));
  // Two elements, or no EXACT flag: the stream.
  c = command(VFIX_CMD_SERVO_CI, VFIX_CI_EXACT, 2, Vec3(30, 0, 0));
  ch = choose_impedance(c, Vec3::Zero(), Vec3::Zero(), 5.0, 0.8);
  EXPECT_EQ(ch.kind, CiKind::kStream);
  EXPECT_TRUE(ch.ci == constant_force(Vec3(5, 0, 0)));  // saturated
  c = command(VFIX_CMD_SERVO_CI, 0, 1, Vec3(1, 0, 0));
  EXPECT_TRUE(choose_impedance(c, Vec3::Zero(), Vec3::Zero(), 5.0, 0.8).fallback);
  // Exact with nothing: zero, not a fallback.
  c = command(VFIX_CMD_SERVO_CI, VFIX_CI_EXACT, 0, Vec3::Zero());
  ch = choose_impedance(c, Vec3::Zero(), Vec3::Zero(), 5.0, 0.8);
  EXPECT_EQ(ch.kind, CiKind::kZero);
  EXPECT_FALSE(ch.fallback);
}

TEST(ChooseImpedance, ServoCfNoneAndRefusals) {
  CiChoice ch = choose_impedance(command(VFIX_CMD_SERVO_CF, 0, 0, Vec3(0, 3, 4)), Vec3::Zero(),
                                 Vec3::Zero(), 2.5, 0.8);
  EXPECT_EQ(ch.kind, CiKind::kStream);
  EXPECT_FALSE(ch.fallback);
  EXPECT_TRUE(impedance_force(ch.ci, Vec3::Zero(), Vec3::Zero()).isApprox(Vec3(0, 1.5, 2)));
  ch = choose_impedance(command(VFIX_CMD_NONE, 0, 0, Vec3(1, 1, 1)), Vec3::Zero(), Vec3::Zero(), 5, 0.8);
  EXPECT_EQ(ch.kind, CiKind::kZero);
  EXPECT_TRUE(ch.ci == zero_impedance());
  ch = choose_impedance(command(VFIX_CMD_SERVO_CP, 0, 0, Vec3::Zero()), Vec3::Zero(), Vec3::Zero(), 5, 0.8);
  EXPECT_TRUE(ch.refused);
  EXPECT_TRUE(ch.ci == zero_impedance());
  ch = choose_impedance(command(VFIX_CMD_SERVO_CF, 0, 0, Vec3(std::nan(""), 0, 0)), Vec3::Zero(),
                        Vec3::Zero(), 5, 0.8);
  EXPECT_TRUE(ch.refused);
  EXPECT_TRUE(ch.ci == zero_impedance());
}

}  // namespace
}  // namespace vfix::devio
