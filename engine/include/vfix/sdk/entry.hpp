// <vfix/sdk/entry.hpp>: the macros that export a library's entry.
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/sdk/glue.hpp>

// The library's one exported symbol (VFIX_ENTRY_SYMBOL) for the classes
// given, in that order: fixtures, devices and behaviours in any mix, each
// of its kind by its base class. Use once per library:
//   VFIX_PLUGINS(Wall, Standoff, Press)
#define VFIX_PLUGINS(...)                                                   \
  extern "C" VFIX_EXPORT const vfix_entry* vfix_get_entry(void) {           \
    return ::vfix::sdk::detail::Library<__VA_ARGS__>::entry();              \
  }

// One class per library, its kind checked: the same as VFIX_PLUGINS(Class).
#define VFIX_FIXTURE_PLUGIN(Class)                                            \
  static_assert(std::is_base_of_v<::vfix::sdk::Fixture, Class>,               \
                #Class " is not a vfix::sdk::Fixture");                       \
  VFIX_PLUGINS(Class)
#define VFIX_DEVICE_PLUGIN(Class)                                             \
  static_assert(std::is_base_of_v<::vfix::sdk::Device, Class>,                \
                #Class " is not a vfix::sdk::Device");                        \
  VFIX_PLUGINS(Class)
#define VFIX_BEHAVIOR_PLUGIN(Class)                                           \
  static_assert(std::is_base_of_v<::vfix::sdk::Behavior, Class>,              \
                #Class " is not a vfix::sdk::Behavior");                      \
  VFIX_PLUGINS(Class)

// Before VFIX_PLUGINS: plugin Class hands out the table `GetInterface(id)`
// returns (a function `const void* (const char* id)`) instead of its
// kind's glue. For hand-made tables over some of the glue's functions.
#define VFIX_PLUGIN_INTERFACE(Class, GetInterface)                            \
  template <>                                                                 \
  struct vfix::sdk::detail::InterfaceOf<Class> {                              \
    static const void* get(const char* id) { return GetInterface(id); }      \
  };
