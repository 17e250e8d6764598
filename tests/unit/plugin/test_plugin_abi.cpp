// ABI 2: the factory (several plugins in one library, a name declared twice
// in one), init and deinit, and the ABI 1 adapter (plugins built against
// the frozen 1.4 headers in tests/plugins/abi1 load; ABI 0 is refused with
// how to rebuild).
#include "plugin/behavior_instance.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/registry.hpp"
#include "plugin/report.hpp"

#include "support.hpp"

#include <dlfcn.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace vfix::plugin {
namespace {

using test::plugin_dir;
using test::TempDir;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::filesystem::path multi(const char* f) { return plugin_dir() / "multi" / f; }
std::filesystem::path abi1(const char* f) { return plugin_dir() / "abi1" / f; }

std::vector<std::string> names(const Registry& r) {
  std::vector<std::string> out;
  for (const PluginEntry* e : r.entries()) out.emplace_back(e->desc->name);
  return out;
}

TEST(Factory, OneLibraryCarriesSeveralPlugins) {
  Registry r;
  ASSERT_TRUE(r.load_file(multi("multi_plugins.so")));
  EXPECT_THAT(r.refusals(), IsEmpty());
  EXPECT_THAT(names(r), ElementsAre("multi_ceiling", "multi_floor", "multi_hold"));
  const PluginEntry* floor = r.find(VFIX_KIND_FIXTURE, "multi_floor");
  const PluginEntry* ceiling = r.find(VFIX_KIND_FIXTURE, "multi_ceiling");
  const PluginEntry* hold = r.find(VFIX_KIND_BEHAVIOR, "multi_hold");
  ASSERT_TRUE(floor && ceiling && hold);
  // One library, one factory, three indices in VFIX_PLUGINS's order.
  EXPECT_EQ(floor->library, ceiling->library);
  EXPECT_EQ(floor->factory, hold->factory);
  EXPECT_EQ(floor->index, 0u);
  EXPECT_EQ(ceiling->index, 1u);
  EXPECT_EQ(hold->index, 2u);
  EXPECT_EQ(floor->abi.major, 2u);
  EXPECT_EQ(floor->file, multi("multi_plugins.so"));

  // Each creates its own kind of instance, through the factory.
  Host host;
  std::string error;
  auto f = FixtureInstance::create(*floor, ParamSet(*floor->desc), host, &error);
  ASSERT_TRUE(f) << error;
  auto c = FixtureInstance::create(*ceiling, ParamSet(*ceiling->desc), host, &error);
  ASSERT_TRUE(c) << error;
  auto b = BehaviorInstance::create(*hold, ParamSet(*hold->desc), host, &error);
  ASSERT_TRUE(b) << error;
  vfix_fixture_input in{};
  in.struct_size = sizeof in;
  in.p_WT[2] = -0.01;
  vfix_vf_element e[2];
  ASSERT_EQ(f->evaluate(in, e, 2), 1u);
  EXPECT_EQ(e[0].k_neg[2], 400.0);
  EXPECT_EQ(c->evaluate(in, e, 2), 0u);  // below the ceiling
  in.p_WT[2] = 0.2;
  ASSERT_EQ(c->evaluate(in, e, 2), 1u);
  EXPECT_EQ(e[0].k_pos[2], 300.0);
  // A fixture index is not a behaviour.
  EXPECT_FALSE(BehaviorInstance::create(*floor, ParamSet(*floor->desc), host, &error));
  EXPECT_EQ(error, "'multi_floor' is a fixture plugin, not a behavior");
}

TEST(Factory, ANameTwiceInOneLibraryIsRefusedNamingBoth) {
  Registry r;
  EXPECT_FALSE(r.load_file(multi("multi_twins.so")));
  EXPECT_THAT(names(r), ElementsAre("twin"));  // the first stays
  ASSERT_EQ(r.refusals().size(), 1u);
  EXPECT_EQ(r.refusals()[0].line(),
            multi("multi_twins.so").string() +
                ": duplicate fixture 'twin': the library declares it twice (plugins #0 and #1)");
}

TEST(Factory, ANameInTwoLibrariesIsRefusedNamingBothFiles) {
  TempDir dir;
  std::filesystem::copy_file(multi("multi_plugins.so"), dir.path() / "again.so");
  Registry r;
  ASSERT_TRUE(r.load_file(multi("multi_plugins.so")));
  EXPECT_FALSE(r.load_file(dir.path() / "again.so"));
  std::vector<std::string> lines;
  for (const Refusal& f : r.refusals()) lines.push_back(f.line());
  const std::string first = multi("multi_plugins.so").string();
  const std::string second = (dir.path() / "again.so").string();
  EXPECT_THAT(lines,
              ElementsAre(second + ": duplicate fixture 'multi_floor': already loaded from " + first,
                          second + ": duplicate fixture 'multi_ceiling': already loaded from " + first,
                          second + ": duplicate behavior 'multi_hold': already loaded from " + first));
}

TEST(Entry, InitOnceWithThePathAndDeinitAfterTheLastInstance) {
  const std::filesystem::path file = multi("multi_init_probe.so");
  std::optional<FixtureInstance> inst;
  void* handle = nullptr;
  {
    Registry r;
    ASSERT_TRUE(r.load_file(file));
    // Our own reference keeps the library mapped after vfix closes it, so
    // its counters can be read then.
    handle = dlopen(std::filesystem::absolute(file).c_str(), RTLD_NOW | RTLD_NOLOAD);
    ASSERT_NE(handle, nullptr);
    auto calls = [&](const char* fn) {
      return reinterpret_cast<int (*)()>(dlsym(handle, fn))();
    };
    EXPECT_EQ(calls("vfixtest_init_calls"), 1);
    EXPECT_EQ(calls("vfixtest_deinit_calls"), 0);
    EXPECT_EQ(std::string(reinterpret_cast<const char* (*)()>(dlsym(handle, "vfixtest_init_path"))()),
              std::filesystem::absolute(file).string());
    const PluginEntry* e = r.find(VFIX_KIND_FIXTURE, "init_probe");
    ASSERT_NE(e, nullptr);
    std::string error;
    static Host* keep = new Host();  // outlives the instance
    inst = FixtureInstance::create(*e, ParamSet(*e->desc), *keep, &error);
    ASSERT_TRUE(inst) << error;
  }
  auto calls = [&](const char* fn) { return reinterpret_cast<int (*)()>(dlsym(handle, fn))(); };
  EXPECT_EQ(calls("vfixtest_deinit_calls"), 0) << "an instance still runs";
  inst.reset();
  EXPECT_EQ(calls("vfixtest_deinit_calls"), 1);
  EXPECT_EQ(calls("vfixtest_init_calls"), 1);
  dlclose(handle);
}

TEST(Entry, ALibraryWhoseInitRefusesIsNotLoaded) {
  Registry r;
  EXPECT_FALSE(r.load_file(multi("multi_init_refuse.so")));
  ASSERT_EQ(r.refusals().size(), 1u);
  EXPECT_EQ(r.refusals()[0].reason,
            "init(\"" + std::filesystem::absolute(multi("multi_init_refuse.so")).string() +
                "\") refused to load");
  EXPECT_THAT(r.entries(), IsEmpty());
}

// ABI 1.4 plugins, built against the frozen headers.

TEST(Abi1, AFixtureADeviceAndABehaviourStillLoad) {
  Registry r;
  r.scan_directory(plugin_dir() / "abi1");
  EXPECT_THAT(names(r), ElementsAre("abi1_wall", "abi1_hold", "abi1_device"));
  for (const PluginEntry* e : r.entries()) {
    EXPECT_EQ(e->abi.major, 1u) << e->desc->name;
    EXPECT_EQ(e->index, 0u);
  }
  Host host;
  std::string error;
  const PluginEntry* w = r.find(VFIX_KIND_FIXTURE, "abi1_wall");
  auto wall = FixtureInstance::create(*w, ParamSet(*w->desc), host, &error);
  ASSERT_TRUE(wall) << error;
  vfix_fixture_input in{};
  in.struct_size = sizeof in;
  in.p_WT[2] = -0.002;
  vfix_vf_element e[1];
  ASSERT_EQ(wall->evaluate(in, e, 1), 1u);
  EXPECT_EQ(e[0].k_neg[2], 500.0);
  EXPECT_EQ(wall->info().max_stiffness, 500.0);
  ASSERT_TRUE(wall->set_param("stiffness=800", &error)) << error;

  const PluginEntry* h = r.find(VFIX_KIND_BEHAVIOR, "abi1_hold");
  EXPECT_TRUE(BehaviorInstance::create(*h, ParamSet(*h->desc), host, &error)) << error;

  // The device's lifecycle goes through the old table: 0 or 1, no ERROR.
  const PluginEntry* d = r.find(VFIX_KIND_DEVICE, "abi1_device");
  auto dev = DeviceInstance::create(*d, ParamSet(*d->desc), host, &error);
  ASSERT_TRUE(dev) << error;
  EXPECT_TRUE(dev->legacy());
  ASSERT_TRUE(dev->configure(&error)) << error;
  EXPECT_FALSE(dev->cleanup(&error));
  EXPECT_EQ(error, "device 'abi1_device': cleanup: the plugin was built against ABI 1, which has none");
  ASSERT_TRUE(dev->activate(&error)) << error;
  vfix_device_state s{};
  EXPECT_EQ(dev->read(0.0, s), VFIX_RW_OK);
  EXPECT_DOUBLE_EQ(s.p_WT[2], -0.001);
  EXPECT_EQ(dev->info().max_force, 10.0);
  ASSERT_TRUE(dev->deactivate(&error)) << error;

  ParamSet refuse(*d->desc);
  ASSERT_TRUE(refuse.parse_assignment("fail_configure=yes", &error)) << error;
  auto bad = DeviceInstance::create(*d, refuse, host, &error);
  ASSERT_TRUE(bad);
  EXPECT_FALSE(bad->configure(&error));
  EXPECT_EQ(error, "device 'abi1_device': configure failed: abi1_device: fail_configure");
  EXPECT_EQ(bad->state(), DeviceState::kUnconfigured);  // FAILURE: unchanged
  EXPECT_FALSE(bad->faulted());
}

TEST(Abi1, TheListingSaysWhichPluginsAreAdapted) {
  Registry r;
  ASSERT_TRUE(r.load_file(abi1("abi1_wall.so")));
  ASSERT_TRUE(r.load_file(multi("multi_plugins.so")));
  const std::string text = format_plugins_text(r);
  const std::size_t wall = text.find("fixture abi1_wall 1.4.0:");
  ASSERT_NE(wall, std::string::npos) << text;
  EXPECT_NE(text.find("(built against ABI 1, loaded through the adapter", wall), std::string::npos)
      << text;
  EXPECT_EQ(text.find("loaded through the adapter"), text.rfind("loaded through the adapter"))
      << "only the ABI 1 plugin says so\n" << text;
}

TEST(Abi1, AnAbi1DeviceInFaultIsRecoveredByCreatingItAnew) {
  Registry r;
  ASSERT_TRUE(r.load_file(abi1("abi1_device.so")));
  const PluginEntry* d = r.find(VFIX_KIND_DEVICE, "abi1_device");
  Host host;
  std::string error;
  ParamSet p(*d->desc);
  ASSERT_TRUE(p.parse_assignment("fault_at=1", &error)) << error;
  auto dev = DeviceInstance::create(*d, p, host, &error);
  ASSERT_TRUE(dev && dev->configure(&error) && dev->activate(&error)) << error;
  vfix_device_state s{};
  EXPECT_EQ(dev->read(0.5, s), VFIX_RW_OK);
  EXPECT_EQ(dev->read(1.0, s), VFIX_RW_FAULT);  // operating_state FAULT
  EXPECT_EQ(dev->fault_cause(), DeviceFault::kOperatingState);
  EXPECT_EQ(dev->read(1.01, s), VFIX_RW_FAULT) << "the gate stays closed";
  vfix_device_command cmd{};
  cmd.struct_size = sizeof cmd;
  EXPECT_EQ(dev->write(1.01, cmd), VFIX_RW_FAULT);
  ASSERT_TRUE(dev->recover(&error)) << error;
  EXPECT_FALSE(dev->faulted());
  EXPECT_EQ(dev->state(), DeviceState::kActive);
  EXPECT_EQ(dev->recoveries(), 1u);
  EXPECT_EQ(dev->read(1.2, s), VFIX_RW_OK);
}

TEST(Abi1, AnOlderPluginsSmallerLinkStatsLeaveKernelDropsNotCounted) {
  // Built against 1.4: its vfix_device_link_stats ends at last_force, and
  // its glue copies that much. The host's preset of the 2.1 field stays.
  Registry r;
  ASSERT_TRUE(r.load_file(abi1("abi1_device.so")));
  const PluginEntry* d = r.find(VFIX_KIND_DEVICE, "abi1_device");
  ASSERT_NE(d, nullptr);
  Host host;
  std::string error;
  ParamSet p(*d->desc);
  auto dev = DeviceInstance::create(*d, p, host, &error);
  ASSERT_TRUE(dev && dev->configure(&error) && dev->activate(&error)) << error;
  vfix_device_link_stats st{};
  ASSERT_TRUE(dev->link_stats(st));
  EXPECT_EQ(st.struct_size, sizeof st);
  EXPECT_EQ(st.kernel_dropped, VFIX_LINK_NOT_COUNTED);
  EXPECT_EQ(st.last_force, 0.0);
  EXPECT_EQ(st.received, 0u);
}

TEST(Abi1, AnAbiZeroPluginIsRefusedSayingHowToRebuild) {
  Registry r;
  EXPECT_FALSE(r.load_file(abi1("abi1_zero.so")));
  ASSERT_EQ(r.refusals().size(), 1u);
  EXPECT_EQ(r.refusals()[0].reason,
            "built against ABI version 0 (its entry is ABI 1's 'vfix_plugin_entry'); this vfix "
            "speaks ABI 2.1 and adapts ABI 1.x: rebuild the plugin against this vfix's "
            "<vfix/sdk.hpp> (an SDK plugin needs no source change; a hand-written one, see "
            "docs/plugin-guide.md, \"Plugins built for ABI 1\")");
}

}  // namespace
}  // namespace vfix::plugin
