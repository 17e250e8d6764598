// The device error state, end to end: a master that faults mid-session
// (tests/plugins/fault: it says FAULT, reports operating_state FAULT, fails
// every write, stops answering, or also fails on_error), the scene sending
// zero force while it is faulted, the main thread's DeviceRecovery bringing
// it back (on_error, configure, activate; or a new instance), and the force
// ramping in again, all without restarting anything.
//
// Stepped: the test is the haptic thread and the main thread in turn, one
// tick then one poll, on loop time, so every tick is checked exactly.
// Threaded (TSan runs it): the real loop on its thread, the recovery on this
// one, as `vfix run` does.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "loop/haptic_loop.hpp"
#include "plugin/behavior_instance.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "scene/device_recovery.hpp"
#include "scene/mode_set.hpp"
#include "scene/teleop_scene.hpp"

namespace {

using namespace vfix;
using namespace vfix::plugin;

constexpr double kDt = 0.001;           // s
constexpr double kFaultAt = 0.3;        // s
constexpr double kFaultAfter = 0.1;     // s: errors or silence this long fault
constexpr double kRamp = 0.2;           // s
constexpr double kWallForce = 500 * 0.001;  // N: test_wall's 500 N/m, 1 mm deep

std::filesystem::path test_plugins() {
  const char* d = std::getenv("VFIX_TEST_PLUGIN_DIR");
  return d != nullptr ? std::filesystem::path(d) : std::filesystem::path(VFIX_TEST_PLUGIN_BUILD_DIR);
}

struct Rig {
  Registry registry;
  Host host;
  std::optional<DeviceInstance> master;
  std::optional<FixtureInstance> wall;

  explicit Rig(int mode) {
    EXPECT_TRUE(registry.load_file(test_plugins() / "fault" / "fault_device.so"));
    EXPECT_TRUE(registry.load_file(test_plugins() / "good" / "testplugin_wall.so"));
    std::string error;
    const PluginEntry* d = registry.find(VFIX_KIND_DEVICE, "fault_device");
    const PluginEntry* w = registry.find(VFIX_KIND_FIXTURE, "test_wall");
    if (d == nullptr || w == nullptr) {
      ADD_FAILURE() << "test plugins missing";
      return;
    }
    ParamSet p(*d->desc);
    EXPECT_TRUE(p.parse_assignment("mode=" + std::to_string(mode), &error)) << error;
    EXPECT_TRUE(p.parse_assignment("fault_at=" + std::to_string(kFaultAt), &error)) << error;
    master = DeviceInstance::create(*d, p, host, &error);
    EXPECT_TRUE(master) << error;
    EXPECT_TRUE(master->configure(&error)) << error;
    EXPECT_TRUE(master->activate(&error)) << error;
    wall = FixtureInstance::create(*w, ParamSet(*w->desc), host, &error);
    EXPECT_TRUE(wall) << error;
  }
  SceneOptions options() const {
    SceneOptions o;
    o.fault_after_s = kFaultAfter;
    o.recovery_ramp_s = kRamp;
    return o;
  }
  RecoveryPolicy policy() const {
    RecoveryPolicy p;
    p.first_delay_s = 0.02;
    return p;
  }
};

struct Tick {
  double t = 0;
  double force = 0;     // N, |f| commanded to the master
  uint32_t mode = 0;    // the command's
  bool faulted = false;
};

class DeviceFault : public ::testing::TestWithParam<int> {};

TEST_P(DeviceFault, ForceZeroWhileFaultedThenRecoveredWithARamp) {
  const int mode = GetParam();
  Rig rig(mode);
  ASSERT_FALSE(HasFailure());
  TeleopScene scene(*rig.master, nullptr, {&*rig.wall}, rig.options());
  std::vector<std::string> log;
  DeviceRecovery recovery({{"master", &*rig.master}}, rig.policy(),
                          [&](const std::string& line) { log.push_back(line); });
  scene.on_start();
  std::vector<Tick> ticks;
  for (uint64_t k = 0; k < 1200; ++k) {
    const TickContext ctx{k, static_cast<double>(k) * kDt, kDt};
    scene.read(ctx);
    scene.evaluate(ctx);
    scene.write(ctx);
    ticks.push_back({ctx.t, as_vec3(scene.master_command().f_T_W).norm(),
                     scene.master_command().mode, scene.faulted()});
    recovery.poll(ctx.t);  // the main thread, between two ticks
  }
  const SceneStats& s = scene.stats();

  // Before the fault: the wall's force.
  EXPECT_NEAR(ticks[100].force, kWallForce, 1e-9);
  // The fault: at once for one the device reports (0, 1, 4), after
  // kFaultAfter of errors or silence (2, 3).
  // (Silence begins once the last sample is older than the 30 ms watchdog.)
  const double detect = mode == 2   ? kFaultAt + kFaultAfter
                        : mode == 3 ? kFaultAt + 0.03 + kFaultAfter
                                    : kFaultAt;
  std::size_t first = 0, last = 0;
  for (std::size_t i = 0; i < ticks.size(); ++i)
    if (ticks[i].faulted) {
      if (first == 0) first = i;
      last = i;
    }
  ASSERT_GT(first, 0u) << "never faulted";
  EXPECT_NEAR(ticks[first].t, detect, 0.0025);
  // Faulted: zero force, and the command says so (NONE).
  for (std::size_t i = first; i <= last; ++i) {
    EXPECT_EQ(ticks[i].force, 0.0) << "t " << ticks[i].t;
    EXPECT_EQ(ticks[i].mode, VFIX_CMD_NONE) << "t " << ticks[i].t;
  }
  EXPECT_EQ(s.fault_force_max, 0.0);
  EXPECT_EQ(s.master_faults, 1u);
  EXPECT_EQ(s.recoveries, 1u);
  EXPECT_EQ(recovery.faults(), 1u);
  EXPECT_EQ(recovery.recovered(), 1u);
  EXPECT_FALSE(rig.master->faulted());
  EXPECT_EQ(rig.master->state(), DeviceState::kActive);
  // Back within the first attempt's delay and a tick.
  EXPECT_LT(ticks[last].t - ticks[first].t, 0.02 + 0.003);
  // The ramp: from (near) zero, never stepping, up to the wall's force.
  const std::size_t back = last + 1;
  EXPECT_LT(ticks[back].force, 0.1 * kWallForce);
  double step_max = 0;
  for (std::size_t i = back + 1; i < ticks.size(); ++i) {
    EXPECT_GE(ticks[i].force + 1e-12, ticks[i - 1].force) << "t " << ticks[i].t;
    step_max = std::max(step_max, ticks[i].force - ticks[i - 1].force);
  }
  EXPECT_LT(step_max, 4.0 * kWallForce * kDt / kRamp);  // a smooth ramp, no step
  EXPECT_GT(s.recovery_ramp_ticks, 150u);
  EXPECT_NEAR(ticks.back().force, kWallForce, 1e-9);
  // Reported: the fault, then the recovery.
  ASSERT_GE(log.size(), 2u);
  EXPECT_NE(log.front().find("master fault_device: faulted ("), std::string::npos) << log.front();
  EXPECT_NE(log.back().find("recovered at"), std::string::npos) << log.back();
}

std::string mode_name(const ::testing::TestParamInfo<int>& info) {
  static const char* const kNames[] = {"ReportsFault", "OperatingStateFault", "WriteErrors",
                                       "StopsAnswering", "OnErrorFailsSoItIsCreatedAnew"};
  return kNames[info.param];
}

INSTANTIATE_TEST_SUITE_P(Modes, DeviceFault, ::testing::Values(0, 1, 2, 3, 4), mode_name);

// With behaviour modes: the active mode is entered again at the recovery
// and ramps in from zero over the mode set's ramp time.
TEST(DeviceFaultModes, TheActiveModeIsEnteredAgainAndRampsIn) {
  Rig rig(0);
  ASSERT_FALSE(HasFailure());
  ASSERT_TRUE(rig.registry.load_file(test_plugins() / "multi" / "multi_plugins.so"));
  const PluginEntry* hold = rig.registry.find(VFIX_KIND_BEHAVIOR, "multi_hold");
  ASSERT_NE(hold, nullptr);
  std::string error;
  auto behavior = BehaviorInstance::create(*hold, ParamSet(*hold->desc), rig.host, &error);
  ASSERT_TRUE(behavior) << error;
  ModeSet modes(kRamp);
  ASSERT_TRUE(modes.add("hold", *behavior, &error)) << error;
  TeleopScene scene(*rig.master, nullptr, {&*rig.wall}, rig.options());
  scene.set_modes(&modes);
  DeviceRecovery recovery({{"master", &*rig.master}}, rig.policy(), nullptr);
  scene.on_start();
  std::vector<Tick> ticks;
  for (uint64_t k = 0; k < 1200; ++k) {
    const TickContext ctx{k, static_cast<double>(k) * kDt, kDt};
    scene.read(ctx);
    scene.evaluate(ctx);
    scene.write(ctx);
    ticks.push_back({ctx.t, as_vec3(scene.master_command().f_T_W).norm(),
                     scene.master_command().mode, scene.faulted()});
    recovery.poll(ctx.t);
  }
  std::size_t last = 0;
  for (std::size_t i = 0; i < ticks.size(); ++i)
    if (ticks[i].faulted) {
      EXPECT_EQ(ticks[i].force, 0.0) << "t " << ticks[i].t;
      last = i;
    }
  ASSERT_GT(last, 0u);
  EXPECT_EQ(scene.stats().recoveries, 1u);
  EXPECT_EQ(scene.stats().mode_entries, 2u);  // the start, and again at the recovery
  EXPECT_LT(ticks[last + 1].force, 0.1 * kWallForce);
  for (std::size_t i = last + 2; i < ticks.size(); ++i)
    EXPECT_GE(ticks[i].force + 1e-12, ticks[i - 1].force) << "t " << ticks[i].t;
  EXPECT_NEAR(ticks.back().force, kWallForce, 1e-9);
}

TEST(DeviceFaultCause, IsTheFirstOne) {
  Rig rig(1);
  ASSERT_FALSE(HasFailure());
  vfix_device_state s{};
  EXPECT_EQ(rig.master->read(kFaultAt, s), VFIX_RW_FAULT);
  EXPECT_EQ(rig.master->fault_cause(), plugin::DeviceFault::kOperatingState);
  rig.master->fault(plugin::DeviceFault::kLost);  // a later cause is ignored
  EXPECT_EQ(rig.master->fault_cause(), plugin::DeviceFault::kOperatingState);
  EXPECT_EQ(rig.master->faults(), 1u);
}

TEST(DeviceFaultPolicy, DisabledRecoveryKeepsTheForceZero) {
  Rig rig(0);
  ASSERT_FALSE(HasFailure());
  TeleopScene scene(*rig.master, nullptr, {&*rig.wall}, rig.options());
  RecoveryPolicy off;
  off.enabled = false;
  DeviceRecovery recovery({{"master", &*rig.master}}, off, nullptr);
  scene.on_start();
  for (uint64_t k = 0; k < 800; ++k) {
    const TickContext ctx{k, static_cast<double>(k) * kDt, kDt};
    scene.read(ctx);
    scene.evaluate(ctx);
    scene.write(ctx);
    recovery.poll(ctx.t);
  }
  EXPECT_TRUE(scene.faulted());
  EXPECT_EQ(scene.stats().recoveries, 0u);
  EXPECT_EQ(as_vec3(scene.master_command().f_T_W).norm(), 0.0);
  EXPECT_TRUE(recovery.pending());
}

// The real loop on its own thread, the recovery on this one.
class Recorder final : public TickHandler {
 public:
  explicit Recorder(TeleopScene& s, std::size_t capacity) : scene_(s) { ticks_.resize(capacity); }
  void on_start() override { scene_.on_start(); }
  void read(const TickContext& c) noexcept override { scene_.read(c); }
  void evaluate(const TickContext& c) noexcept override { scene_.evaluate(c); }
  void write(const TickContext& c) noexcept override {
    scene_.write(c);
    if (n_ < ticks_.size())
      ticks_[n_++] = {c.t, as_vec3(scene_.master_command().f_T_W).norm(),
                      scene_.master_command().mode, scene_.faulted()};
  }
  // After the loop has joined.
  std::vector<Tick> ticks() const { return {ticks_.begin(), ticks_.begin() + static_cast<long>(n_)}; }

 private:
  TeleopScene& scene_;
  std::vector<Tick> ticks_;  // preallocated: the haptic thread only writes into it
  std::size_t n_ = 0;
};

TEST(DeviceFaultThreaded, RecoveredOnTheMainThreadWhileTheLoopRuns) {
  Rig rig(1);  // operating_state FAULT, as a dVRK arm reports it
  ASSERT_FALSE(HasFailure());
  SceneOptions o = rig.options();
  o.fault_after_s = 1.0;  // a loaded machine's late ticks must not look like a fault
  TeleopScene scene(*rig.master, nullptr, {&*rig.wall}, o);
  Recorder rec(scene, 4000);
  LoopConfig c;
  c.rate_hz = 1000;
  c.seconds = 1.2;
  HapticLoop loop(c);
  DeviceRecovery recovery({{"master", &*rig.master}}, rig.policy(), nullptr);
  std::atomic<bool> done{false};
  std::thread haptic([&] {
    loop.run(rec);
    done.store(true, std::memory_order_release);
  });
  const auto start = std::chrono::steady_clock::now();
  while (!done.load(std::memory_order_acquire)) {
    recovery.poll(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the main loop's pace, not a wait
  }
  haptic.join();
  const std::vector<Tick> ticks = rec.ticks();
  ASSERT_GT(ticks.size(), 100u);
  const SceneStats& s = scene.stats();
  EXPECT_EQ(s.master_faults, 1u);
  EXPECT_EQ(recovery.faults(), 1u);
  EXPECT_EQ(s.fault_force_max, 0.0);
  uint64_t faulted = 0;
  for (const Tick& t : ticks)
    if (t.faulted) {
      ++faulted;
      EXPECT_EQ(t.force, 0.0);
      EXPECT_EQ(t.mode, VFIX_CMD_NONE);
    }
  EXPECT_GT(faulted, 0u);
  // Recovered well before the end (first attempt 20 ms after the fault at
  // 0.3 s), and the force back in full after the ramp.
  EXPECT_EQ(s.recoveries, 1u);
  EXPECT_EQ(recovery.recovered(), 1u);
  EXPECT_FALSE(rig.master->faulted());
  EXPECT_NEAR(ticks.back().force, kWallForce, 1e-9);
}

}  // namespace
