// The vfix C++ plugin SDK: one class and one macro per plugin, and one
// macro for a library of several (VFIX_PLUGINS(A, B, C)).
//
//   #include <vfix/sdk.hpp>
//   class Wall final : public vfix::sdk::Fixture {
//    public:
//     static constexpr const char* kName = "wall";
//     static constexpr const char* kVersion = "1.0.0";
//     static constexpr const char* kDescription = "A plane the tool cannot enter.";
//     static constexpr auto kParams = vfix::sdk::schema(
//         vfix::sdk::real("stiffness", "N/m", 500, 0, 5000, "Spring into the wall."));
//     static constexpr uint32_t kStiffness = vfix::sdk::index_of(kParams, "stiffness");
//     using Fixture::Fixture;
//     uint32_t evaluate(const vfix::sdk::FixtureInput&, vfix::sdk::Elements) override;
//     vfix_fixture_info info() const override;
//   };
//   VFIX_FIXTURE_PLUGIN(Wall)          // or, several in one library: VFIX_PLUGINS(Wall, Groove)
//
// The SDK is header-only, in parts by concern (each under <vfix/sdk/>):
//   params.hpp       schemas, sdk::Error and sdk::Fault, Params
//   models.hpp       the scene's surfaces and curves
//   plugin_base.hpp  what every plugin class derives from
//   fixture.hpp, device.hpp, behavior.hpp   the three kinds
//   glue.hpp         the C tables, the factory and the entry (and a device's
//                    optional check_scene, <vfix/device_check.h>)
//   entry.hpp        the macros
// and this one header includes them all: a plugin links nothing of the
// engine. It turns the C ABI of <vfix/abi.h> into virtual calls, keeps
// parameters in atomics so that set_param is safe while the haptic thread
// evaluates, tracks the device lifecycle and its error path, and catches
// every exception at the ABI boundary.
#pragma once

#include <vfix/abi.h>
#include <vfix/device_check.h>
#include <vfix/frames.hpp>
#include <vfix/sdk/params.hpp>
#include <vfix/sdk/models.hpp>
#include <vfix/sdk/plugin_base.hpp>
#include <vfix/sdk/fixture.hpp>
#include <vfix/sdk/device.hpp>
#include <vfix/sdk/guard.hpp>
#include <vfix/sdk/behavior.hpp>
#include <vfix/sdk/glue.hpp>
#include <vfix/sdk/entry.hpp>
