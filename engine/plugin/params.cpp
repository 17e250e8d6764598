#include "plugin/params.hpp"

#include "core/units.hpp"
#include "plugin/names.hpp"
#include "plugin/suggest.hpp"
#include "plugin/text.hpp"

#include <charconv>
#include <cmath>

namespace vfix::plugin {
namespace {

using units::format_number;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A number at the start of `s`, which is advanced past it. Accepts what
// strtod does in the C locale except hex, plus a leading '+'.
std::optional<double> take_number(std::string_view& s) {
  std::string_view t = s;
  if (t.starts_with('+')) {
    t.remove_prefix(1);
    if (t.starts_with('-')) return std::nullopt;  // "+-1"
  }
  double x = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  if (r.ec != std::errc()) return std::nullopt;
  s.remove_prefix(static_cast<std::size_t>(r.ptr - s.data()));
  return x;
}

bool is_number_type(uint32_t type) {
  return type == VFIX_PARAM_REAL || type == VFIX_PARAM_INT || type == VFIX_PARAM_BOOL;
}

std::string expectation(const vfix_param_desc& q) {
  const std::string_view unit = q.unit != nullptr ? q.unit : "";
  const std::string in_unit = unit.empty() ? std::string() : cat(" in ", unit);
  switch (q.type) {
    case VFIX_PARAM_REAL: return cat("a number", in_unit);
    case VFIX_PARAM_INT: return cat("an integer", in_unit);
    case VFIX_PARAM_BOOL: return "true or false";
    case VFIX_PARAM_STRING: return "a string";
    case VFIX_PARAM_MODEL: return "the name of a surface model";
    case VFIX_PARAM_CURVE: return "the name of a curve model";
    case VFIX_PARAM_VEC3: return cat("three numbers 'x, y, z'", in_unit);
    default: return "a value of a type this vfix does not support";
  }
}

std::string range_with_unit(const vfix_param_desc& q) { return with_unit(range_text(q), q); }

// "(1, 2, 3) mm", "[1,2,3]mm", "1, 2, 3 mm": three numbers, then the unit.
std::optional<std::array<double, 3>> take_vec3(std::string_view& s) {
  std::string_view t = s;
  char close = '\0';
  if (t.starts_with('(')) close = ')';
  if (t.starts_with('[')) close = ']';
  if (close != '\0') t.remove_prefix(1);
  std::array<double, 3> v{};
  for (int c = 0; c < 3; ++c) {
    t = trim(t);
    if (c > 0) {
      if (!t.starts_with(',')) return std::nullopt;
      t = trim(t.substr(1));
    }
    const std::optional<double> x = take_number(t);
    if (!x) return std::nullopt;
    v[static_cast<std::size_t>(c)] = *x;
  }
  if (close != '\0') {
    t = trim(t);
    if (!t.starts_with(close)) return std::nullopt;
    t.remove_prefix(1);
  }
  s = t;
  return v;
}

std::optional<bool> parse_bool(std::string_view t) {
  for (std::string_view yes : {"true", "on", "yes", "1"})
    if (t == yes) return true;
  for (std::string_view no : {"false", "off", "no", "0"})
    if (t == no) return false;
  return std::nullopt;
}

}  // namespace

ParamSet::ParamSet(const vfix_plugin_descriptor& desc)
    : desc_(&desc), values_(desc.param_count), strings_(desc.param_count) {
  for (uint32_t i = 0; i < desc.param_count; ++i) {
    const vfix_param_desc& q = desc.params[i];
    values_[i].number = q.default_value;
    for (int c = 0; c < 3; ++c) values_[i].vec[c] = q.default_vec[c];
    if (is_text(q.type) && q.default_string != nullptr) strings_[i] = q.default_string;
  }
  relink();
}

ParamSet::ParamSet(const ParamSet& other)
    : desc_(other.desc_), values_(other.values_), strings_(other.strings_) {
  relink();
}

ParamSet::ParamSet(ParamSet&& other) noexcept
    : desc_(other.desc_), values_(std::move(other.values_)), strings_(std::move(other.strings_)) {
  relink();
}

ParamSet& ParamSet::operator=(const ParamSet& other) {
  if (this != &other) {
    desc_ = other.desc_;
    values_ = other.values_;
    strings_ = other.strings_;
    relink();
  }
  return *this;
}

ParamSet& ParamSet::operator=(ParamSet&& other) noexcept {
  desc_ = other.desc_;
  values_ = std::move(other.values_);
  strings_ = std::move(other.strings_);
  relink();
  return *this;
}

void ParamSet::relink() {
  for (std::size_t i = 0; i < values_.size(); ++i)
    values_[i].string = is_text(desc_->params[i].type) ? strings_[i].c_str() : nullptr;
}

std::optional<uint32_t> ParamSet::index_of(std::string_view name) const {
  for (uint32_t i = 0; i < size(); ++i)
    if (name == schema(i).name) return i;
  return std::nullopt;
}

std::string ParamSet::who(uint32_t i) const { return cat(desc_->name, ".", schema(i).name); }

std::optional<uint32_t> ParamSet::lookup(std::string_view name, std::string* error) const {
  if (std::optional<uint32_t> i = index_of(name)) return i;
  std::vector<std::string_view> names;
  for (uint32_t i = 0; i < size(); ++i) names.emplace_back(schema(i).name);
  std::string hint = did_you_mean(suggest_names(name, names));
  if (hint.empty()) {
    hint = " (it has none)";
    if (!names.empty()) {
      hint = " (it has ";
      for (std::size_t i = 0; i < names.size(); ++i) hint += cat(i > 0 ? ", " : "", names[i]);
      hint += ")";
    }
  }
  set_error(error, cat(desc_->name, ": no parameter '", name, "'", hint));
  return std::nullopt;
}

bool ParamSet::check_number(uint32_t i, double value, std::string* error) const {
  const vfix_param_desc& q = schema(i);
  if (!std::isfinite(value))
    return set_error(error, cat(who(i), ": ", format_number(value), " is not a finite number"));
  if (q.type == VFIX_PARAM_BOOL) {
    if (value != 0.0 && value != 1.0)
      return set_error(error, cat(who(i), ": expected true or false, got ", format_number(value)));
    return true;
  }
  if (q.type == VFIX_PARAM_INT && std::floor(value) != value)
    return set_error(error, cat(who(i), ": ", format_number(value), " is not an integer"));
  if (value < q.min || value > q.max)
    return set_error(error, cat(who(i), ": ", with_unit(format_number(value), q),
                                " is outside ", range_with_unit(q)));
  return true;
}

bool ParamSet::set(std::string_view name, double value, std::string* error) {
  const std::optional<uint32_t> i = lookup(name, error);
  if (!i) return false;
  if (!is_number_type(schema(*i).type))
    return set_error(error, cat(who(*i), ": expected ", expectation(schema(*i)), ", got a number"));
  if (!check_number(*i, value, error)) return false;
  values_[*i].number = value;
  return true;
}

bool ParamSet::set_int(std::string_view name, int64_t value, std::string* error) {
  return set(name, static_cast<double>(value), error);
}

bool ParamSet::set_bool(std::string_view name, bool value, std::string* error) {
  const std::optional<uint32_t> i = lookup(name, error);
  if (!i) return false;
  if (schema(*i).type != VFIX_PARAM_BOOL)
    return set_error(error, cat(who(*i), ": expected ", expectation(schema(*i)), ", got ",
                                value ? "true" : "false"));
  values_[*i].number = value ? 1.0 : 0.0;
  return true;
}

bool ParamSet::set_vec3(std::string_view name, const std::array<double, 3>& value,
                        std::string* error) {
  const std::optional<uint32_t> i = lookup(name, error);
  if (!i) return false;
  const vfix_param_desc& q = schema(*i);
  if (q.type != VFIX_PARAM_VEC3)
    return set_error(error, cat(who(*i), ": expected ", expectation(q), ", got three numbers"));
  static constexpr const char* kAxis[] = {"x", "y", "z"};
  for (std::size_t c = 0; c < 3; ++c) {
    const double x = value[c];
    if (!std::isfinite(x))
      return set_error(error, cat(who(*i), ": component ", kAxis[c], " = ", format_number(x),
                                  " is not a finite number"));
    if (x < q.min || x > q.max)
      return set_error(error, cat(who(*i), ": component ", kAxis[c], " = ",
                                  with_unit(format_number(x), q), " is outside ",
                                  range_with_unit(q)));
  }
  for (std::size_t c = 0; c < 3; ++c) values_[*i].vec[c] = value[c];
  return true;
}

bool ParamSet::set_string(std::string_view name, std::string_view value, std::string* error) {
  const std::optional<uint32_t> i = lookup(name, error);
  if (!i) return false;
  if (!is_text(schema(*i).type))
    return set_error(error, cat(who(*i), ": expected ", expectation(schema(*i)), ", got '",
                                value, "'"));
  strings_[*i] = std::string(value);
  relink();
  return true;
}

std::optional<ParamSet::Assignment> ParamSet::split_assignment(std::string_view assignment,
                                                               std::string* error) const {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    set_error(error, cat("expected name=value, got '", assignment, "'"));
    return std::nullopt;
  }
  std::string_view name = trim(assignment.substr(0, eq));
  if (const std::size_t dot = name.find('.'); dot != std::string_view::npos) {
    const std::string_view plugin = name.substr(0, dot);
    if (plugin != desc_->name) {
      set_error(error, cat("'", name, "' names plugin '", plugin, "', not '", desc_->name, "'"));
      return std::nullopt;
    }
    name.remove_prefix(dot + 1);
  }
  if (name.empty()) {
    set_error(error, cat("expected a parameter name before '=' in '", assignment, "'"));
    return std::nullopt;
  }
  return Assignment{name, trim(assignment.substr(eq + 1))};
}

bool ParamSet::parse_assignment(std::string_view assignment, std::string* error,
                                BareNumber bare) {
  const std::optional<Assignment> a = split_assignment(assignment, error);
  return a && assign(a->name, a->value, error, bare);
}

bool ParamSet::assign(std::string_view name, std::string_view value_text, std::string* error,
                      BareNumber bare) {
  const std::optional<uint32_t> i = lookup(name, error);
  if (!i) return false;
  return assign_at(*i, trim(value_text), error, bare);
}

bool ParamSet::assign_at(uint32_t i, std::string_view text, std::string* error,
                         BareNumber bare) {
  const vfix_param_desc& q = schema(i);
  const std::string_view name = q.name;
  if (text.empty())
    return set_error(error, cat(who(i), ": no value (expected ", expectation(q), ")"));
  auto malformed = [&] {
    return set_error(error, cat(who(i), ": expected ", expectation(q), ", got '", text, "'"));
  };

  switch (q.type) {
    case VFIX_PARAM_BOOL: {
      const std::optional<bool> b = parse_bool(text);
      return b ? set_bool(name, *b, error) : malformed();
    }
    case VFIX_PARAM_STRING:
    case VFIX_PARAM_MODEL:
    case VFIX_PARAM_CURVE: {
      if (text.size() >= 2 && text.front() == '"' && text.back() == '"')
        text = text.substr(1, text.size() - 2);
      return set_string(name, text, error);
    }
    case VFIX_PARAM_REAL:
    case VFIX_PARAM_INT:
    case VFIX_PARAM_VEC3:
      break;
    default:
      return malformed();
  }

  std::string_view rest = text;
  std::array<double, 3> v{};
  if (q.type == VFIX_PARAM_VEC3) {
    const std::optional<std::array<double, 3>> xyz = take_vec3(rest);
    if (!xyz) return malformed();
    v = *xyz;
  } else {
    const std::optional<double> x = take_number(rest);
    if (!x) return malformed();
    v[0] = *x;
  }

  // What a script would have written before the unit, for the messages.
  const std::string number =
      q.type == VFIX_PARAM_VEC3
          ? cat("(", format_number(v[0]), ", ", format_number(v[1]), ", ", format_number(v[2]), ")")
          : std::string(trim(text.substr(0, text.size() - rest.size())));
  for (double x : v)
    if (!std::isfinite(x))
      return set_error(error, cat(who(i), ": ",
                                  units::non_finite_message(q.type == VFIX_PARAM_VEC3
                                                                ? format_number(x)
                                                                : number)));
  rest = trim(rest);
  // The schema's unit is coherent SI (validate_descriptor), so its scale is 1.
  const units::Unit declared = units::parse(q.unit, nullptr).value_or(units::Unit{});
  if (rest.empty() && bare == BareNumber::kRefuse && !declared.dim.dimensionless())
    return set_error(error,
                     cat(who(i), ": ", units::needs_unit_message(number, declared.dim, q.unit)));
  if (!rest.empty()) {
    units::ParseError e;
    const std::optional<units::Unit> given = units::parse(rest, e);
    if (!given) {
      if (e.unknown_symbol && e.symbol == rest)
        return set_error(error, cat(who(i), ": unit '", rest, "' is unknown"));
      return set_error(error, cat(who(i), ": bad unit '", rest, "': ", e.message));
    }
    if (given->dim != declared.dim) {
      if (declared.dim.dimensionless())
        return set_error(error, units::plain_number_message(who(i), given->dim, rest));
      return set_error(error, cat(who(i), ": ",
                                  units::wrong_dimension_message(declared.dim, q.unit,
                                                                 given->dim, rest)));
    }
    for (double& x : v) x *= given->scale / declared.scale;
  }
  if (q.type == VFIX_PARAM_VEC3) return set_vec3(name, v, error);
  return set(name, v[0], error);
}

}  // namespace vfix::plugin
