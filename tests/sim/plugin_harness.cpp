#include "plugin_harness.hpp"

#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>

namespace vfix::simtest {

namespace {

[[noreturn]] void die(const std::string& what) {
  // Setup failures are not results: stop with the reason.
  ADD_FAILURE() << what;
  std::fprintf(stderr, "plugin_harness: %s\n", what.c_str());
  std::abort();
}

}  // namespace

Library::Library(const std::string& path) {
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) die("dlopen " + path + ": " + dlerror());
  void* sym = dlsym(handle_, VFIX_ENTRY_SYMBOL);
  if (sym == nullptr) die(path + ": no " VFIX_ENTRY_SYMBOL);
  const vfix_entry* entry = reinterpret_cast<vfix_get_entry_fn>(sym)();
  if (entry == nullptr || entry->abi.major != VFIX_ABI_VERSION_MAJOR) die(path + ": bad entry");
  if (!entry->init(path.c_str())) die(path + ": init refused");
  entry_ = entry;
  factory_ = static_cast<const vfix_plugin_factory*>(entry->get_factory(VFIX_PLUGIN_FACTORY_ID));
  if (factory_ == nullptr || factory_->get_plugin_count(factory_) < 1) die(path + ": no factory");
  desc_ = factory_->get_plugin_descriptor(factory_, 0);
  if (desc_ == nullptr) die(path + ": bad descriptor");
}

Library::~Library() {
  if (entry_ != nullptr) entry_->deinit();
  if (handle_ != nullptr) dlclose(handle_);
}

Values::Values(const vfix_plugin_descriptor& d) : desc_(&d), values_(d.param_count) {
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const vfix_param_desc& p = d.params[i];
    vfix_param_value& v = values_[i];
    v.number = p.default_value;
    std::memcpy(v.vec, p.default_vec, sizeof v.vec);
    const bool text = p.type == VFIX_PARAM_STRING || p.type == VFIX_PARAM_MODEL ||
                      p.type == VFIX_PARAM_CURVE;
    v.string = text ? p.default_string : nullptr;
  }
}

uint32_t Values::index(const std::string& name) const {
  for (uint32_t i = 0; i < desc_->param_count; ++i)
    if (name == desc_->params[i].name) return i;
  die(std::string(desc_->name) + " has no parameter '" + name + "'");
}

Values& Values::set(const std::string& name, double number) {
  values_[index(name)].number = number;
  return *this;
}

Values& Values::set(const std::string& name, const Vec3& v) {
  store(v, values_[index(name)].vec);
  return *this;
}

Values& Values::set(const std::string& name, const std::string& text) {
  strings_.push_back(std::make_unique<std::string>(text));
  values_[index(name)].string = strings_.back()->c_str();
  return *this;
}

Instance::Instance(const Library& lib, const Values& values, const vfix_host* host)
    : lib_(&lib), desc_(&lib.descriptor()) {
  char error[256] = {0};
  instance_ = lib.factory().create_plugin(&lib.factory(), 0, host, values.data(), error,
                                          sizeof error);
  if (instance_ == nullptr) die(std::string(desc_->name) + ": create failed: " + error);
}

Instance::~Instance() {
  if (instance_ != nullptr) lib_->factory().destroy_plugin(&lib_->factory(), 0, instance_);
}

int32_t Instance::set_param(const std::string& name, const vfix_param_value& v) {
  Values names(*desc_);
  const uint32_t i = names.index(name);
  char error[256] = {0};
  if (desc_->kind == VFIX_KIND_DEVICE) {
    auto* api = static_cast<const vfix_device_api*>(lib_->get_interface(VFIX_DEVICE_INTERFACE));
    return api->set_param(instance_, i, &v, error, sizeof error);
  }
  auto* api = static_cast<const vfix_fixture_api*>(lib_->get_interface(VFIX_FIXTURE_INTERFACE));
  return api->set_param(instance_, i, &v, error, sizeof error);
}

int32_t Instance::set_param(const std::string& name, const Vec3& v) {
  vfix_param_value pv{};
  store(v, pv.vec);
  return set_param(name, pv);
}

int32_t Instance::set_param(const std::string& name, double number) {
  vfix_param_value pv{};
  pv.number = number;
  return set_param(name, pv);
}

Device::Device(const Library& lib, const Values& values, const vfix_host* host)
    : Instance(lib, values, host),
      api_(static_cast<const vfix_device_api*>(
          lib.get_interface(VFIX_DEVICE_INTERFACE))) {
  if (api_ == nullptr) die(std::string(lib.descriptor().name) + ": no " VFIX_DEVICE_INTERFACE);
}

void Device::start() {
  char error[256] = {0};
  if (api_->configure(get(), error, sizeof error) != 0) die(std::string("configure: ") + error);
  if (api_->activate(get(), error, sizeof error) != 0) die(std::string("activate: ") + error);
}

vfix_device_info Device::info() const {
  vfix_device_info i{};
  api_->get_info(get(), &i);
  return i;
}

Fixture::Fixture(const Library& lib, const Values& values)
    : Instance(lib, values),
      api_(static_cast<const vfix_fixture_api*>(
          lib.get_interface(VFIX_FIXTURE_INTERFACE))) {
  if (api_ == nullptr) die(std::string(lib.descriptor().name) + ": no " VFIX_FIXTURE_INTERFACE);
}

uint32_t Fixture::evaluate(const vfix_device_state& m, double t, vfix_vf_element* out,
                           uint32_t capacity) const {
  vfix_fixture_input in{};
  in.struct_size = sizeof in;
  in.t = t;
  std::memcpy(in.p_WT, m.p_WT, sizeof in.p_WT);
  std::memcpy(in.R_WT, m.R_WT, sizeof in.R_WT);
  std::memcpy(in.v_WT_W, m.v_WT_W, sizeof in.v_WT_W);
  std::memcpy(in.w_WT_W, m.w_WT_W, sizeof in.w_WT_W);
  return api_->evaluate(get(), &in, out, capacity);
}

vfix_device_state blank_state() {
  vfix_device_state s{};
  s.struct_size = sizeof s;
  return s;
}

vfix_device_command blank_command() {
  vfix_device_command c{};
  c.struct_size = sizeof c;
  c.mode = VFIX_CMD_NONE;
  store_identity(c.R_des_WT);
  return c;
}

vfix_device_command servo_cf(const Vec3& f_T_W) {
  vfix_device_command c = blank_command();
  c.mode = VFIX_CMD_SERVO_CF;
  store(f_T_W, c.f_T_W);
  return c;
}

vfix_device_command servo_cp(const Vec3& p_des_WT, const Vec3& v_des_WT_W) {
  vfix_device_command c = blank_command();
  c.mode = VFIX_CMD_SERVO_CP;
  store(p_des_WT, c.p_des_WT);
  store(v_des_WT_W, c.v_des_WT_W);
  return c;
}

vfix_device_command admittance(const Vec3& p_des_WT, const Vec3& n_d_W, double f_des,
                               double admittance_gain) {
  vfix_device_command c = blank_command();
  c.mode = VFIX_CMD_ADMITTANCE;
  store(p_des_WT, c.p_des_WT);
  store(n_d_W, c.n_d_W);
  c.f_des = f_des;
  c.admittance_gain = admittance_gain;
  return c;
}

std::string wall_path() { return VFIX_WALL_SO; }
std::string sim_master_path() { return VFIX_SIM_MASTER_SO; }
std::string sim_slave_path() { return VFIX_SIM_SLAVE_SO; }

}  // namespace vfix::simtest
