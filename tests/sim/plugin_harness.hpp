// Test-side host for the bundled plugins: dlopen a built .so, build its
// parameter values from the schema (defaults, then overrides by name), and
// drive instances through the C ABI exactly as the engine would.
// Not the engine's loader: these tests must not depend on it.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace vfix::simtest {

class Library {
 public:
  explicit Library(const std::string& path);  // aborts the test on failure
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  // The library's first plugin (the bundled ones carry one each).
  const vfix_plugin_descriptor& descriptor() const { return *desc_; }
  const vfix_plugin_factory& factory() const { return *factory_; }
  const void* get_interface(const char* id) const {
    return factory_->get_interface(factory_, 0, id);
  }

 private:
  void* handle_ = nullptr;
  const vfix_entry* entry_ = nullptr;
  const vfix_plugin_factory* factory_ = nullptr;
  const vfix_plugin_descriptor* desc_ = nullptr;
};

// Parameter values in schema order, the defaults until set.
class Values {
 public:
  explicit Values(const vfix_plugin_descriptor& d);
  Values& set(const std::string& name, double number);
  Values& set(const std::string& name, const Vec3& v);
  Values& set(const std::string& name, const std::string& text);
  uint32_t index(const std::string& name) const;  // fails the test when unknown
  const vfix_param_value* data() const { return values_.data(); }
  vfix_param_value value(const std::string& name) const { return values_[index(name)]; }

 private:
  const vfix_plugin_descriptor* desc_;
  std::vector<vfix_param_value> values_;
  std::vector<std::unique_ptr<std::string>> strings_;  // owners of .string
};

// An instance of a plugin; destroyed with the object.
class Instance {
 public:
  // host: what create() receives (a World's, to offer models); null: none.
  Instance(const Library& lib, const Values& values, const vfix_host* host = nullptr);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  void* get() const { return instance_; }
  const vfix_plugin_descriptor& descriptor() const { return *desc_; }
  // set_param through whichever interface the kind has; returns its status.
  int32_t set_param(const std::string& name, const vfix_param_value& v);
  int32_t set_param(const std::string& name, const Vec3& v);
  int32_t set_param(const std::string& name, double number);

 private:
  const Library* lib_;
  const vfix_plugin_descriptor* desc_;
  void* instance_ = nullptr;
};

class Device : public Instance {
 public:
  Device(const Library& lib, const Values& values, const vfix_host* host = nullptr);
  // configure + activate, failing the test on a refusal.
  void start();
  const vfix_device_api& api() const { return *api_; }
  int32_t read(double t, vfix_device_state& s) const { return api_->read(get(), t, &s); }
  int32_t write(double t, const vfix_device_command& c) const { return api_->write(get(), t, &c); }
  vfix_device_info info() const;

 private:
  const vfix_device_api* api_;
};

class Fixture : public Instance {
 public:
  Fixture(const Library& lib, const Values& values);
  const vfix_fixture_api& api() const { return *api_; }
  uint32_t evaluate(const vfix_device_state& master, double t, vfix_vf_element* out,
                    uint32_t capacity) const;

 private:
  const vfix_fixture_api* api_;
};

vfix_device_state blank_state();
vfix_device_command blank_command();
vfix_device_command servo_cf(const Vec3& f_T_W);
vfix_device_command servo_cp(const Vec3& p_des_WT, const Vec3& v_des_WT_W = Vec3::Zero());
// The admittance command: f_des is the force the probe applies along n_d;
// admittance_gain 0 takes the slave's default.
vfix_device_command admittance(const Vec3& p_des_WT, const Vec3& n_d_W, double f_des,
                               double admittance_gain = 0.0);

// Plugin paths, known at build time.
std::string wall_path();
std::string sim_master_path();
std::string sim_slave_path();

}  // namespace vfix::simtest

#include <gtest/gtest.h>

#include <cstdio>

namespace vfix::simtest {
// A measured value into the test's XML report (--gtest_output=xml), so the
// numbers behind a pass can be read without a debugger.
inline void record(const char* key, double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", value);
  ::testing::Test::RecordProperty(key, text);
}
}  // namespace vfix::simtest
