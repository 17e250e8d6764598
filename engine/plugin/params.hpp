// The values of one plugin's parameters, checked against its schema, in the
// form create() takes. Main thread: setting a value allocates messages.
#pragma once

#include <vfix/abi.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vfix::plugin {

// Parameters whose value is text: STRING, and the names of MODEL and CURVE.
constexpr bool is_text(uint32_t type) noexcept {
  return type == VFIX_PARAM_STRING || type == VFIX_PARAM_MODEL || type == VFIX_PARAM_CURVE;
}

// How assign() takes a number written without a unit for a parameter that
// has one.
enum class BareNumber : uint8_t {
  kSi,      // in the schema's unit: the C++ callers', whose values are SI by contract
  kRefuse,  // refused as a script refuses it ("800 needs a unit: a stiffness, e.g.
            // 800 N/m"): what a person types (`vfix run --set`, `vfix conform --set`)
};

class ParamSet {
 public:
  // The schema's defaults. `desc` must have passed validate_descriptor() and
  // outlive the set (a descriptor lives as long as its library).
  explicit ParamSet(const vfix_plugin_descriptor& desc);

  // Copies and moves keep data()'s string pointers on their own storage.
  ParamSet(const ParamSet& other);
  ParamSet(ParamSet&& other) noexcept;
  ParamSet& operator=(const ParamSet& other);
  ParamSet& operator=(ParamSet&& other) noexcept;
  ~ParamSet() = default;

  const vfix_plugin_descriptor& descriptor() const { return *desc_; }
  uint32_t size() const { return desc_->param_count; }
  std::optional<uint32_t> index_of(std::string_view name) const;
  const vfix_param_desc& schema(uint32_t i) const { return desc_->params[i]; }
  const vfix_param_value& value(uint32_t i) const { return values_[i]; }

  // `param_count` values in schema order; strings point into this set.
  const vfix_param_value* data() const { return values_.data(); }

  // Each returns false with a message naming the plugin, the parameter, the
  // expected type, unit and range and the value got
  // ("wall.stiffness: 9000 N/m is outside [0, 5000] N/m"); an unknown name
  // gets a did-you-mean. Values are in the schema's (SI) unit.
  bool set(std::string_view name, double value, std::string* error);  // real, int, bool
  bool set_int(std::string_view name, int64_t value, std::string* error);
  bool set_bool(std::string_view name, bool value, std::string* error);
  bool set_vec3(std::string_view name, const std::array<double, 3>& value, std::string* error);
  bool set_string(std::string_view name, std::string_view value, std::string* error);

  // "name=value[unit]", as a CLI `--set` or a script gives it, with an
  // optional "<plugin>." prefix: "stiffness=800 N/m", "wall.stiffness=0.8 N/mm",
  // "offset=(0, 0, 5) mm" (also "[0, 0, 5] mm", "0, 0, 5 mm": three numbers,
  // then one unit), "enabled=true", "label=\"left\"". A unit is converted to
  // the schema's; a dimension mismatch is refused in the DSL's words
  // (units::wrong_dimension_message: "wall.stiffness: expected a stiffness
  // (N/m), got a length (mm)"), and so is nan or inf. A bare number for a
  // parameter with a unit is taken in that unit (kSi) or refused (kRefuse).
  bool parse_assignment(std::string_view assignment, std::string* error,
                        BareNumber bare = BareNumber::kSi);

  // The value part alone, for a parameter known by name.
  bool assign(std::string_view name, std::string_view value_text, std::string* error,
              BareNumber bare = BareNumber::kSi);

  // Splits "[plugin.]name=value" into name and value (both trimmed); the
  // plugin prefix, if any, must be this set's plugin.
  struct Assignment {
    std::string_view name;
    std::string_view value;
  };
  std::optional<Assignment> split_assignment(std::string_view assignment,
                                             std::string* error) const;

 private:
  std::optional<uint32_t> lookup(std::string_view name, std::string* error) const;
  std::string who(uint32_t i) const;
  bool check_number(uint32_t i, double value, std::string* error) const;
  bool assign_at(uint32_t i, std::string_view text, std::string* error, BareNumber bare);
  void relink();

  const vfix_plugin_descriptor* desc_;
  std::vector<vfix_param_value> values_;
  std::vector<std::string> strings_;  // per parameter; used by the text ones
};

}  // namespace vfix::plugin
