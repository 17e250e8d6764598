// Running the built `vfix` command from a test, as a user would.
#pragma once

#include <array>
#include <cstdio>
#include <regex>
#include <string>
#include <sys/wait.h>

namespace vfix::test {

struct Result {
  int code;
  std::string out;  // stdout and stderr together
};

// A shell command line as given; stdout only, unless the line redirects.
inline Result run_shell(const std::string& cmd) {
  Result r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline Result run(const std::string& args) { return run_shell(std::string(VFIX_BINARY) + " " + args + " 2>&1"); }

inline double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return -1;
  return std::stod(m[1]);
}

}  // namespace vfix::test
