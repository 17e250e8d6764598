#include "plugin/names.hpp"
#include "plugin/schema.hpp"

#include "handmade.hpp"  // tests/plugins/broken: a valid hand-built descriptor

#include <vfix/sdk.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

namespace vfix::plugin {
namespace {

using ::testing::ElementsAre;
using Errors = std::vector<std::string>;

constexpr double kInf = std::numeric_limits<double>::infinity();

// What the loader checks of one plugin: its descriptor and the table its
// get_interface gives for the kind's id.
Errors check(const handmade::Plugin& p) {
  const std::string id(interface_id(p.desc.kind));
  return validate_descriptor(p.desc, id.empty() ? nullptr : p.get_interface(id.c_str()));
}

// A descriptor whose parameters the test replaces.
struct WithParams {
  std::vector<vfix_param_desc> params;
  handmade::Plugin plugin = handmade::fixture("wall");
  vfix_plugin_descriptor& desc = plugin.desc;
  Errors check() {
    desc.params = params.data();
    desc.param_count = static_cast<uint32_t>(params.size());
    return plugin::check(plugin);
  }
};

vfix_param_desc real(const char* name, const char* unit, double def, double min, double max) {
  return handmade::real(name, unit, def, min, max);
}

TEST(Schema, HandmadeFixtureIsValid) {
  EXPECT_THAT(check(handmade::fixture("wall")), ElementsAre());
}

// The SDK's schema helpers must produce descriptors the loader accepts.
class SdkFixture final : public sdk::Fixture {
 public:
  static constexpr const char* kName = "sdk_fixture";
  static constexpr const char* kVersion = "0.1.0-dev+abc";
  static constexpr const char* kDescription = "Every SDK parameter kind.";
  static constexpr auto kParams = sdk::schema(
      sdk::real("stiffness", "N/m", 500, 0, 5000, "A spring."),
      sdk::real("damping", "N*s/m", 1, 0, 10, "A damper."),
      sdk::integer("count", 3, 0, 10, "How many."), sdk::boolean("on", true, "A switch."),
      sdk::text("label", "x", "A name."),
      sdk::vec3("offset", "m", 0, 0, 0.1, -1, 1, "An offset."));
  using Fixture::Fixture;
  uint32_t evaluate(const sdk::FixtureInput&, sdk::Elements) override { return 0; }
  vfix_fixture_info info() const override { return {}; }
};

class SdkDevice final : public sdk::Device {
 public:
  static constexpr const char* kName = "sdk_device";
  static constexpr const char* kVersion = "2.0.0";
  static constexpr const char* kDescription = "A device.";
  static constexpr auto kParams = sdk::schema(sdk::real("max_force", "N", 5, 0, 10, "A limit."));
  using Device::Device;
  vfix_rw_status read(double, vfix_device_state&) override { return VFIX_RW_OK; }
  vfix_rw_status write(double, const vfix_device_command&) override { return VFIX_RW_OK; }
  vfix_device_info info() const override { return {}; }
};

TEST(Schema, SdkDescriptorsAreValid) {
  const vfix_plugin_descriptor* f = sdk::detail::descriptor_of<SdkFixture>();
  EXPECT_THAT(validate_descriptor(*f, sdk::FixtureGlue<SdkFixture>::get_interface(
                                          VFIX_FIXTURE_INTERFACE)),
              ElementsAre());
  const vfix_plugin_descriptor* d = sdk::detail::descriptor_of<SdkDevice>();
  EXPECT_THAT(validate_descriptor(*d, sdk::DeviceGlue<SdkDevice>::get_interface(
                                          VFIX_DEVICE_INTERFACE)),
              ElementsAre());
}

TEST(Schema, SizeComesFirstAndAlone) {
  handmade::Plugin d = handmade::fixture("");  // also a bad name: not reported
  d.desc.struct_size = 16;
  EXPECT_THAT(check(d), ElementsAre("descriptor struct_size 16 is smaller than ABI 2's " +
                                    std::to_string(sizeof(vfix_plugin_descriptor))));
  d = handmade::fixture("wall");
  d.desc.struct_size = sizeof(vfix_plugin_descriptor) + 64;  // a newer 2.x descriptor
  EXPECT_THAT(check(d), ElementsAre());
}

TEST(Schema, PluginName) {
  handmade::Plugin d = handmade::fixture(nullptr);
  EXPECT_THAT(check(d), ElementsAre("name is null"));
  d.desc.name = "";
  EXPECT_THAT(check(d), ElementsAre("name is empty"));
  d.desc.name = "Wall";
  EXPECT_THAT(check(d),
              ElementsAre("name 'Wall' is not snake_case (lowercase words joined by '_', "
                          "starting with a letter)"));
}

TEST(Schema, VersionAndDescription) {
  handmade::Plugin d = handmade::fixture("wall");
  d.desc.version = "1.0";
  d.desc.description = nullptr;
  EXPECT_THAT(check(d),
              ElementsAre("version '1.0' is not a semantic version (MAJOR.MINOR.PATCH)",
                          "description is null"));
  d.desc.version = nullptr;
  d.desc.description = "";
  EXPECT_THAT(check(d), ElementsAre("version is null", "description is empty"));
}

TEST(Schema, Kinds) {
  handmade::Plugin d = handmade::fixture("wall");
  d.desc.kind = VFIX_KIND_BEHAVIOR;
  // handmade::fixture's get_interface offers only the fixture table.
  EXPECT_THAT(check(d),
              ElementsAre("get_interface(\"vfix.behavior/1\") returned NULL: a behavior must "
                          "provide it"));
  d.desc.kind = 9;
  EXPECT_THAT(check(d),
              ElementsAre("kind 9 is unknown (expected 1 fixture, 2 behavior or 3 device)"));
  // A fixture's table asked for as a device's is missing.
  d.desc.kind = VFIX_KIND_DEVICE;
  EXPECT_THAT(check(d),
              ElementsAre("get_interface(\"vfix.device/2\") returned NULL: a device must "
                          "provide it"));
}

TEST(Schema, InterfaceTable) {
  handmade::Plugin d = handmade::fixture("wall");
  d.get_interface = [](const char*) -> const void* {
    static const vfix_fixture_api small{8, 0, nullptr, nullptr, nullptr};
    return &small;
  };
  EXPECT_THAT(check(d),
              ElementsAre("interface \"vfix.fixture/1\" struct_size 8 is smaller than its first "
                          "version's " +
                          std::to_string(sizeof(vfix_fixture_api))));
  d.get_interface = [](const char*) -> const void* {
    static const vfix_fixture_api holes{sizeof(vfix_fixture_api), 0, nullptr, nullptr, nullptr};
    return &holes;
  };
  EXPECT_THAT(check(d),
              ElementsAre("interface \"vfix.fixture/1\": evaluate is null",
                          "interface \"vfix.fixture/1\": set_param is null",
                          "interface \"vfix.fixture/1\": get_info is null"));
}

TEST(Schema, DeviceSetParamMayBeNullOnlyWithoutRuntimeParameters) {
  vfix_plugin_descriptor d = *sdk::detail::descriptor_of<SdkDevice>();
  vfix_device_api api = *static_cast<const vfix_device_api*>(
      sdk::DeviceGlue<SdkDevice>::get_interface(VFIX_DEVICE_INTERFACE));
  api.set_param = nullptr;
  EXPECT_THAT(validate_descriptor(d, &api),
              ElementsAre("interface \"vfix.device/2\": set_param is null but a parameter is "
                          "flagged VFIX_PARAM_FLAG_RUNTIME"));
  vfix_param_desc fixed = SdkDevice::kParams[0];
  fixed.flags = 0;
  d.params = &fixed;
  EXPECT_THAT(validate_descriptor(d, &api), ElementsAre());
}

TEST(Schema, AnAbi2DeviceNeedsItsErrorPath) {
  vfix_plugin_descriptor d = *sdk::detail::descriptor_of<SdkDevice>();
  vfix_device_api api = *static_cast<const vfix_device_api*>(
      sdk::DeviceGlue<SdkDevice>::get_interface(VFIX_DEVICE_INTERFACE));
  api.cleanup = nullptr;
  api.on_error = nullptr;
  EXPECT_THAT(validate_descriptor(d, &api),
              ElementsAre("interface \"vfix.device/2\": cleanup is null",
                          "interface \"vfix.device/2\": on_error is null"));
  // An ABI 1 table has neither, and ends before get_link_stats at 1.0.
  api.struct_size = static_cast<uint32_t>(offsetof(vfix_device_api, get_link_stats));
  EXPECT_THAT(validate_descriptor(d, &api, 1), ElementsAre());
}

TEST(Schema, ParamsNullWithACount) {
  handmade::Plugin d = handmade::fixture("wall");
  d.desc.param_count = 2;
  EXPECT_THAT(check(d), ElementsAre("params is null but param_count is 2"));
}

TEST(Schema, ParameterNames) {
  WithParams w;
  w.params = {real(nullptr, "m", 0, 0, 1), real("", "m", 0, 0, 1), real("Height", "m", 0, 0, 1),
              real("k", "N/m", 0, 0, 1), real("k", "N/m", 0, 0, 1)};
  EXPECT_THAT(w.check(), ElementsAre("parameter #0: name is null", "parameter #1: name is empty",
                                     "parameter 'Height': name is not snake_case",
                                     "parameter 'k' is declared twice (#3 and #4)"));
}

TEST(Schema, ParameterTypesAndFlags) {
  WithParams w;
  w.params = {real("a", "", 0, 0, 1), real("b", "", 0, 0, 1), real("c", "", 0, 0, 1),
              real("d", "", 0, 0, 1), real("e", "", 0, 0, 1)};
  w.params[0].type = 0;
  w.params[1].type = VFIX_PARAM_MODEL;
  w.params[1].default_string = nullptr;
  w.params[2].type = VFIX_PARAM_CURVE;
  w.params[2].default_string = nullptr;
  w.params[3].flags = 0x6;
  w.params[4].type = VFIX_PARAM_MODEL;  // default "": binds no model, accepted
  w.params[4].default_string = "";
  EXPECT_THAT(w.check(),
              ElementsAre("parameter 'a': type 0 is unknown (expected real, int, bool, string, "
                          "vec3, model or curve)",
                          "parameter 'b': a model parameter needs default_string (a model "
                          "name, or \"\" for none)",
                          "parameter 'c': a curve parameter needs default_string (a model "
                          "name, or \"\" for none)",
                          "parameter 'd': flags 0x6 has unknown bits"));
}

TEST(Schema, Units) {
  WithParams w;
  w.params = {real("x", "furlong", 1, 0, 10), real("k", "N/mm", 1, 0, 10),
              real("v", "N/furlong", 1, 0, 10), real("bad", "N//m", 1, 0, 10),
              real("a", "deg", 0, 0, 1), real("n", nullptr, 0, 0, 1),
              real("fine", "N*s/m", 0, 0, 1), real("plain", "", 0, 0, 1)};
  EXPECT_THAT(w.check(),
              ElementsAre("unit 'furlong' of parameter 'x' is unknown",
                          "unit 'N/mm' of parameter 'k' is not coherent SI: declare 'N/m' and "
                          "let the host convert",
                          "unit 'N/furlong' of parameter 'v' is unknown: 'furlong' is not a unit "
                          "symbol",
                          "unit 'N//m' of parameter 'bad' is malformed: expected a unit symbol, "
                          "got '/'",
                          "unit 'deg' of parameter 'a' is not coherent SI: declare 'rad' and let "
                          "the host convert",
                          "parameter 'n': unit is null (use \"\" for none)"));
}

TEST(Schema, UnitlessTypesHaveNoUnit) {
  WithParams w;
  vfix_param_desc flag = sdk::boolean("on", true, "A switch.");
  flag.unit = "m";
  vfix_param_desc label = sdk::text("label", "x", "A name.");
  label.unit = "N";
  w.params = {flag, label, sdk::integer("rate", 1000, 1, 10000, "A rate.")};
  w.params[2].unit = "Hz";  // an integer may carry a unit
  EXPECT_THAT(w.check(), ElementsAre("parameter 'on': a bool has no unit, got 'm'",
                                     "parameter 'label': a string has no unit, got 'N'"));
}

TEST(Schema, RangesAndDefaults) {
  WithParams w;
  w.params = {real("stiffness", "N/m", 9000, 0, 5000), real("lo", "m", 0, 5, 1),
              real("inf", "m", 0, -kInf, 1), real("nan_default", "m", std::nan(""), 0, 1),
              real("edge", "m", 1, 0, 1)};
  EXPECT_THAT(w.check(), ElementsAre("parameter 'stiffness': default 9000 N/m is outside "
                                     "[0, 5000] N/m",
                                     "parameter 'lo': min 5 is greater than max 1",
                                     "parameter 'inf': min is not finite",
                                     "parameter 'nan_default': default is not finite"));
}

TEST(Schema, IntegerBoolStringAndVectorValues) {
  WithParams w;
  vfix_param_desc count = sdk::integer("count", 2.5, 0, 10.5, "How many.");
  vfix_param_desc flag = sdk::boolean("on", true, "A switch.");
  flag.default_value = 2;
  vfix_param_desc label = sdk::text("label", nullptr, "A name.");
  vfix_param_desc offset = sdk::vec3("offset", "m", 0, 3, 0, -1, 1, "An offset.");
  w.params = {count, flag, label, offset};
  EXPECT_THAT(w.check(), ElementsAre("parameter 'count': max 10.5 is not an integer",
                                     "parameter 'count': default 2.5 is not an integer",
                                     "parameter 'on': default 2 of a bool is neither 0 nor 1",
                                     "parameter 'label': default_string is null",
                                     "parameter 'offset': default[1] 3 m is outside [-1, 1] m"));
}

TEST(Schema, Docs) {
  WithParams w;
  w.params = {real("a", "", 0, 0, 1), real("b", "", 0, 0, 1)};
  w.params[0].doc = nullptr;
  w.params[1].doc = "";
  EXPECT_THAT(w.check(), ElementsAre("parameter 'a': doc is null", "parameter 'b': doc is empty"));
}

TEST(Schema, EveryProblemIsReported) {
  WithParams w;
  w.desc.name = "Bad";
  w.desc.version = "x";
  w.params = {real("k", "furlong", 9, 0, 1)};
  w.params[0].doc = nullptr;
  EXPECT_EQ(w.check().size(), 5u);
}

}  // namespace
}  // namespace vfix::plugin

namespace vfix::plugin {
namespace {

// DeviceGlue::get_info writes no more than the host has room for, as
// FixtureGlue::get_info does: a host built against an older, smaller
// vfix_device_info must not have its stack overwritten.
class InfoDevice final : public sdk::Device {
 public:
  static constexpr const char* kName = "info_device";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A device with info.";
  static constexpr auto kParams = sdk::schema();
  using Device::Device;
  vfix_rw_status read(double, vfix_device_state&) override { return VFIX_RW_OK; }
  vfix_rw_status write(double, const vfix_device_command&) override { return VFIX_RW_OK; }
  vfix_device_info info() const override {
    return vfix_device_info{sizeof(vfix_device_info), VFIX_ROLE_MASTER, VFIX_CMD_SERVO_CF, 0, 7.0,
                            0.03};
  }
};

TEST(SdkGlue, DeviceInfoHonoursTheHostsStructSize) {
  vfix_host host{};
  host.struct_size = sizeof host;
  sdk::Context ctx{&host, InfoDevice::kParams.data(), 0, nullptr};
  InfoDevice dev(ctx);
  sdk::Device* self = &dev;
  struct {
    vfix_device_info info;
    unsigned char guard[8];
  } out;
  std::memset(&out, 0xAB, sizeof out);
  constexpr uint32_t kSmall = offsetof(vfix_device_info, max_force);  // before max_force
  out.info.struct_size = kSmall;
  sdk::DeviceGlue<InfoDevice>::get_info(self, &out.info);
  EXPECT_EQ(out.info.struct_size, kSmall);
  EXPECT_EQ(out.info.role, static_cast<uint32_t>(VFIX_ROLE_MASTER));
  const auto* bytes = reinterpret_cast<const unsigned char*>(&out.info);
  for (std::size_t i = kSmall; i < sizeof out; ++i) EXPECT_EQ(bytes[i], 0xAB) << "byte " << i;
  // A host that says 0 predates the field: it gets the whole struct.
  out.info.struct_size = 0;
  sdk::DeviceGlue<InfoDevice>::get_info(self, &out.info);
  EXPECT_EQ(out.info.struct_size, sizeof(vfix_device_info));
  EXPECT_EQ(out.info.max_force, 7.0);
  EXPECT_EQ(out.guard[0], 0xAB);
}

}  // namespace
}  // namespace vfix::plugin
