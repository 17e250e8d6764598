// What scripts compile to: the SceneSpec's fields.
#include <gtest/gtest.h>

#include "core/register_method.hpp"
#include "scene/scene_spec.hpp"
#include "support.hpp"

namespace vfix::dsl {
namespace {

using Op = CompositionNode::Op;

const ParamValue* param(const PluginSpec& p, std::string_view name) {
  for (const ParamValue& v : p.params)
    if (v.name == name) return &v;
  return nullptr;
}

TEST(Compiler, Demo) {
  const CompileResult r =
      test::compile(test::read_file(test::source_dir() / "scripts/demo.vfx"), "demo.vfx");
  ASSERT_TRUE(r.ok()) << r.render();
  EXPECT_TRUE(r.diagnostics.empty()) << r.render();
  const SceneSpec& s = *r.spec;

  EXPECT_DOUBLE_EQ(s.rate_hz, 1000);
  EXPECT_DOUBLE_EQ(s.ramp_s, 0.5);
  EXPECT_DOUBLE_EQ(s.watchdog_s, 0);
  EXPECT_TRUE(s.plugin_dirs.empty());

  // Two devices.
  ASSERT_TRUE(s.master && s.slave);
  EXPECT_EQ(s.master->role, "master");
  EXPECT_EQ(s.master->plugin.plugin, "sim_master");
  EXPECT_EQ(param(s.master->plugin, "trajectory")->text, "line");
  EXPECT_DOUBLE_EQ(param(s.master->plugin, "point_a")->vec[1], 0.031);
  EXPECT_DOUBLE_EQ(param(s.master->plugin, "period")->number, 8);
  EXPECT_DOUBLE_EQ(param(s.master->plugin, "press_button")->number, 1);
  EXPECT_DOUBLE_EQ(param(s.master->plugin, "press_at")->number, 4);
  EXPECT_EQ(s.slave->plugin.plugin, "sim_slave");
  EXPECT_EQ(param(s.slave->plugin, "environment")->text, "tissue");
  EXPECT_EQ(s.master->plugin.origin.text(),
            (test::source_dir() / "scripts/demo.vfx").string() + ":19:17");

  // Three models: two surfaces, one curve on the first.
  ASSERT_EQ(s.surfaces.size(), 2u);
  EXPECT_EQ(s.surfaces[0].name, "surface");
  EXPECT_EQ(s.surfaces[0].source.path, test::source_dir() / "assets/phantom.stl");
  EXPECT_DOUBLE_EQ(s.surfaces[0].source.metres_per_unit, 1e-3);
  EXPECT_EQ(s.surfaces[0].source.units_name, "mm");
  EXPECT_EQ(s.surfaces[0].source.backend, model::SurfaceBackend::kVfix);
  EXPECT_EQ(s.surfaces[1].name, "tissue");
  ASSERT_EQ(s.curves.size(), 1u);
  EXPECT_EQ(s.curves[0].name, "path");
  EXPECT_EQ(s.curves[0].source.path, test::source_dir() / "assets/ablation-path.csv");
  EXPECT_EQ(s.curves[0].source.on_surface, "surface");
  EXPECT_EQ(s.curves[0].source.fit, model::CurveFit::kSpline);
  EXPECT_EQ(s.curves[0].source.bernstein_order, 10);

  // Two fixture instances, and the priority node over them.
  ASSERT_EQ(s.fixtures.size(), 2u);
  EXPECT_EQ(s.fixtures[0].name, "on_surface");
  EXPECT_EQ(s.fixtures[0].plugin.plugin, "surface_following");
  EXPECT_EQ(param(s.fixtures[0].plugin, "surface")->text, "surface");
  EXPECT_DOUBLE_EQ(param(s.fixtures[0].plugin, "normal_force")->number, 0.7);
  EXPECT_EQ(s.fixtures[1].name, "on_path");
  EXPECT_EQ(param(s.fixtures[1].plugin, "curve")->text, "path");
  EXPECT_DOUBLE_EQ(param(s.fixtures[1].plugin, "capture_radius")->number, 0.002);
  ASSERT_EQ(s.nodes.size(), 3u);
  EXPECT_EQ(s.nodes[0].op, Op::kFixture);
  EXPECT_EQ(s.nodes[0].fixture, 0u);
  EXPECT_EQ(s.nodes[1].op, Op::kFixture);
  EXPECT_EQ(s.nodes[1].fixture, 1u);
  EXPECT_EQ(s.nodes[2].op, Op::kPriority);
  EXPECT_EQ(s.nodes[2].children, (std::vector<uint32_t>{1, 0}));
  EXPECT_EQ(s.nodes[2].name, "guide");  // the composite carries the script's name
  EXPECT_TRUE(s.nodes[0].name.empty());  // a leaf: its fixture has it

  // Three modes; follow renders the priority node.
  ASSERT_EQ(s.modes.size(), 3u);
  EXPECT_EQ(s.modes[0].name, "follow");
  EXPECT_EQ(s.modes[0].plugin.plugin, "model_mediated");
  EXPECT_EQ(s.modes[0].fixtures, std::optional<uint32_t>(2));
  EXPECT_EQ(param(s.modes[0].plugin, "surface")->text, "surface");
  EXPECT_DOUBLE_EQ(param(s.modes[0].plugin, "force")->number, 0.7);
  EXPECT_EQ(s.modes[1].name, "scan");
  EXPECT_EQ(s.modes[1].plugin.plugin, "autonomous_scan");
  EXPECT_FALSE(s.modes[1].fixtures.has_value());
  EXPECT_DOUBLE_EQ(param(s.modes[1].plugin, "width")->number, 0.004);
  EXPECT_EQ(s.modes[2].name, "free");
  EXPECT_FALSE(s.modes[2].fixtures.has_value());
  EXPECT_EQ(s.start_mode, "follow");

  // Four rules.
  ASSERT_EQ(s.rules.size(), 4u);
  const auto* pedal = std::get_if<ButtonEvent>(&s.rules[0].trigger);
  ASSERT_NE(pedal, nullptr);
  EXPECT_EQ(pedal->device, "master");
  EXPECT_EQ(1u << pedal->bit, VFIX_BUTTON_COAG);
  EXPECT_EQ(s.rules[0].in_modes, std::vector<std::string>{"follow"});
  ASSERT_EQ(s.rules[0].actions.size(), 1u);
  EXPECT_EQ(std::get<SwitchAction>(s.rules[0].actions[0]).mode, "scan");

  const auto* done = std::get_if<DoneEvent>(&s.rules[1].trigger);
  ASSERT_NE(done, nullptr);
  EXPECT_EQ(done->mode, "scan");
  EXPECT_TRUE(s.rules[1].in_modes.empty());
  EXPECT_EQ(std::get<SwitchAction>(s.rules[1].actions[0]).mode, "follow");

  const auto* cond = std::get_if<Condition>(&s.rules[2].trigger);
  ASSERT_NE(cond, nullptr);
  EXPECT_EQ(cond->quantity, Quantity::kForce);
  EXPECT_EQ(cond->device, "slave");
  EXPECT_EQ(cond->compare, Compare::kGreater);
  EXPECT_DOUBLE_EQ(cond->threshold, 5);
  EXPECT_EQ(std::get<SwitchAction>(s.rules[2].actions[0]).mode, "free");
  EXPECT_EQ(s.rules[2].origin.line, 39u);

  const auto* timer = std::get_if<TimerEvent>(&s.rules[3].trigger);
  ASSERT_NE(timer, nullptr);
  EXPECT_DOUBLE_EQ(timer->t_s, 18);
  ASSERT_EQ(s.rules[3].actions.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<StopAction>(s.rules[3].actions[0]));

  // The files read: the script and its include.
  ASSERT_EQ(s.sources.size(), 2u);
  EXPECT_EQ(s.sources[0], test::source_dir() / "scripts/demo.vfx");
  EXPECT_EQ(s.sources[1], test::source_dir() / "scripts/common/phantom.vfx");
}

constexpr const char* kPrelude =
    "include \"common/phantom.vfx\"\n"
    "device master = sim_master()\n"
    "device slave = sim_slave(environment: tissue)\n";

CompileResult compile_with_prelude(const std::string& body) {
  return test::compile(std::string(kPrelude) + body);
}

TEST(Compiler, CompositionNodesAndAnonymousInstances) {
  const CompileResult r = compile_with_prelude(
      "fixture both = surface_following(surface) + curve_following(path) +\n"
      "               scale(gate(surface_following(surface, normal_force: 0.5 N), within: 5 mm),\n"
      "                     0.5)\n"
      "mode m = position_following(fixtures: priority(both, wall(point: (0, 0, 1) cm)))\n");
  ASSERT_TRUE(r.ok()) << r.render();
  const SceneSpec& s = *r.spec;
  ASSERT_EQ(s.fixtures.size(), 4u);
  EXPECT_EQ(s.fixtures[0].name, "both.surface_following#1");
  EXPECT_EQ(s.fixtures[1].name, "both.curve_following#1");
  EXPECT_EQ(s.fixtures[2].name, "both.surface_following#2");
  EXPECT_EQ(s.fixtures[3].name, "m.wall#1");
  // Children before parents.
  for (uint32_t i = 0; i < s.nodes.size(); ++i)
    for (uint32_t c : s.nodes[i].children) EXPECT_LT(c, i);
  const CompositionNode& root = s.nodes.at(*s.modes.at(0).fixtures);
  EXPECT_EQ(root.op, Op::kPriority);
  ASSERT_EQ(root.children.size(), 2u);
  const CompositionNode& both = s.nodes[root.children[0]];
  EXPECT_EQ(both.op, Op::kSum);
  ASSERT_EQ(both.children.size(), 3u);
  const CompositionNode& scale = s.nodes[both.children[2]];
  EXPECT_EQ(scale.op, Op::kScale);
  EXPECT_DOUBLE_EQ(scale.factor, 0.5);
  const CompositionNode& gate = s.nodes[scale.children.at(0)];
  EXPECT_EQ(gate.op, Op::kGate);
  EXPECT_DOUBLE_EQ(gate.distance_m, 0.005);
  EXPECT_DOUBLE_EQ(gate.hysteresis_m, 0.001);
  EXPECT_EQ(s.nodes[gate.children.at(0)].fixture, 2u);
  EXPECT_EQ(s.nodes[root.children[1]].op, Op::kFixture);
  EXPECT_EQ(s.nodes[root.children[1]].fixture, 3u);
}

TEST(Compiler, AFixtureNamedTwiceIsOneInstanceAndOneNode) {
  const CompileResult r = compile_with_prelude(
      "fixture hold = surface_following(surface)\n"
      "fixture alias = hold\n"
      "mode a = position_following(fixtures: hold)\n"
      "mode b = force_bias(fixtures: hold + alias)\n"
      "mode c = position_following(fixtures: gate(hold, within: 1 cm, hysteresis: 2 mm))\n");
  ASSERT_TRUE(r.ok()) << r.render();
  const SceneSpec& s = *r.spec;
  ASSERT_EQ(s.fixtures.size(), 1u);
  EXPECT_EQ(s.modes[0].fixtures, std::optional<uint32_t>(0));
  const CompositionNode& sum = s.nodes.at(*s.modes[1].fixtures);
  EXPECT_EQ(sum.children, (std::vector<uint32_t>{0, 0}));
  const CompositionNode& gate = s.nodes.at(*s.modes[2].fixtures);
  EXPECT_DOUBLE_EQ(gate.distance_m, 0.01);
  EXPECT_DOUBLE_EQ(gate.hysteresis_m, 0.002);
  EXPECT_EQ(s.start_mode, "");  // no start: the first mode
}

TEST(Compiler, Settings) {
  const CompileResult r = compile_with_prelude(
      "rate 2.5 kHz\nramp 200 ms\nwatchdog 30 ms\nmode m = position_following()\n"
      "plugins \"../build/plugins\"\nplugins \"../build/plugins\"\n");
  ASSERT_TRUE(r.ok()) << r.render();
  EXPECT_DOUBLE_EQ(r.spec->rate_hz, 2500);
  EXPECT_DOUBLE_EQ(r.spec->ramp_s, 0.2);
  EXPECT_DOUBLE_EQ(r.spec->watchdog_s, 0.03);
  ASSERT_EQ(r.spec->plugin_dirs.size(), 1u);
  EXPECT_EQ(r.spec->plugin_dirs[0], test::source_dir() / "build/plugins");
}

// A stand-in for --simulate: bound like a device, kept apart from it, and
// swapped in by use_simulated_devices.
TEST(Compiler, SimulateStandIns) {
  const CompileResult r = compile_with_prelude(
      "simulate master = sim_master(trajectory: \"circle\", radius: 1 cm)\n"
      "mode m = position_following()\n");
  ASSERT_TRUE(r.ok()) << r.render();
  SceneSpec s = *r.spec;
  ASSERT_TRUE(s.master_sim);
  EXPECT_FALSE(s.slave_sim);
  EXPECT_EQ(s.master_sim->plugin.plugin, "sim_master");
  const ParamValue* radius = param(s.master_sim->plugin, "radius");
  ASSERT_NE(radius, nullptr);
  EXPECT_DOUBLE_EQ(radius->number, 0.01);
  EXPECT_EQ(param(s.master->plugin, "radius"), nullptr) << "the device keeps its own parameters";
  const std::vector<std::string> swapped = use_simulated_devices(s);
  ASSERT_EQ(swapped.size(), 1u);
  EXPECT_EQ(swapped[0], "master: sim_master -> sim_master");
  ASSERT_NE(param(s.master->plugin, "radius"), nullptr);
  EXPECT_EQ(s.slave->plugin.plugin, "sim_slave");
  EXPECT_TRUE(use_simulated_devices(s).empty()) << "swapped once";
}

TEST(Compiler, ModelsAndCurves) {
  const CompileResult r = test::compile(
      "model a = mesh(\"../assets/x.stl\", units: um, backend: embree)\n"
      "model b = mesh(\"/abs/y.ply\", units: \u00b5m, backend: cgal)\n"
      "curve c = curve(\"./p.csv\", units: m, fit: bernstein, order: 7)\n"
      "curve d = curve(\"p.csv\", units: cm, on: b, fit: polyline)\n"
      "device master = sim_master()\n"
      "mode m = position_following(fixtures: surface_following(a) + surface_following(b) +\n"
      "                                      curve_following(c, surface: a) +\n"
      "                                      curve_following(d, surface: b))\n");
  ASSERT_TRUE(r.ok()) << r.render();
  const SceneSpec& s = *r.spec;
  EXPECT_EQ(s.surfaces[0].source.path, test::source_dir() / "assets/x.stl");
  EXPECT_DOUBLE_EQ(s.surfaces[0].source.metres_per_unit, 1e-6);
  EXPECT_EQ(s.surfaces[0].source.units_name, "um");
  EXPECT_EQ(s.surfaces[0].source.backend, model::SurfaceBackend::kEmbree);
  EXPECT_EQ(s.surfaces[1].source.path, "/abs/y.ply");
  EXPECT_EQ(s.surfaces[1].source.units_name, "\u00b5m");
  EXPECT_EQ(s.surfaces[1].source.backend, model::SurfaceBackend::kCgal);
  EXPECT_EQ(s.curves[0].source.path, test::source_dir() / "scripts/p.csv");
  EXPECT_DOUBLE_EQ(s.curves[0].source.metres_per_unit, 1);
  EXPECT_EQ(s.curves[0].source.fit, model::CurveFit::kBernstein);
  EXPECT_EQ(s.curves[0].source.bernstein_order, 7);
  EXPECT_EQ(s.curves[0].source.on_surface, "");
  EXPECT_DOUBLE_EQ(s.curves[1].source.metres_per_unit, 0.01);
  EXPECT_EQ(s.curves[1].source.on_surface, "b");
  EXPECT_EQ(s.curves[1].source.fit, model::CurveFit::kPolyline);
}

TEST(Compiler, RulesOfEveryKind) {
  const std::string common =
      "mode a = position_following()\n"
      "mode b = autonomous_scan(surface)\n"
      "start b\n"
      "on button(slave, 9) in a, b -> b\n"
      "on pedal(\"clutch\") -> a\n"
      "on pedal(\"gripper\") -> stop\n"
      "on timer(1.5 s) -> b\n"
      "on distance(master, path) <= 2 mm -> a\n"
      "on distance(slave, tissue) < 1 cm -> a\n"
      "on speed(slave) > 1 cm/s -> stop\n";
  const CompileResult r = compile_with_prelude(common + "on time >= 1 min_is_not_a_unit -> stop\n");
  ASSERT_FALSE(r.ok());
  const CompileResult ok = compile_with_prelude(common +
                                                "on time >= 60 s -> stop\n"
                                                "on mode_time > 500 ms in b -> a\n"
                                                "on done(b) -> update(surface, path, from: b) -> a\n");
  ASSERT_TRUE(ok.ok()) << ok.render();
  const std::vector<RuleSpec>& rules = ok.spec->rules;
  ASSERT_EQ(rules.size(), 10u);
  EXPECT_EQ(std::get<ButtonEvent>(rules[0].trigger).device, "slave");
  EXPECT_EQ(std::get<ButtonEvent>(rules[0].trigger).bit, 9u);
  EXPECT_EQ(rules[0].in_modes, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(1u << std::get<ButtonEvent>(rules[1].trigger).bit, VFIX_BUTTON_CLUTCH);
  EXPECT_EQ(1u << std::get<ButtonEvent>(rules[2].trigger).bit, VFIX_BUTTON_GRIPPER);
  EXPECT_TRUE(std::holds_alternative<StopAction>(rules[2].actions[0]));
  EXPECT_DOUBLE_EQ(std::get<TimerEvent>(rules[3].trigger).t_s, 1.5);
  const Condition& d = std::get<Condition>(rules[4].trigger);
  EXPECT_EQ(d.quantity, Quantity::kDistance);
  EXPECT_EQ(d.device, "master");
  EXPECT_EQ(d.model, "path");
  EXPECT_EQ(d.compare, Compare::kLessEqual);
  EXPECT_DOUBLE_EQ(d.threshold, 0.002);
  EXPECT_EQ(std::get<Condition>(rules[5].trigger).compare, Compare::kLess);
  EXPECT_EQ(std::get<Condition>(rules[6].trigger).quantity, Quantity::kSpeed);
  EXPECT_DOUBLE_EQ(std::get<Condition>(rules[6].trigger).threshold, 0.01);
  EXPECT_EQ(std::get<Condition>(rules[7].trigger).quantity, Quantity::kTime);
  EXPECT_EQ(std::get<Condition>(rules[7].trigger).compare, Compare::kGreaterEqual);
  EXPECT_EQ(std::get<Condition>(rules[8].trigger).quantity, Quantity::kModeTime);
  ASSERT_EQ(rules[9].actions.size(), 2u);
  const UpdateAction& u = std::get<UpdateAction>(rules[9].actions[0]);
  EXPECT_EQ(u.surface, "surface");
  EXPECT_EQ(u.curves, std::vector<std::string>{"path"});
  EXPECT_EQ(u.from_mode, "b");
  EXPECT_EQ(std::get<SwitchAction>(rules[9].actions[1]).mode, "a");
  EXPECT_EQ(ok.spec->start_mode, "b");
}

TEST(Compiler, UpdateNamesItsRegistrationMethod) {
  const std::string common =
      "mode a = position_following()\n"
      "mode b = autonomous_scan(surface)\n"
      "start b\n";
  const CompileResult ok = compile_with_prelude(common +
                                                "on done(b) -> update(surface, path, from: b, method: cpd) -> a\n"
                                                "on timer(9 s) -> update(surface, from: b)\n");
  ASSERT_TRUE(ok.ok()) << ok.render();
  EXPECT_EQ(std::get<UpdateAction>(ok.spec->rules[0].actions[0]).method, "cpd");
  EXPECT_EQ(std::get<UpdateAction>(ok.spec->rules[1].actions[0]).method, "");  // the live default
  // Every live method of core's table is a choice; the others are not.
  for (const RegisterMethodInfo& m : register_methods()) {
    const CompileResult r = compile_with_prelude(
        common + "on done(b) -> update(surface, from: b, method: " + m.name + ")\n");
    EXPECT_EQ(r.ok(), m.live) << m.name << "\n" << r.render();
    if (!m.live) {
      EXPECT_NE(r.render().find(std::string("method ") + m.name + " is not offered to update()"),
                std::string::npos)
          << r.render();
    }
  }
  const auto error_of = [&](const std::string& method) {
    const CompileResult r =
        compile_with_prelude(common + "on done(b) -> update(surface, from: b, method: " + method + ")\n");
    EXPECT_FALSE(r.ok()) << method;
    return r.render();
  };
  EXPECT_NE(error_of("surfce").find("unknown method 'surfce'"), std::string::npos) << error_of("surfce");
  EXPECT_NE(error_of("surfce").find("did you mean 'surface'?"), std::string::npos) << error_of("surfce");
  EXPECT_NE(error_of("\"surface\"").find("method is written without quotes"), std::string::npos)
      << error_of("\"surface\"");
  EXPECT_NE(error_of("cpd, method: rigid").find("'method' is given twice"), std::string::npos)
      << error_of("cpd, method: rigid");
  EXPECT_NE(error_of("3 mm").find("method expects cpd, rigid, surface, partial_cpd or nicp"),
            std::string::npos)
      << error_of("3 mm");
}

TEST(Compiler, ConstantsOfEveryKind) {
  const CompileResult r = compile_with_prelude(
      "let k = 0.8 N/mm\nlet k2 = k\nlet where = (20, 30, 13) mm\nlet name = \"circle\"\n"
      "let yes = true\nlet scale_by = 0.5\n"
      "device nothing = sim_master()\n");
  ASSERT_FALSE(r.ok());  // a device named by something else than its role
  const CompileResult ok = test::compile(
      "let k = 0.8 N/mm\nlet k2 = k\nlet where = (20, 30, 13) mm\nlet name = \"circle\"\n"
      "let yes = true\nlet half = 0.5\n"
      "model surface = mesh(\"a.stl\", units: mm)\n"
      "device master = sim_master(trajectory: name, centre: where)\n"
      "mode m = position_following(anchor: yes, scale: half,\n"
      "                            fixtures: surface_following(surface, stiffness: k2))\n");
  ASSERT_TRUE(ok.ok()) << ok.render();
  const SceneSpec& s = *ok.spec;
  EXPECT_EQ(param(s.master->plugin, "trajectory")->text, "circle");
  EXPECT_DOUBLE_EQ(param(s.master->plugin, "centre")->vec[0], 0.02);
  EXPECT_DOUBLE_EQ(param(s.modes[0].plugin, "anchor")->number, 1);
  EXPECT_DOUBLE_EQ(param(s.modes[0].plugin, "scale")->number, 0.5);
  EXPECT_DOUBLE_EQ(param(s.fixtures[0].plugin, "stiffness")->number, 800);
}

TEST(Compiler, PositionalModelsBindInSchemaOrder) {
  // curve_following(path, surface): the first CURVE, then the first MODEL.
  const CompileResult r = compile_with_prelude(
      "fixture f = curve_following(path, tissue)\n"
      "fixture g = curve_following(tissue, curve: path)\n"
      "mode m = position_following(fixtures: f + g)\n");
  ASSERT_TRUE(r.ok()) << r.render();
  EXPECT_EQ(param(r.spec->fixtures[0].plugin, "curve")->text, "path");
  EXPECT_EQ(param(r.spec->fixtures[0].plugin, "surface")->text, "tissue");
  EXPECT_EQ(param(r.spec->fixtures[1].plugin, "surface")->text, "tissue");
}

TEST(Compiler, ADefaultModelThatExistsNeedsNoArgument) {
  // surface_following's surface defaults to "surface", which phantom.vfx defines.
  const CompileResult r =
      compile_with_prelude("mode m = position_following(fixtures: surface_following())\n");
  ASSERT_TRUE(r.ok()) << r.render();
  EXPECT_EQ(param(r.spec->fixtures[0].plugin, "surface"), nullptr);  // left to the default
}

TEST(Compiler, ErrorsGiveNoSpec) {
  const CompileResult r = compile_with_prelude("mode m = position_following(scale: 9)\n");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error_count, 1u);
}

TEST(Compiler, WarningsKeepTheSpec) {
  const CompileResult r =
      compile_with_prelude("fixture spare = surface_following()\nmode m = position_following()\n");
  ASSERT_TRUE(r.ok()) << r.render();
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].severity, Severity::kWarning);
  EXPECT_EQ(r.diagnostics[0].summary, "fixture 'spare' is defined but never used");
  // Not for the included phantom.vfx's path, which this script leaves alone.
}

}  // namespace
}  // namespace vfix::dsl

namespace vfix::dsl {
namespace {

TEST(Compiler, OneMistakeOneMessage) {
  // A misspelt model: not also "missing argument 'surface'" (its default).
  CompileResult r = test::compile(
      "model phantom = mesh(\"a.stl\", units: mm)\n"
      "device master = sim_master()\n"
      "fixture hold = surface_following(phantm)\n"
      "mode m = position_following(fixtures: hold)\n");
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].summary, "unknown identifier 'phantm'");
  EXPECT_EQ(r.diagnostics[0].detail, "did you mean 'phantom'?");

  // A definition that failed is poisoned: its uses say nothing more.
  r = test::compile(
      "device master = sim_master()\n"
      "fixture hold = surface_folowing(phantom)\n"
      "mode m = position_following(fixtures: hold + scale(hold, 0.5))\n"
      "mode n = position_following(fixtures: hold)\n");
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].summary, "unknown fixture plugin 'surface_folowing'");

  // A plugin's unknown name does not make its models unused.
  r = test::compile(
      "model phantom = mesh(\"a.stl\", units: mm)\n"
      "device master = sim_master()\n"
      "mode m = position_folowing(fixtures: surface_following(phantom))\n");
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics.size(), 1u) << r.render();
}

}  // namespace
// mesh() and curve() name files that must exist and be readable regular
// files; each mistake is reported at its string, all in one pass.
TEST(Compiler, AssetFilesMustExist) {
  const std::string text =
      "device master = sim_master()\n"
      "model a = mesh(\"../assets/phantom.stl\", units: mm)\n"
      "model b = mesh(\"../assets/no-such-mesh.stl\", units: mm)\n"
      "model c = mesh(\"../assets\", units: mm)\n"
      "curve p = curve(\"../assets/no-such-path.csv\", units: mm, on: a)\n"
      "mode m = position_following(fixtures: surface_following(a) + surface_following(b) +\n"
      "                            surface_following(c) + curve_following(p, surface: a))\n";
  const CompileResult r =
      compile_text(text, test::source_dir() / "scripts" / "files.vfx", test::bundled_plugins());
  ASSERT_FALSE(r.ok());
  const std::string out = r.render();
  EXPECT_NE(out.find("files.vfx:3:16: error: cannot read '../assets/no-such-mesh.stl': no such file"),
            std::string::npos) << out;
  EXPECT_NE(out.find("files.vfx:4:16: error: cannot read '../assets': it is a directory, not a regular file"),
            std::string::npos) << out;
  EXPECT_NE(out.find("files.vfx:5:17: error: cannot read '../assets/no-such-path.csv': no such file"),
            std::string::npos) << out;
  EXPECT_EQ(out.find("files.vfx:2:"), std::string::npos) << "the shipped phantom exists\n" << out;
  EXPECT_EQ(r.error_count, 3u) << out;
}

}  // namespace vfix::dsl
