#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"

#include "handmade.hpp"  // tests/plugins/broken: a valid hand-built descriptor
#include "support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>

namespace vfix::plugin {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

class InstanceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.scan_directory(test::good_dir());
    ASSERT_THAT(registry_.refusals(), IsEmpty());
    wall_ = registry_.find(VFIX_KIND_FIXTURE, "test_wall");
    device_ = registry_.find(VFIX_KIND_DEVICE, "test_device");
    ASSERT_NE(wall_, nullptr);
    ASSERT_NE(device_, nullptr);
  }

  std::vector<std::string> log() {
    std::vector<std::string> lines;
    host_.drain([&](int32_t, std::string_view t) { lines.emplace_back(t); });
    return lines;
  }

  std::optional<FixtureInstance> make_wall(const ParamSet& params) {
    std::optional<FixtureInstance> f = FixtureInstance::create(*wall_, params, host_, &error_);
    EXPECT_TRUE(f) << error_;
    return f;
  }

  std::optional<DeviceInstance> make_device(const ParamSet& params) {
    std::optional<DeviceInstance> d = DeviceInstance::create(*device_, params, host_, &error_);
    EXPECT_TRUE(d) << error_;
    return d;
  }

  static vfix_fixture_input at_height(double z) {
    vfix_fixture_input in{};
    in.struct_size = sizeof in;
    in.p_WT[0] = 0.1;
    in.p_WT[2] = z;
    return in;
  }

  static vfix_device_command force(double fz) {
    vfix_device_command c{};
    c.struct_size = sizeof c;
    c.mode = VFIX_CMD_SERVO_CF;
    c.f_T_W[2] = fz;
    return c;
  }

  Host host_;
  Registry registry_;
  const PluginEntry* wall_ = nullptr;
  const PluginEntry* device_ = nullptr;
  std::string error_;
};

TEST_F(InstanceTest, FixtureCreateEvaluateDestroy) {
  {
    std::optional<FixtureInstance> wall = make_wall(ParamSet(*wall_->desc));
    ASSERT_TRUE(wall);
    EXPECT_EQ(wall->name(), "test_wall");
    EXPECT_THAT(log(), ElementsAre("test_wall 'wall': create"));

    vfix_vf_element out[4]{};
    ASSERT_EQ(wall->evaluate(at_height(-0.01), out, 4), 1u);
    EXPECT_EQ(out[0].k_neg[2], 500);
    EXPECT_EQ(out[0].p_WC[0], 0.1);
    EXPECT_EQ(out[0].p_WC[2], 0.0);
    EXPECT_EQ(wall->evaluate(at_height(0.01), out, 4), 0u);
    EXPECT_EQ(wall->evaluate(at_height(-0.01), out, 0), 0u);

    const vfix_fixture_info info = wall->info();
    EXPECT_EQ(info.struct_size, sizeof info);
    EXPECT_EQ(info.max_elements, 1u);
    EXPECT_EQ(info.max_stiffness, 500);
  }
  EXPECT_THAT(log(), ElementsAre("test_wall 'wall': destroy"));
}

TEST_F(InstanceTest, FixtureGetsTheGivenParameters) {
  ParamSet params(*wall_->desc);
  ASSERT_TRUE(params.parse_assignment("stiffness=1.2 N/mm", &error_)) << error_;
  ASSERT_TRUE(params.parse_assignment("height=5 cm", &error_)) << error_;
  ASSERT_TRUE(params.parse_assignment("label=left", &error_)) << error_;
  std::optional<FixtureInstance> wall = make_wall(params);
  ASSERT_TRUE(wall);
  vfix_vf_element out[1]{};
  ASSERT_EQ(wall->evaluate(at_height(0.0), out, 1), 1u);
  EXPECT_EQ(out[0].k_neg[2], 1200);
  EXPECT_DOUBLE_EQ(out[0].p_WC[2], 0.05);
  EXPECT_THAT(log(), ElementsAre("test_wall 'left': create"));
}

TEST_F(InstanceTest, FixtureRuntimeParameters) {
  std::optional<FixtureInstance> wall = make_wall(ParamSet(*wall_->desc));
  ASSERT_TRUE(wall);
  ASSERT_TRUE(wall->set_param("stiffness=0.8 N/mm", &error_)) << error_;
  vfix_vf_element out[1]{};
  ASSERT_EQ(wall->evaluate(at_height(-0.01), out, 1), 1u);
  EXPECT_EQ(out[0].k_neg[2], 800);
  EXPECT_EQ(wall->params().value(0).number, 800);

  ASSERT_TRUE(wall->set_param("damping", 3.0, &error_)) << error_;
  ASSERT_EQ(wall->evaluate(at_height(-0.01), out, 1), 1u);
  EXPECT_EQ(out[0].b_neg[2], 3);

  EXPECT_FALSE(wall->set_param("test_wall.stiffness=9000", &error_));
  EXPECT_EQ(error_, "test_wall.stiffness: 9000 N/m is outside [0, 5000] N/m");
  EXPECT_FALSE(wall->set_param("height=0.1", &error_));
  EXPECT_EQ(error_,
            "test_wall.height cannot change while the plugin runs (it is not flagged runtime)");
  EXPECT_FALSE(wall->set_param("stifness", 1.0, &error_));
  EXPECT_EQ(error_, "test_wall: no parameter 'stifness' (did you mean 'stiffness'?)");
  // Refusals leave both the plugin and the stored values as they were.
  EXPECT_EQ(wall->params().value(0).number, 800);
  ASSERT_EQ(wall->evaluate(at_height(-0.01), out, 1), 1u);
  EXPECT_EQ(out[0].k_neg[2], 800);
}

TEST_F(InstanceTest, EvaluateDoesNotAllocate) {
  std::optional<FixtureInstance> wall = make_wall(ParamSet(*wall_->desc));
  ASSERT_TRUE(wall);
  vfix_vf_element out[1]{};
  const vfix_fixture_input in = at_height(-0.01);
  test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) wall->evaluate(in, out, 1);
  EXPECT_EQ(counter.count(), 0);
}

TEST_F(InstanceTest, CreateRefusals) {
  EXPECT_FALSE(FixtureInstance::create(*device_, ParamSet(*device_->desc), host_, &error_));
  EXPECT_EQ(error_, "'test_device' is a device plugin, not a fixture");
  EXPECT_FALSE(DeviceInstance::create(*wall_, ParamSet(*wall_->desc), host_, &error_));
  EXPECT_EQ(error_, "'test_wall' is a fixture plugin, not a device");
  EXPECT_FALSE(FixtureInstance::create(*wall_, ParamSet(*device_->desc), host_, &error_));
  EXPECT_EQ(error_, "parameters of 'test_device' cannot create 'test_wall'");

  ParamSet failing(*device_->desc);
  ASSERT_TRUE(failing.parse_assignment("fail_create=true", &error_));
  EXPECT_FALSE(DeviceInstance::create(*device_, failing, host_, &error_));
  EXPECT_EQ(error_, "device 'test_device' could not be created: fail_create is set");
  EXPECT_THAT(log(), IsEmpty());
}

TEST_F(InstanceTest, DeviceLifecycleInOrder) {
  {
    std::optional<DeviceInstance> dev = make_device(ParamSet(*device_->desc));
    ASSERT_TRUE(dev);
    vfix_device_state s{};
    EXPECT_EQ(dev->state(), DeviceState::kUnconfigured);
    EXPECT_EQ(dev->read(0.0, s), VFIX_RW_ERROR);
    EXPECT_EQ(dev->write(0.0, force(1)), VFIX_RW_ERROR);
    EXPECT_FALSE(dev->activate(&error_));
    EXPECT_EQ(error_,
              "device 'test_device': activate needs the inactive state, but it is unconfigured");
    EXPECT_FALSE(dev->deactivate(&error_));
    EXPECT_EQ(error_,
              "device 'test_device': deactivate needs the active state, but it is unconfigured");

    ASSERT_TRUE(dev->configure(&error_)) << error_;
    EXPECT_EQ(dev->state(), DeviceState::kInactive);
    EXPECT_EQ(dev->read(0.5, s), VFIX_RW_OK);  // states readable, no commands
    EXPECT_EQ(s.struct_size, sizeof s);
    EXPECT_EQ(s.t_sample, 0.5);
    EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_DISABLED));
    EXPECT_EQ(dev->write(0.5, force(1)), VFIX_RW_ERROR);
    EXPECT_FALSE(dev->configure(&error_));
    EXPECT_EQ(error_,
              "device 'test_device': configure needs the unconfigured state, but it is inactive");

    ASSERT_TRUE(dev->activate(&error_)) << error_;
    EXPECT_EQ(dev->state(), DeviceState::kActive);
    EXPECT_EQ(dev->write(1.0, force(3)), VFIX_RW_OK);
    EXPECT_EQ(dev->read(1.0, s), VFIX_RW_OK);
    EXPECT_EQ(s.f_T_W[2], 3);
    EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_ENABLED));
    EXPECT_FALSE(dev->deactivate_requested());

    // Too much force: the device asks to leave the active state; the main
    // thread does it.
    EXPECT_EQ(dev->write(1.1, force(20)), VFIX_RW_DEACTIVATE);
    EXPECT_TRUE(dev->deactivate_requested());
    ASSERT_TRUE(dev->deactivate(&error_)) << error_;
    EXPECT_EQ(dev->state(), DeviceState::kInactive);
    EXPECT_EQ(dev->write(1.2, force(1)), VFIX_RW_ERROR);

    ASSERT_TRUE(dev->activate(&error_)) << error_;  // and back
    EXPECT_FALSE(dev->deactivate_requested());
    ASSERT_TRUE(dev->deactivate(&error_)) << error_;

    const vfix_device_info info = dev->info();
    EXPECT_EQ(info.role, static_cast<uint32_t>(VFIX_ROLE_MASTER));
    EXPECT_EQ(info.max_force, 10);
  }
  EXPECT_THAT(log(), ElementsAre("test_device: create", "test_device: configure",
                                 "test_device: activate", "test_device: deactivate",
                                 "test_device: activate", "test_device: deactivate",
                                 "test_device: destroy (force 0 N)"));
}

TEST_F(InstanceTest, DestroyingAnActiveDeviceDeactivatesItFirst) {
  {
    std::optional<DeviceInstance> dev = make_device(ParamSet(*device_->desc));
    ASSERT_TRUE(dev);
    ASSERT_TRUE(dev->configure(&error_)) << error_;
    ASSERT_TRUE(dev->activate(&error_)) << error_;
    ASSERT_EQ(dev->write(0.0, force(4)), VFIX_RW_OK);
  }
  EXPECT_THAT(log(), ElementsAre("test_device: create", "test_device: configure",
                                 "test_device: activate", "test_device: deactivate",
                                 "test_device: destroy (force 0 N)"));
}

TEST_F(InstanceTest, DestroyingAnInactiveDeviceDoesNotDeactivate) {
  {
    std::optional<DeviceInstance> dev = make_device(ParamSet(*device_->desc));
    ASSERT_TRUE(dev);
    ASSERT_TRUE(dev->configure(&error_)) << error_;
  }
  EXPECT_THAT(log(), ElementsAre("test_device: create", "test_device: configure",
                                 "test_device: destroy (force 0 N)"));
}

TEST_F(InstanceTest, MovingADeviceKeepsOneInstance) {
  {
    std::optional<DeviceInstance> a = DeviceInstance::create(*device_, ParamSet(*device_->desc),
                                                             host_, &error_);
    ASSERT_TRUE(a) << error_;
    ASSERT_TRUE(a->configure(&error_));
    ASSERT_TRUE(a->activate(&error_));
    DeviceInstance b = std::move(*a);
    a.reset();  // the moved-from shell must neither deactivate nor destroy
    EXPECT_EQ(b.state(), DeviceState::kActive);
    EXPECT_EQ(b.write(0.0, force(1)), VFIX_RW_OK);
  }
  EXPECT_THAT(log(), ElementsAre("test_device: create", "test_device: configure",
                                 "test_device: activate", "test_device: deactivate",
                                 "test_device: destroy (force 0 N)"));
}

TEST_F(InstanceTest, DeviceStepFailuresKeepTheState) {
  ParamSet params(*device_->desc);
  ASSERT_TRUE(params.parse_assignment("fail_configure=yes", &error_));
  std::optional<DeviceInstance> dev = make_device(params);
  ASSERT_TRUE(dev);
  EXPECT_FALSE(dev->configure(&error_));
  EXPECT_EQ(error_, "device 'test_device': configure failed: no peer at the simulated address");
  EXPECT_EQ(dev->state(), DeviceState::kUnconfigured);

  ParamSet params2(*device_->desc);
  ASSERT_TRUE(params2.parse_assignment("fail_activate=yes", &error_));
  std::optional<DeviceInstance> dev2 = make_device(params2);
  ASSERT_TRUE(dev2);
  ASSERT_TRUE(dev2->configure(&error_)) << error_;
  EXPECT_FALSE(dev2->activate(&error_));
  EXPECT_EQ(error_, "device 'test_device': activate failed: motors did not power on");
  EXPECT_EQ(dev2->state(), DeviceState::kInactive);
}

TEST_F(InstanceTest, DeviceRuntimeParameter) {
  std::optional<DeviceInstance> dev = make_device(ParamSet(*device_->desc));
  ASSERT_TRUE(dev);
  ASSERT_TRUE(dev->configure(&error_));
  ASSERT_TRUE(dev->activate(&error_));
  EXPECT_EQ(dev->write(0.0, force(15)), VFIX_RW_DEACTIVATE);
  ASSERT_TRUE(dev->deactivate(&error_));
  ASSERT_TRUE(dev->activate(&error_));
  ASSERT_TRUE(dev->set_param("max_force=20 N", &error_)) << error_;
  EXPECT_EQ(dev->write(0.0, force(15)), VFIX_RW_OK);
  EXPECT_FALSE(dev->set_param("fail_activate=true", &error_));
  EXPECT_EQ(error_,
            "test_device.fail_activate cannot change while the plugin runs (it is not flagged "
            "runtime)");
}

TEST_F(InstanceTest, ReadAndWriteDoNotAllocate) {
  std::optional<DeviceInstance> dev = make_device(ParamSet(*device_->desc));
  ASSERT_TRUE(dev);
  ASSERT_TRUE(dev->configure(&error_));
  ASSERT_TRUE(dev->activate(&error_));
  const vfix_device_command cmd = force(1);
  vfix_device_state s{};
  test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    dev->read(0.0, s);
    dev->write(0.0, cmd);
  }
  EXPECT_EQ(counter.count(), 0);
}

// In-process plugins written by hand, for what the SDK never does: refusing
// a checked value, refusing without a reason, claiming too many elements.
namespace rude {
const vfix_param_desc kParams[] = {handmade::real("k", "N/m", 1, 0, 10)};
int32_t refuse_busy(void*, uint32_t, const vfix_param_value*, char* error, size_t size) {
  std::snprintf(error, size, "busy");
  return 1;
}
int32_t refuse_silently(void*, uint32_t, const vfix_param_value*, char*, size_t) { return 1; }
uint32_t too_many(void*, const vfix_fixture_input*, vfix_vf_element*, uint32_t capacity) {
  return capacity + 5;
}
void* no_create(const vfix_host*, const vfix_param_value*, char*, size_t) { return nullptr; }

// What create_plugin calls: the tests swap it.
void* (*g_create)(const vfix_host*, const vfix_param_value*, char*, size_t) = &handmade::create;
void* create_plugin(const vfix_plugin_factory*, uint32_t, const vfix_host* h,
                    const vfix_param_value* v, char* e, size_t n) {
  return g_create(h, v, e, n);
}
void destroy_plugin(const vfix_plugin_factory*, uint32_t, void*) {}

struct Plugin {
  vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &too_many, &refuse_busy, &handmade::get_info};
  vfix_plugin_descriptor desc = handmade::descriptor("rude", kParams, 1);
  // Only create and destroy are called through an entry made by hand.
  vfix_plugin_factory factory{sizeof(vfix_plugin_factory), 0, nullptr, nullptr, &create_plugin,
                              &destroy_plugin, nullptr};
  Plugin() { g_create = &handmade::create; }
  PluginEntry entry() {
    return PluginEntry{"rude.so", &desc, VFIX_KIND_FIXTURE, &api, &factory, 0, VFIX_VERSION_INIT,
                       nullptr};
  }
};
}  // namespace rude

TEST(HandmadeInstance, PluginRefusalsAreReportedWithTheirReason) {
  rude::Plugin p;
  vfix_param_desc runtime = rude::kParams[0];
  runtime.flags = VFIX_PARAM_FLAG_RUNTIME;
  p.desc.params = &runtime;
  Host host;
  std::string error;
  const PluginEntry entry = p.entry();
  std::optional<FixtureInstance> f = FixtureInstance::create(entry, ParamSet(p.desc), host, &error);
  ASSERT_TRUE(f) << error;
  EXPECT_FALSE(f->set_param("k=2", &error));
  EXPECT_EQ(error, "rude.k: refused by the plugin: busy");
  EXPECT_EQ(f->params().value(0).number, 1);
  p.api.set_param = &rude::refuse_silently;
  EXPECT_FALSE(f->set_param("k", 2.0, &error));
  EXPECT_EQ(error, "rude.k: refused by the plugin: the plugin gave no reason");

  vfix_vf_element out[2];
  EXPECT_EQ(f->evaluate(vfix_fixture_input{}, out, 2), 2u);  // clamped to the capacity
}

TEST(HandmadeInstance, CreateRefusedWithoutAReason) {
  rude::Plugin p;
  rude::g_create = &rude::no_create;
  Host host;
  std::string error;
  const PluginEntry entry = p.entry();
  EXPECT_FALSE(FixtureInstance::create(entry, ParamSet(p.desc), host, &error));
  EXPECT_EQ(error, "fixture 'rude' could not be created: the plugin gave no reason");
}

TEST(DeviceState, Names) {
  EXPECT_EQ(device_state_name(DeviceState::kUnconfigured), "unconfigured");
  EXPECT_EQ(device_state_name(DeviceState::kInactive), "inactive");
  EXPECT_EQ(device_state_name(DeviceState::kActive), "active");
}

}  // namespace
}  // namespace vfix::plugin
