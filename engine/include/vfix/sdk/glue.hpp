// <vfix/sdk/glue.hpp>: the C function tables over the SDK classes, the
// plugin factory and the entry (what the macros of <vfix/sdk/entry.hpp>
// expand to). Every exception stops here, at the ABI boundary.
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/device_check.h>
#include <vfix/frames.hpp>
#include <vfix/sdk/behavior.hpp>
#include <vfix/sdk/device.hpp>
#include <vfix/sdk/fixture.hpp>
#include <vfix/sdk/plugin_base.hpp>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <type_traits>

namespace vfix::sdk {

// ---------------------------------------------------------------------------
// ABI glue: the C tables over the classes (what the macros expand to)
// ---------------------------------------------------------------------------

namespace detail {

inline void write_error(char* error, std::size_t size, const char* text) {
  if (error != nullptr && size > 0) std::snprintf(error, size, "%s", text);
}

template <class T, class Base>
void* create(const vfix_host* host, const vfix_param_value* values, char* error,
             std::size_t error_size) {
  try {
    Context ctx{host, T::kParams.data(), static_cast<uint32_t>(T::kParams.size()), values};
    Base* p = new T(ctx);
    return p;
  } catch (const std::exception& e) {
    write_error(error, error_size, e.what());
  } catch (...) {
    write_error(error, error_size, "unknown exception in constructor");
  }
  return nullptr;
}

template <class Base>
void destroy(void* instance) {
  delete static_cast<Base*>(instance);
}

}  // namespace detail

template <class T>
struct FixtureGlue {
  static uint32_t evaluate(void* self, const vfix_fixture_input* in, vfix_vf_element* out,
                           uint32_t capacity) {
    try {
      FixtureInput fi{in->t, as_vec3(in->p_WT), as_mat3(in->R_WT), as_vec3(in->v_WT_W),
                      as_vec3(in->w_WT_W)};
      const uint32_t n = static_cast<Fixture*>(self)->evaluate(fi, Elements(out, capacity));
      return n <= capacity ? n : capacity;
    } catch (...) {
      return 0;  // a fault: the conformance suite reports the throw itself
    }
  }
  static int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error,
                           std::size_t error_size) {
    try {
      return static_cast<Fixture*>(self)->params().set(index, *v, error, error_size) ? 0 : 1;
    } catch (...) {
      detail::write_error(error, error_size, "exception in set_param");
      return 1;
    }
  }
  static void get_info(void* self, vfix_fixture_info* out) {
    // The host says how much room it has in struct_size; a host that leaves
    // it 0 predates the field and gets the ABI 1.0 fields.
    constexpr std::size_t kV10 = offsetof(vfix_fixture_info, flags);
    const std::size_t asked = out->struct_size == 0 ? kV10 : out->struct_size;
    const std::size_t room = asked < sizeof(vfix_fixture_info) ? asked : sizeof(vfix_fixture_info);
    vfix_fixture_info i{};
    try {
      i = static_cast<Fixture*>(self)->info();
    } catch (...) {
      i = vfix_fixture_info{};
    }
    i.struct_size = static_cast<uint32_t>(room);
    std::memcpy(out, &i, room);
  }
  static const void* get_interface(const char* id) {
    static const vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &evaluate, &set_param,
                                      &get_info};
    return std::strcmp(id, VFIX_FIXTURE_INTERFACE) == 0 ? &api : nullptr;
  }
};

// A device class that can tell from its creation values alone that a scene
// cannot work with it declares
//   static bool check_scene(const vfix::sdk::Params& values, uint32_t buttons_used,
//                           std::string& why);
// [main-thread, no instance]: true accepts; false refuses with `why` (see
// <vfix/device_check.h> for what the host passes and what the reason says).
// The glue then hands out "vfix.device-check/1"; a class without it hands
// out nothing (every scene passes) and pays nothing.
template <class T>
concept HasCheckScene = requires(const Params& p, uint32_t buttons, std::string& why) {
  { T::check_scene(p, buttons, why) } -> std::convertible_to<bool>;
};

template <class T>
struct DeviceCheckGlue {
  static int32_t check_scene(const vfix_param_value* values, uint32_t count, uint32_t buttons,
                             char* error, std::size_t error_size) {
    if (count != T::kParams.size() || (values == nullptr && count > 0)) {
      char why[128];
      std::snprintf(why, sizeof why, "check_scene: %u parameter values for a schema of %u",
                    static_cast<unsigned>(count), static_cast<unsigned>(T::kParams.size()));
      detail::write_error(error, error_size, why);
      return 1;
    }
    try {
      const Params p(T::kParams.data(), count, values);
      std::string why;
      if (T::check_scene(p, buttons, why)) return 0;
      detail::write_error(error, error_size,
                          why.empty() ? "the device refuses this scene (it gave no reason)"
                                      : why.c_str());
    } catch (const std::exception& e) {
      detail::write_error(error, error_size, e.what());
    } catch (...) {
      detail::write_error(error, error_size, "unknown exception in check_scene");
    }
    return 1;
  }
  static const void* get_interface(const char* id) {
    static const vfix_device_check_api api{sizeof(vfix_device_check_api), 0, &check_scene};
    return std::strcmp(id, VFIX_DEVICE_CHECK_INTERFACE) == 0 ? &api : nullptr;
  }
};

template <class T>
struct DeviceGlue {
  static Device* dev(void* self) { return static_cast<Device*>(self); }
  // One lifecycle step: refused (FAILURE, state unchanged) unless in `from`;
  // `step` runs the device's virtual; an sdk::Fault from it faults the
  // device (ERROR), any other exception refuses (FAILURE).
  template <class Step>
  static int32_t transition(void* self, Lifecycle from, Lifecycle to, const char* name,
                            char* error, std::size_t size, Step step) {
    Device* d = dev(self);
    if (d->lifecycle() != from) {
      char why[96];
      std::snprintf(why, sizeof why, "%s: the device is not %s", name, state_name(from));
      detail::write_error(error, size, why);
      return VFIX_LIFECYCLE_FAILURE;
    }
    try {
      step(d);
    } catch (const Fault& e) {
      fault(d);
      detail::write_error(error, size, e.what());
      return VFIX_LIFECYCLE_ERROR;
    } catch (const std::exception& e) {
      detail::write_error(error, size, e.what());
      return VFIX_LIFECYCLE_FAILURE;
    } catch (...) {
      detail::write_error(error, size, "unknown exception");
      return VFIX_LIFECYCLE_FAILURE;
    }
    d->state_.store(to, std::memory_order_release);
    return VFIX_LIFECYCLE_SUCCESS;
  }
  static const char* state_name(Lifecycle s) {
    switch (s) {
      case Lifecycle::kUnconfigured: return "unconfigured";
      case Lifecycle::kInactive: return "inactive";
      case Lifecycle::kActive: return "active";
      case Lifecycle::kFault: return "faulted";
      case Lifecycle::kFinalized: return "finalized";
    }
    return "?";
  }
  // [haptic-thread] or [main-thread]: remember where the fault came from
  // (a state but fault and finalized).
  static void fault(Device* d) noexcept {
    const Lifecycle now = d->lifecycle();
    if (now == Lifecycle::kFault || now == Lifecycle::kFinalized) return;
    d->faulted_in_.store(now, std::memory_order_relaxed);
    d->state_.store(Lifecycle::kFault, std::memory_order_release);
  }
  static int32_t configure(void* self, char* error, std::size_t size) {
    return transition(self, Lifecycle::kUnconfigured, Lifecycle::kInactive, "configure", error,
                      size, [](Device* d) { d->configure(); });
  }
  static int32_t cleanup(void* self, char* error, std::size_t size) {
    return transition(self, Lifecycle::kInactive, Lifecycle::kUnconfigured, "cleanup", error,
                      size, [](Device* d) { d->cleanup(); });
  }
  static int32_t activate(void* self, char* error, std::size_t size) {
    return transition(self, Lifecycle::kInactive, Lifecycle::kActive, "activate", error, size,
                      [](Device* d) { d->activate(); });
  }
  static int32_t deactivate(void* self) {
    Device* d = dev(self);
    if (d->lifecycle() != Lifecycle::kActive) return VFIX_LIFECYCLE_FAILURE;
    // Refuse commands first, so a write racing with us cannot re-arm a force.
    d->state_.store(Lifecycle::kInactive, std::memory_order_release);
    try {
      d->deactivate();
    } catch (const Fault&) {
      d->faulted_in_.store(Lifecycle::kInactive, std::memory_order_relaxed);
      d->state_.store(Lifecycle::kFault, std::memory_order_release);
      return VFIX_LIFECYCLE_ERROR;
    } catch (...) {
      return VFIX_LIFECYCLE_FAILURE;
    }
    return VFIX_LIFECYCLE_SUCCESS;
  }
  static int32_t on_error(void* self, char* error, std::size_t size) {
    Device* d = dev(self);
    const Lifecycle now = d->lifecycle();
    if (now == Lifecycle::kFinalized) {
      detail::write_error(error, size, "on_error: the device is finalized");
      return VFIX_LIFECYCLE_FAILURE;
    }
    // The host may find a device lost that never said so: its state is
    // then still the one it faulted in.
    const Lifecycle from =
        now == Lifecycle::kFault ? d->faulted_in_.load(std::memory_order_relaxed) : now;
    // Commands are refused from here on, whatever on_error does.
    d->state_.store(Lifecycle::kFault, std::memory_order_release);
    try {
      d->on_error(from);
    } catch (const std::exception& e) {
      d->state_.store(Lifecycle::kFinalized, std::memory_order_release);
      detail::write_error(error, size, e.what());
      return VFIX_LIFECYCLE_FAILURE;
    } catch (...) {
      d->state_.store(Lifecycle::kFinalized, std::memory_order_release);
      detail::write_error(error, size, "unknown exception in on_error");
      return VFIX_LIFECYCLE_FAILURE;
    }
    d->state_.store(Lifecycle::kUnconfigured, std::memory_order_release);
    return VFIX_LIFECYCLE_SUCCESS;
  }
  static int32_t read(void* self, double t, vfix_device_state* s) {
    Device* d = dev(self);
    const Lifecycle now = d->lifecycle();
    if (now == Lifecycle::kFault) return VFIX_RW_FAULT;
    if (now != Lifecycle::kInactive && now != Lifecycle::kActive) return VFIX_RW_ERROR;
    int32_t r = VFIX_RW_ERROR;
    try {
      r = d->read(t, *s);
    } catch (...) {
      return VFIX_RW_ERROR;
    }
    if (r == VFIX_RW_FAULT || s->operating_state == VFIX_OPSTATE_FAULT) {
      fault(d);
      return VFIX_RW_FAULT;
    }
    return r;
  }
  static int32_t write(void* self, double t, const vfix_device_command* c) {
    Device* d = dev(self);
    const Lifecycle now = d->lifecycle();
    if (now == Lifecycle::kFault) return VFIX_RW_FAULT;
    if (now != Lifecycle::kActive) return VFIX_RW_ERROR;
    int32_t r = VFIX_RW_ERROR;
    try {
      r = d->write(t, *c);
    } catch (...) {
      return VFIX_RW_ERROR;
    }
    if (r == VFIX_RW_FAULT) fault(d);
    return r;
  }
  static void get_info(void* self, vfix_device_info* out) {
    // As FixtureGlue::get_info: no more than the host has room for; a host
    // that leaves struct_size 0 gets the whole (ABI 1.0) struct.
    const std::size_t asked = out->struct_size == 0 ? sizeof(vfix_device_info) : out->struct_size;
    const std::size_t room = asked < sizeof(vfix_device_info) ? asked : sizeof(vfix_device_info);
    vfix_device_info i{};
    try {
      i = dev(self)->info();
    } catch (...) {
      i = vfix_device_info{};
    }
    i.struct_size = static_cast<uint32_t>(room);
    std::memcpy(out, &i, room);
  }
  static int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error,
                           std::size_t error_size) {
    try {
      return dev(self)->params().set(index, *v, error, error_size) ? 0 : 1;
    } catch (...) {
      detail::write_error(error, error_size, "exception in set_param");
      return 1;
    }
  }
  static int32_t get_link_stats(void* self, vfix_device_link_stats* out) {
    if (out == nullptr || out->struct_size < sizeof(uint64_t) * 2) return 1;
    try {
      vfix_device_link_stats full{};
      full.struct_size = sizeof(full);
      // A link that cannot tell says so rather than a zero (ABI 2.1).
      full.kernel_dropped = VFIX_LINK_NOT_COUNTED;
      if (!dev(self)->link_stats(full)) return 1;
      const std::size_t n = out->struct_size < sizeof(full) ? out->struct_size : sizeof(full);
      const uint32_t size = out->struct_size;
      std::memcpy(out, &full, n);
      out->struct_size = size;
      return 0;
    } catch (...) {
      return 1;
    }
  }
  static const void* get_interface(const char* id) {
    static const vfix_device_api api{sizeof(vfix_device_api),
                                     0,
                                     &configure,
                                     &activate,
                                     &deactivate,
                                     &read,
                                     &write,
                                     &get_info,
                                     &set_param,
                                     &get_link_stats,
                                     &cleanup,
                                     &on_error};
    // A check_scene of another shape would silently give no table.
    static_assert(HasCheckScene<T> || !requires { &T::check_scene; },
                  "check_scene must be: static bool check_scene(const vfix::sdk::Params&, "
                  "uint32_t buttons_used, std::string& why)");
    if constexpr (HasCheckScene<T>) {
      if (const void* check = DeviceCheckGlue<T>::get_interface(id)) return check;
    }
    return std::strcmp(id, VFIX_DEVICE_INTERFACE) == 0 ? &api : nullptr;
  }
};

template <class T>
struct BehaviorGlue {
  static BehaviorInput input(const vfix_behavior_input* in) noexcept {
    return BehaviorInput{in->t, in->dt, in->t_entered, in->flags, in->master, in->slave};
  }
  static void enter(void* self, const vfix_behavior_input* in) {
    try {
      static_cast<Behavior*>(self)->enter(input(in));
    } catch (...) {
      // a fault: the conformance suite reports the throw itself
    }
  }
  static void evaluate(void* self, const vfix_behavior_input* in, vfix_behavior_output* out) {
    const uint32_t preloaded = out->master_count;
    try {
      BehaviorOutput o(*out);
      static_cast<Behavior*>(self)->evaluate(input(in), o);
    } catch (...) {
      out->master_count = preloaded < out->master_count ? preloaded : out->master_count;
      out->master_f_W[0] = out->master_f_W[1] = out->master_f_W[2] = 0.0;
      if (out->slave != nullptr) out->slave->mode = VFIX_CMD_NONE;
    }
  }
  static int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error,
                           std::size_t error_size) {
    try {
      return static_cast<Behavior*>(self)->params().set(index, *v, error, error_size) ? 0 : 1;
    } catch (...) {
      detail::write_error(error, error_size, "exception in set_param");
      return 1;
    }
  }
  static void get_info(void* self, vfix_behavior_info* out) {
    const std::size_t asked = out->struct_size == 0 ? sizeof(vfix_behavior_info) : out->struct_size;
    const std::size_t room = asked < sizeof(vfix_behavior_info) ? asked : sizeof(vfix_behavior_info);
    vfix_behavior_info i{};
    try {
      i = static_cast<Behavior*>(self)->info();
    } catch (...) {
      i = vfix_behavior_info{};
    }
    i.struct_size = static_cast<uint32_t>(room);
    std::memcpy(out, &i, room);
  }
  static const void* get_interface(const char* id) {
    static const vfix_behavior_api api{sizeof(vfix_behavior_api), 0, &enter, &evaluate,
                                       &set_param, &get_info};
    return std::strcmp(id, VFIX_BEHAVIOR_INTERFACE) == 0 ? &api : nullptr;
  }
};

namespace detail {

// What the factory knows of one class: its kind's base and glue.
template <class T, class = void>
struct KindOf;
template <class T>
struct KindOf<T, std::enable_if_t<std::is_base_of_v<Fixture, T>>> {
  using Base = Fixture;
  static constexpr uint32_t kKind = VFIX_KIND_FIXTURE;
  static const void* get_interface(const char* id) { return FixtureGlue<T>::get_interface(id); }
};
template <class T>
struct KindOf<T, std::enable_if_t<std::is_base_of_v<Device, T>>> {
  using Base = Device;
  static constexpr uint32_t kKind = VFIX_KIND_DEVICE;
  static const void* get_interface(const char* id) { return DeviceGlue<T>::get_interface(id); }
};
template <class T>
struct KindOf<T, std::enable_if_t<std::is_base_of_v<Behavior, T>>> {
  using Base = Behavior;
  static constexpr uint32_t kKind = VFIX_KIND_BEHAVIOR;
  static const void* get_interface(const char* id) { return BehaviorGlue<T>::get_interface(id); }
};

// The table a class's plugin hands out: its kind's glue, unless
// VFIX_PLUGIN_INTERFACE(Class, fn) gave it one of its own (a hand-made
// table over some of the glue's functions: the conformance suite's faulty
// plugins do this).
template <class T>
struct InterfaceOf {
  static const void* get(const char* id) { return KindOf<T>::get_interface(id); }
};

template <class T>
const vfix_plugin_descriptor* descriptor_of() {
  static const vfix_plugin_descriptor d{static_cast<uint32_t>(sizeof(vfix_plugin_descriptor)),
                                        KindOf<T>::kKind,
                                        static_cast<uint32_t>(T::kParams.size()),
                                        0,
                                        T::kName,
                                        T::kVersion,
                                        T::kDescription,
                                        T::kParams.data()};
  return &d;
}

struct Slot {
  const vfix_plugin_descriptor* (*descriptor)();
  void* (*create)(const vfix_host*, const vfix_param_value*, char*, std::size_t);
  void (*destroy)(void*);
  const void* (*get_interface)(const char*);
};

template <class T>
constexpr Slot slot_of() {
  using K = KindOf<T>;
  return Slot{&descriptor_of<T>, &create<T, typename K::Base>, &destroy<typename K::Base>,
              &InterfaceOf<T>::get};
}

// The library's factory and entry over the classes Ts, in that order.
template <class... Ts>
struct Library {
  static_assert(sizeof...(Ts) > 0, "VFIX_PLUGINS needs at least one class");
  static constexpr uint32_t kCount = static_cast<uint32_t>(sizeof...(Ts));
  static constexpr Slot kSlots[] = {slot_of<Ts>()...};

  static uint32_t count(const vfix_plugin_factory*) { return kCount; }
  static const vfix_plugin_descriptor* descriptor(const vfix_plugin_factory*, uint32_t i) {
    return i < kCount ? kSlots[i].descriptor() : nullptr;
  }
  static void* create(const vfix_plugin_factory*, uint32_t i, const vfix_host* host,
                      const vfix_param_value* values, char* error, std::size_t error_size) {
    if (i >= kCount) {
      write_error(error, error_size, "no plugin of that index in this library");
      return nullptr;
    }
    return kSlots[i].create(host, values, error, error_size);
  }
  static void destroy(const vfix_plugin_factory*, uint32_t i, void* instance) {
    if (i < kCount) kSlots[i].destroy(instance);
  }
  static const void* get_interface(const vfix_plugin_factory*, uint32_t i, const char* id) {
    return i < kCount && id != nullptr ? kSlots[i].get_interface(id) : nullptr;
  }
  static const vfix_plugin_factory* factory() {
    static const vfix_plugin_factory f{static_cast<uint32_t>(sizeof(vfix_plugin_factory)), 0,
                                       &count,  &descriptor, &create, &destroy, &get_interface};
    return &f;
  }
  static bool init(const char*) { return true; }
  static void deinit() {}
  static const void* get_factory(const char* id) {
    return id != nullptr && std::strcmp(id, VFIX_PLUGIN_FACTORY_ID) == 0 ? factory() : nullptr;
  }
  static const vfix_entry* entry() {
    static const vfix_entry e{VFIX_VERSION_INIT, &init, &deinit, &get_factory};
    return &e;
  }
};

}  // namespace detail

}  // namespace vfix::sdk
