// The parameters several behaviours share, declared once: the master-slave
// map (scale, offset, anchor, clutch) and the surface-normal source (model,
// approach direction, the paper's 30-sample force filter, contact force).
// A plugin's schema is concat(map_params(), normal_params(), its own...).
#pragma once

#include "common/surface_normal.hpp"
#include "common/teleop_map.hpp"

#include <vfix/sdk.hpp>

#include <array>
#include <cstddef>

namespace vfix::behaviors {

template <std::size_t A, std::size_t B>
constexpr std::array<vfix_param_desc, A + B> concat(const std::array<vfix_param_desc, A>& a,
                                                    const std::array<vfix_param_desc, B>& b) {
  std::array<vfix_param_desc, A + B> out{};
  for (std::size_t i = 0; i < A; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < B; ++i) out[A + i] = b[i];
  return out;
}

constexpr auto map_params() {
  return sdk::schema(
      // Motion scaling is fixed per mode: changing it under the hand would
      // move the slave's target at once.
      sdk::real("scale", "", 1, 0.05, 5, "Slave motion per unit of master motion.", 0),
      sdk::vec3("offset", "m", 0, 0, 0, -1, 1,
                "Slave target minus scaled master position (frames registered to W).", 0),
      sdk::boolean("anchor", false,
                   "Start from where the slave is: the offset maps the master onto the slave "
                   "on entering the mode.",
                   0),
      sdk::integer("clutch_button", -1, -1, 31,
                   "Master button that holds the slave while pressed (-1: no clutch)."));
}

constexpr auto normal_params() {
  return sdk::schema(
      sdk::model("surface", "", "Model whose normal is used before contact (\"\": none)."),
      sdk::vec3("approach", "", 0, 0, -1, -1, 1,
                "Direction the probe moves to find the surface, when no better normal is known.",
                0),
      // The paper's section 3.1: a 30-sample moving average at 1 kHz.
      sdk::integer("filter_width", 30, 1, 256, "Samples of the force's moving average."),
      sdk::real("contact_force", "N", 0.2, 0.01, 2,
                "Filtered force above which the probe is in contact (released at half).", 0));
}

// Reads the shared parameters of a plugin T (whose kParams holds them).
template <class T>
void load_map(const sdk::Params& p, TeleopMap& map) {
  map.configure(p.number(sdk::index_of(T::kParams, "scale")),
                p.vector(sdk::index_of(T::kParams, "offset")));
}

template <class T>
void load_normal(const vfix_host* host, const sdk::Params& p, SurfaceNormal& normal) {
  normal.bind(host, p.string(sdk::index_of(T::kParams, "surface")));
  SurfaceNormalParams q;
  q.filter_width = static_cast<uint32_t>(p.number(sdk::index_of(T::kParams, "filter_width")));
  q.engage_force = p.number(sdk::index_of(T::kParams, "contact_force"));
  q.release_force = 0.5 * q.engage_force;
  q.approach_W = p.vector(sdk::index_of(T::kParams, "approach"));
  normal.configure(q);
}

template <class T>
bool anchor(const sdk::Params& p) {
  return p.number(sdk::index_of(T::kParams, "anchor")) != 0;
}

template <class T>
int clutch_button(const sdk::Params& p) {
  return static_cast<int>(p.number(sdk::index_of(T::kParams, "clutch_button")));
}

}  // namespace vfix::behaviors
