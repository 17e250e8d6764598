#include "cli/args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vfix::cli {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::optional<Args> Args::parse(int argc, char** argv, int first,
                                const std::vector<OptionSpec>& specs, std::string* error) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.rfind("--", 0) != 0 || s == "--") {
      a.positional_.push_back(s);
      continue;
    }
    std::string name = s.substr(2);
    std::optional<std::string> inline_value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    auto it = std::find_if(specs.begin(), specs.end(),
                           [&](const OptionSpec& o) { return o.name == name; });
    if (it == specs.end()) {
      std::string best;
      std::size_t best_d = 3;
      for (const auto& o : specs) {
        const std::size_t d = edit_distance(name, o.name);
        if (d < best_d) {
          best_d = d;
          best = o.name;
        }
      }
      *error = "unknown option '--" + name + "'";
      if (!best.empty()) *error += " (did you mean '--" + best + "'?)";
      return std::nullopt;
    }
    std::string v;
    if (it->takes_value) {
      if (inline_value) {
        v = *inline_value;
      } else if (i + 1 < argc) {
        v = argv[++i];
      } else {
        *error = "option '--" + name + "' expects a value";
        return std::nullopt;
      }
    } else if (inline_value) {
      *error = "option '--" + name + "' takes no value";
      return std::nullopt;
    }
    auto& slot = a.values_[name];
    if (!slot.empty() && !it->repeatable) {
      *error = "option '--" + name + "' given twice";
      return std::nullopt;
    }
    slot.push_back(v);
  }
  return a;
}

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::values(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::optional<double> Args::number(const std::string& name, double min, double max,
                                   std::string* error) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(x)) {
    *error = "option '--" + name + "': expected a number, got '" + *v + "'";
    return std::nullopt;
  }
  if (x < min || x > max) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "option '--%s': %s is outside [%g, %g]", name.c_str(),
                  v->c_str(), min, max);
    *error = buf;
    return std::nullopt;
  }
  return x;
}

std::string usage(const std::string& command, const std::string& synopsis,
                  const std::vector<OptionSpec>& specs) {
  std::string u = "usage: vfix " + command + " " + synopsis + "\n";
  for (const auto& o : specs) {
    std::string left = "  --" + o.name + (o.takes_value ? " VALUE" : "");
    if (left.size() < 24) left.resize(24, ' ');
    u += left + " " + o.help + "\n";
  }
  return u;
}

}  // namespace vfix::cli
