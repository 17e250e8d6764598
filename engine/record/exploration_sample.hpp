// One tick of a force-controlled exploration scan, as the haptic thread
// hands it to the recorder. Plain arrays rather than Eigen types: the SPSC
// ring copies samples between threads with plain assignment and requires a
// trivially copyable type, which Eigen's matrices (user-provided copy
// constructors) are not. SI units, world frame W.
#pragma once

#include <array>
#include <type_traits>

#include <vfix/frames.hpp>

namespace vfix::record {

struct ExplorationSample {
  double t = 0;                                       // s, the engine's monotonic clock
  std::array<double, 3> tool_position_W{};            // m
  std::array<double, 4> tool_orientation_W{0, 0, 0, 1};  // unit quaternion x, y, z, w (ROS order)
  std::array<double, 3> contact_W{};                  // m; meaningful only when in_contact
  std::array<double, 3> normal_W{};                   // unit; meaningful only when in_contact
  std::array<double, 3> force_W{};                    // N, as the sensor reads it (measured_cf: the environment on the tool)
  bool in_contact = false;
};

static_assert(std::is_trivially_copyable_v<ExplorationSample>);
static_assert(std::is_standard_layout_v<ExplorationSample>);

// [any] Conversions for the code that fills a sample from Eigen state.
inline std::array<double, 3> to_array(const Vec3& v) noexcept { return {v.x(), v.y(), v.z()}; }
inline std::array<double, 4> to_array(const Eigen::Quaterniond& q) noexcept {
  return {q.x(), q.y(), q.z(), q.w()};
}
inline Vec3 to_vec3(const std::array<double, 3>& a) noexcept { return Vec3(a[0], a[1], a[2]); }
inline Eigen::Quaterniond to_quat(const std::array<double, 4>& a) noexcept {
  return Eigen::Quaterniond(a[3], a[0], a[1], a[2]);  // Eigen's constructor takes w first
}

}  // namespace vfix::record
