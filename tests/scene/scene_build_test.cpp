// Building a SceneSpec (scene/scene_build.hpp): a spec written by hand, as a
// script compiles to, becomes the instances, modes and fixture subtrees it
// describes, on the built plugins; every refusal names the element's origin
// and plugin.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "loop/tick.hpp"
#include "scene/scene_build.hpp"
#include "scene/spec_params.hpp"
#include "scene/telemetry.hpp"
#include "specs.hpp"

namespace vfix::scenetest {
namespace {

class SceneBuild : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { registry_.scan_directory(VFIX_BUILD_PLUGIN_DIR); }
  static plugin::Registry registry_;

  // The build's error for `spec` (which must fail).
  static BuildError refusal(const SceneSpec& spec) {
    BuildError e;
    EXPECT_FALSE(build_scene(spec, registry_, nullptr, &e)) << "built, though it should not";
    return e;
  }
};
plugin::Registry SceneBuild::registry_;

TEST_F(SceneBuild, TheSpecsInstancesModesAndSubtrees) {
  const SceneSpec spec = demo_spec("scan");
  Telemetry telemetry;
  BuildError error;
  std::optional<BuiltScene> built = build_scene(spec, registry_, &telemetry, &error);
  ASSERT_TRUE(built) << error.message;
  SceneGeneration& g = *built->generation;

  ASSERT_EQ(g.fixtures().size(), 2u);
  EXPECT_EQ(g.fixtures()[0].name(), "surface_following");
  EXPECT_EQ(g.fixtures()[1].name(), "curve_following");
  ASSERT_EQ(g.behaviors().size(), 3u);
  EXPECT_EQ(g.composition().node_count(), spec.nodes.size());
  ASSERT_NE(g.models().find("surface"), nullptr);
  ASSERT_NE(g.models().find("tissue"), nullptr);
  ASSERT_NE(g.models().find("path"), nullptr);

  // Each mode renders the subtree its spec names, or none.
  ModeSet* modes = g.modes();
  ASSERT_NE(modes, nullptr);
  ASSERT_EQ(modes->size(), 3u);
  EXPECT_EQ(modes->name(0), "follow");
  EXPECT_EQ(modes->behavior(0).name(), "model_mediated");
  EXPECT_EQ(modes->fixtures(0), g.node(2));  // priority(on_path, on_surface)
  EXPECT_EQ(modes->fixtures(1), ModeSet::kNoFixtures);
  EXPECT_EQ(modes->fixtures(2), g.node(0));  // on_surface alone
  EXPECT_EQ(modes->requested(), 1u) << "start scan";

  // The element room: what the two fixtures declare, nothing more.
  const uint32_t declared =
      g.fixtures()[0].info().max_elements + g.fixtures()[1].info().max_elements;
  EXPECT_EQ(g.max_elements(), declared);

  // The plugins a report lists: devices, then fixtures, then modes.
  std::vector<std::string> roles;
  for (const BuiltPlugin& p : g.plugins()) roles.push_back(p.role + ":" + p.instance);
  EXPECT_EQ(roles, (std::vector<std::string>{"master:master", "slave:slave", "fixture:on_surface",
                                             "fixture:on_path", "behavior:follow",
                                             "behavior:scan", "behavior:free"}));

  // It runs: a few ticks in simulated time enter the start mode and publish.
  BuildError activate;
  ASSERT_TRUE(built->devices->activate(&activate)) << activate.message;
  TeleopScene& scene = g.scene();
  scene.on_start();
  for (uint64_t k = 0; k < 50; ++k) {
    TickContext ctx{k, 0.001 * static_cast<double>(k), 0.001};
    scene.read(ctx);
    scene.evaluate(ctx);
    scene.write(ctx);
  }
  EXPECT_EQ(modes->active(), 1u);
  EXPECT_EQ(scene.stats().mode_entries, 1u);
  EXPECT_EQ(scene.stats().master_read_errors + scene.stats().slave_write_errors, 0u);
  TelemetrySample sample;
  ASSERT_TRUE(telemetry.latest(sample));
  EXPECT_EQ(sample.tick, 49u);
  EXPECT_EQ(sample.mode, 1u);
}

// prepare_scene is everything but opening the devices (what `vfix check`
// builds): the instances exist, the devices unconfigured; open_scene
// configures them.
TEST_F(SceneBuild, PrepareCreatesTheDevicesUnconfiguredAndOpenConfiguresThem) {
  const SceneSpec spec = demo_spec("scan");
  BuildError error;
  std::optional<PreparedScene> prepared = prepare_scene(spec, registry_, nullptr, &error);
  ASSERT_TRUE(prepared) << error.message;
  EXPECT_EQ(prepared->devices->master().state(), plugin::DeviceState::kUnconfigured);
  ASSERT_NE(prepared->devices->slave(), nullptr);
  EXPECT_EQ(prepared->devices->slave()->state(), plugin::DeviceState::kUnconfigured);
  EXPECT_EQ(prepared->generation->fixtures().size(), 2u);
  ASSERT_NE(prepared->generation->modes(), nullptr);
  EXPECT_EQ(prepared->generation->modes()->size(), 3u);
  ASSERT_TRUE(open_scene(*prepared, &error)) << error.message;
  EXPECT_EQ(prepared->devices->master().state(), plugin::DeviceState::kInactive);
  EXPECT_EQ(prepared->devices->slave()->state(), plugin::DeviceState::kInactive);
  ASSERT_TRUE(prepared->devices->activate(&error)) << error.message;
}

// A free UDP port on loopback, or 0.
uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  uint16_t port = 0;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  if (fd >= 0) ::close(fd);
  return port;
}

// Whether this process can bind 127.0.0.1:port now (nobody holds it).
bool can_bind(uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  const bool ok = fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  if (fd >= 0) ::close(fd);
  return ok;
}

// The networked devices open their sockets in configure, never in create:
// a prepared scene (what `vfix check` builds) with a dvrk_mtm and a
// cartesian_slave whose peers do not exist is built at once, holds neither
// port, and waits for no peer; only open_scene meets the silence.
TEST_F(SceneBuild, PreparingNetworkedDevicesOpensNoSocketAndWaitsForNoPeer) {
  const uint16_t listen = free_udp_port(), local = free_udp_port();
  ASSERT_NE(listen, 0);
  ASSERT_NE(local, 0);
  SceneSpec spec = base_spec();
  spec.master = DeviceSpec{"master",
                           plugin("dvrk_mtm",
                                  {integer("port", listen), integer("host_port", 1),
                                   real("connect_timeout", 0.05)},
                                  at(3))};
  spec.slave = DeviceSpec{"slave",
                          plugin("cartesian_slave",
                                 {integer("local_port", local), integer("port", 1),
                                  real("connect_timeout", 10)},
                                 at(4))};
  const auto t0 = std::chrono::steady_clock::now();
  BuildError error;
  std::optional<PreparedScene> prepared = prepare_scene(spec, registry_, nullptr, &error);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(prepared) << error.message;
  // Far below the slave's 10 s connect_timeout: no peer was waited for.
  EXPECT_LT(took, 2.0);
  EXPECT_TRUE(can_bind(listen)) << "dvrk_mtm's listen port is held by a created instance";
  EXPECT_TRUE(can_bind(local)) << "cartesian_slave's local port is held by a created instance";
  EXPECT_EQ(prepared->devices->master().state(), plugin::DeviceState::kUnconfigured);
  EXPECT_EQ(prepared->devices->slave()->state(), plugin::DeviceState::kUnconfigured);
  // Opening is where the link meets the silence (the master first, 0.05 s).
  EXPECT_FALSE(open_scene(*prepared, &error));
  EXPECT_EQ(error.kind, BuildError::Kind::kResource);
  EXPECT_EQ(error.origin.line, 3u);
  EXPECT_NE(error.message.find("no measured_cp"), std::string::npos) << error.message;
}

TEST_F(SceneBuild, AFixturesRootWithoutModesRunsTheFixedBehaviour) {
  SceneSpec spec = base_spec();
  BuildError error;
  std::optional<BuiltScene> built = build_scene(spec, registry_, nullptr, &error);
  ASSERT_TRUE(built) << error.message;
  EXPECT_EQ(built->generation->modes(), nullptr);
  EXPECT_EQ(built->generation->composition().root(), built->generation->node(0));
}

TEST_F(SceneBuild, ParametersArriveTyped) {
  SceneSpec spec = base_spec(1.25);
  BuildError error;
  std::optional<BuiltScene> built = build_scene(spec, registry_, nullptr, &error);
  ASSERT_TRUE(built) << error.message;
  const plugin::ParamSet& ps = built->generation->fixtures()[0].params();
  EXPECT_EQ(ps.value(*ps.index_of("normal_force")).number, 1.25);
  EXPECT_STREQ(ps.value(*ps.index_of("surface")).string, "surface");
  // And read back as the spec holds them (the command line's path).
  const ParamValue v = read_param(ps, *ps.index_of("normal_force"));
  EXPECT_EQ(v.type, static_cast<uint32_t>(VFIX_PARAM_REAL));
  EXPECT_EQ(v.number, 1.25);
}

TEST_F(SceneBuild, AnUnknownPluginNamesTheOriginAndANearName) {
  SceneSpec spec = demo_spec();
  spec.modes[1].plugin.plugin = "autonomus_scan";
  const BuildError e = refusal(spec);
  EXPECT_EQ(e.kind, BuildError::Kind::kInvalid);
  EXPECT_EQ(e.message,
            "test.vfx:11:1: mode scan: no behavior plugin named 'autonomus_scan' (did you mean "
            "'autonomous_scan'?)");
}

TEST_F(SceneBuild, AValueOutOfRangeNamesWhereTheValueWasWritten) {
  SceneSpec spec = base_spec(9);  // normal_force is [0, 5] N
  const BuildError e = refusal(spec);
  EXPECT_EQ(e.kind, BuildError::Kind::kInvalid);
  EXPECT_EQ(e.message.rfind("test.vfx:6:20: fixture on_surface: surface_following.normal_force",
                            0),
            0u)
      << e.message;
  EXPECT_NE(e.message.find("outside"), std::string::npos) << e.message;
}

TEST_F(SceneBuild, AModeThatNeedsASlaveIsRefusedWithoutOne) {
  SceneSpec spec = demo_spec();
  spec.slave.reset();
  spec.surfaces.pop_back();  // the tissue only the slave used
  const BuildError e = refusal(spec);
  EXPECT_EQ(e.message,
            "test.vfx:10:1: mode follow: behavior 'model_mediated' needs a slave, and the scene "
            "has none");
}

TEST_F(SceneBuild, AMissingMeshIsAResourceErrorAtItsOrigin) {
  SceneSpec spec = base_spec();
  spec.surfaces[1].source.path = "/nonexistent/tissue.ply";
  const BuildError e = refusal(spec);
  EXPECT_EQ(e.kind, BuildError::Kind::kResource);
  EXPECT_EQ(e.message.rfind("test.vfx:2:1: model 'tissue'", 0), 0u) << e.message;
  EXPECT_NE(e.message.find("/nonexistent/tissue.ply"), std::string::npos) << e.message;
  // The two halves a diagnostic is made of: the place and what is wrong there.
  EXPECT_EQ(e.origin, at(2));
  EXPECT_EQ(e.message, "test.vfx:2:1: " + e.what);
}

TEST_F(SceneBuild, APluginsOwnRefusalNamesTheElement) {
  SceneSpec spec = demo_spec();
  spec.modes[0].plugin.params[0].text = "nowhere";
  const BuildError e = refusal(spec);
  EXPECT_EQ(e.message.rfind("test.vfx:10:1: mode follow: model_mediated.surface:", 0), 0u)
      << e.message;
}

TEST_F(SceneBuild, MalformedTreesAndNamesAreRefusedNotCrashedOn) {
  SceneSpec spec = demo_spec();
  spec.nodes[2].children = {1, 2};  // itself: not before its parent
  EXPECT_EQ(refusal(spec).message,
            "test.vfx:8:22: priority node 2: child 2 does not come before it");
  spec = demo_spec();
  spec.nodes[1].fixture = 7;
  EXPECT_EQ(refusal(spec).message, "test.vfx:7:22: fixture node 1: names fixture 7 of 2");
  spec = demo_spec();
  spec.modes[2].fixtures = 9;
  EXPECT_EQ(refusal(spec).message, "test.vfx:12:1: mode free: its fixtures name node 9 of 3");
  spec = demo_spec("nap");
  EXPECT_EQ(refusal(spec).message, "start mode 'nap' is not a mode of the scene");
  spec = demo_spec();
  spec.master.reset();
  EXPECT_EQ(refusal(spec).message, "the scene has no master device");
  spec = demo_spec();
  spec.modes[2].name = "follow";
  EXPECT_EQ(refusal(spec).message, "test.vfx:12:1: mode follow: mode 'follow' is defined twice");
}

TEST_F(SceneBuild, AParameterOfTheWrongTypeSaysWhatTheSpecGave) {
  SceneSpec spec = base_spec();
  spec.fixtures[0].plugin.params[1] = text("normal_force", "lots");
  spec.fixtures[0].plugin.params[1].origin = at(6, 40);
  EXPECT_EQ(refusal(spec).message,
            "test.vfx:6:40: fixture on_surface: surface_following.normal_force: the spec gives "
            "a string, the plugin expects a number");
}

// What may change under a running session and what needs a restart.
TEST(RestartReason, DevicesRateAndTheModelsDevicesBind) {
  const SceneSpec running = demo_spec();
  SceneSpec next = demo_spec();
  EXPECT_FALSE(restart_reason(running, next));
  // Moved by an edit above it: the same device.
  next.master->plugin.origin = at(30);
  next.master->plugin.params[0].origin = at(30, 20);
  EXPECT_FALSE(restart_reason(running, next));
  // A fixture's or a mode's parameter, a new mode: a new generation.
  next.fixtures[0].plugin.params[1].number = 1.1;
  next.modes.pop_back();
  EXPECT_FALSE(restart_reason(running, next));

  next = demo_spec();
  next.master->plugin.params[3].number = 7;  // period
  EXPECT_EQ(restart_reason(running, next), "the master device changed");
  next = demo_spec();
  next.slave.reset();
  EXPECT_EQ(restart_reason(running, next), "the slave device changed");
  next = demo_spec();
  next.rate_hz = 500;
  EXPECT_EQ(restart_reason(running, next), "the rate changed from 1000 to 500 Hz");
  next = demo_spec();
  next.surfaces[1].source.path = "/elsewhere/tissue.ply";
  EXPECT_EQ(restart_reason(running, next), "model 'tissue', which the slave device binds, changed");
  next = demo_spec();
  next.surfaces[0].source.metres_per_unit = 1e-2;  // the fixtures' model: no restart
  EXPECT_FALSE(restart_reason(running, next));
}

TEST(SpecParams, TypedValuesAndTheirRefusals) {
  plugin::Registry registry;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  const plugin::PluginEntry* e = registry.find(VFIX_KIND_DEVICE, "sim_master");
  ASSERT_NE(e, nullptr);
  plugin::ParamSet ps(*e->desc);
  std::string why;
  EXPECT_TRUE(apply_params(ps,
                           {real("mass", 0.5), vec("centre", 0.01, 0.02, 0.03),
                            text("trajectory", "circle"), integer("press_button", 1)},
                           &why))
      << why;
  EXPECT_EQ(read_param(ps, *ps.index_of("mass")).number, 0.5);
  EXPECT_EQ(read_param(ps, *ps.index_of("centre")).vec, (std::array<double, 3>{0.01, 0.02, 0.03}));
  EXPECT_EQ(read_param(ps, *ps.index_of("trajectory")).text, "circle");
  EXPECT_EQ(read_param(ps, *ps.index_of("press_button")).number, 1);
  EXPECT_FALSE(apply_params(ps, {real("mas", 0.5)}, &why));
  EXPECT_NE(why.find("did you mean 'mass'"), std::string::npos) << why;
  EXPECT_FALSE(apply_params(ps, {real("mass", 50)}, &why));
  EXPECT_NE(why.find("outside"), std::string::npos) << why;
}

}  // namespace
}  // namespace vfix::scenetest
