// The wall fixture through the C ABI: its element, its parameters, info.
#include "plugin_harness.hpp"
#include "render/algorithm1.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace vfix::simtest {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

vfix_device_state at(const Vec3& p, const Vec3& v = Vec3::Zero()) {
  vfix_device_state s = blank_state();
  store(p, s.p_WT);
  store(v, s.v_WT_W);
  store_identity(s.R_WT);
  return s;
}

TEST(Wall, OneElementAtTheToolsProjectionWithZGainsOnlyInside) {
  Library lib(wall_path());
  Values v(lib.descriptor());
  v.set("point", Vec3(0, 0, 0.01)).set("normal", Vec3(0, 0, 1)).set("stiffness", 800.0)
      .set("damping", 3.0);
  Fixture wall(lib, v);
  std::array<vfix_vf_element, 2> out{};
  ASSERT_EQ(wall.evaluate(at(Vec3(0.02, -0.03, 0.004)), 0.0, out.data(), 2), 1u);
  const vfix_vf_element& e = out[0];
  EXPECT_LT((as_vec3(e.p_WC) - Vec3(0.02, -0.03, 0.01)).norm(), 1e-15);
  EXPECT_LT((as_mat3(e.R_WC).col(2) - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((as_mat3(e.R_WC).transpose() * as_mat3(e.R_WC) - Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(as_mat3(e.R_WC).determinant(), 1.0, 1e-14);
  EXPECT_EQ(e.k_neg[2], 800.0);
  EXPECT_EQ(e.b_neg[2], 3.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(e.k_pos[i], 0.0);
    EXPECT_EQ(e.b_pos[i], 0.0);
    EXPECT_EQ(e.a_pos[i], 0.0);
    EXPECT_EQ(e.a_neg[i], 0.0);
    if (i < 2) {
      EXPECT_EQ(e.k_neg[i], 0.0);
    }
  }
}

TEST(Wall, RenderedForcePushesOutAlongTheNormalAndIsFreeOutside) {
  Library lib(wall_path());
  // A tilted wall: the normal (1, 0, 1) is normalised by the fixture.
  Values v(lib.descriptor());
  v.set("point", Vec3(0.1, 0, 0)).set("normal", Vec3(1, 0, 1)).set("stiffness", 1000.0)
      .set("damping", 10.0);
  Fixture wall(lib, v);
  const Vec3 n = Vec3(1, 0, 1).normalized();
  std::array<vfix_vf_element, 1> el{};
  // 2 mm inside, sliding along the wall and sinking at 1 cm/s.
  const Vec3 tangent = Vec3(0, 1, 0);
  const Vec3 p = Vec3(0.1, 0.05, 0) - 0.002 * n, vel = 0.03 * tangent - 0.01 * n;
  ASSERT_EQ(wall.evaluate(at(p, vel), 0.0, el.data(), 1), 1u);
  const Vec3 f = render::render(el, p, vel, 100.0).f_T_W;
  // K * 2 mm + b * 1 cm/s along n; no tangential force (frictionless).
  EXPECT_LT((f - (1000.0 * 0.002 + 10.0 * 0.01) * n).norm(), 1e-12) << f.transpose();
  // Outside: nothing, whatever the velocity.
  const Vec3 out = Vec3(0.1, 0, 0) + 0.003 * n;
  ASSERT_EQ(wall.evaluate(at(out, -vel), 0.0, el.data(), 1), 1u);
  EXPECT_EQ(render::render(el, out, -vel, 100.0).f_T_W.norm(), 0.0);
}

TEST(Wall, ZeroNormalOrNoRoomOrNaNToolMakesItInactive) {
  Library lib(wall_path());
  Values v(lib.descriptor());
  v.set("normal", Vec3::Zero());
  Fixture off(lib, v);
  std::array<vfix_vf_element, 1> el{};
  EXPECT_EQ(off.evaluate(at(Vec3(0, 0, -0.01)), 0.0, el.data(), 1), 0u);
  Fixture on(lib, Values(lib.descriptor()));
  EXPECT_EQ(on.evaluate(at(Vec3(0, 0, -0.01)), 0.0, el.data(), 0), 0u);
  EXPECT_EQ(on.evaluate(at(Vec3(kNaN, 0, -0.01)), 0.0, el.data(), 1), 0u);
  EXPECT_EQ(on.evaluate(at(Vec3(0, 0, -0.01)), 0.0, el.data(), 1), 1u);
}

TEST(Wall, RuntimeParametersTakeEffectAndRangesAreEnforced) {
  Library lib(wall_path());
  Fixture wall(lib, Values(lib.descriptor()));
  std::array<vfix_vf_element, 1> el{};
  ASSERT_EQ(wall.set_param("stiffness", 1234.0), 0);
  ASSERT_EQ(wall.set_param("normal", Vec3(0, 0, -1)), 0);
  ASSERT_EQ(wall.evaluate(at(Vec3(0, 0, 0.01)), 0.0, el.data(), 1), 1u);
  EXPECT_EQ(el[0].k_neg[2], 1234.0);
  EXPECT_LT((as_mat3(el[0].R_WC).col(2) + Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_NE(wall.set_param("stiffness", 5001.0), 0);
  EXPECT_NE(wall.set_param("damping", -1.0), 0);
}

TEST(Wall, InfoMatchesTheSchema) {
  Library lib(wall_path());
  Fixture wall(lib, Values(lib.descriptor()));
  vfix_fixture_info info{};
  info.struct_size = sizeof info;
  wall.api().get_info(wall.get(), &info);
  EXPECT_EQ(info.struct_size, sizeof info);
  EXPECT_EQ(info.max_elements, 1u);
  const Values v(lib.descriptor());
  EXPECT_EQ(info.max_stiffness, lib.descriptor().params[v.index("stiffness")].max);
  EXPECT_EQ(info.max_damping, lib.descriptor().params[v.index("damping")].max);
  // No bias: the wall pushes nothing on a tool at rest on its plane.
  EXPECT_EQ(info.max_force, 0.0);
  // A host that leaves struct_size 0 gets the ABI 1.0 fields only.
  vfix_fixture_info old{};
  old.max_damping = -1;
  wall.api().get_info(wall.get(), &old);
  EXPECT_EQ(old.struct_size, offsetof(vfix_fixture_info, flags));
  EXPECT_EQ(old.max_elements, 1u);
  EXPECT_EQ(old.max_damping, -1);
  EXPECT_EQ(std::string(lib.descriptor().params[v.index("stiffness")].unit), "N/m");
  EXPECT_EQ(std::string(lib.descriptor().params[v.index("damping")].unit), "N*s/m");
  EXPECT_EQ(std::string(lib.descriptor().params[v.index("point")].unit), "m");
}

}  // namespace
}  // namespace vfix::simtest
