// Command-line options for the `vfix` subcommands: --name VALUE, --name=VALUE
// and flags, with an error that names the option and suggests a near one.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vfix::cli {

struct OptionSpec {
  std::string name;  // without the leading "--"
  bool takes_value;
  bool repeatable;
  std::string help;
};

class Args {
 public:
  // Parses argv[first..]; returns std::nullopt and sets `error` on a bad option.
  static std::optional<Args> parse(int argc, char** argv, int first,
                                   const std::vector<OptionSpec>& specs, std::string* error);

  bool flag(const std::string& name) const { return values_.count(name) != 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  // A number option with a range check; errors name the option.
  std::optional<double> number(const std::string& name, double min, double max,
                               std::string* error) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

std::string usage(const std::string& command, const std::string& synopsis,
                  const std::vector<OptionSpec>& specs);

}  // namespace vfix::cli
