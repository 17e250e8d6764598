// The engine's tick, reduced to what the sim tests need: read the master,
// evaluate a fixture, render with Algorithm 1, write servo_cf. Time is the
// tick count over the rate, never a wall clock.
#pragma once

#include "plugin_harness.hpp"
#include "render/algorithm1.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>

namespace vfix::simtest {

struct TickSample {
  double t;
  vfix_device_state state;  // as read at t
  render::RenderResult render;
};

// Ticks k = k_begin .. k_end - 1 at t = k / rate; on_tick sees every sample.
template <class OnTick>
void run_master_loop(const Device& master, const Fixture* fixture, double rate, long k_begin,
                     long k_end, OnTick&& on_tick) {
  const double max_force = master.info().max_force;
  std::array<vfix_vf_element, 4> elements{};
  for (long k = k_begin; k < k_end; ++k) {
    const double t = static_cast<double>(k) / rate;
    TickSample s{t, blank_state(), {}};
    ASSERT_EQ(master.read(t, s.state), VFIX_RW_OK) << "t = " << t;
    uint32_t n = 0;
    if (fixture != nullptr) {
      n = fixture->evaluate(s.state, t, elements.data(), static_cast<uint32_t>(elements.size()));
    }
    s.render = render::render(std::span<const vfix_vf_element>(elements.data(), n),
                              as_vec3(s.state.p_WT), as_vec3(s.state.v_WT_W), max_force);
    ASSERT_EQ(master.write(t, servo_cf(s.render.f_T_W)), VFIX_RW_OK) << "t = " << t;
    on_tick(static_cast<const TickSample&>(s));
  }
}

inline long ticks(double seconds, double rate) { return std::lround(seconds * rate); }

}  // namespace vfix::simtest
