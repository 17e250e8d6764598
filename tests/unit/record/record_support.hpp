// What the record tests share: a deterministic sample generator (the
// python checker check_bag.py computes the same values from the sample's
// seq), a scratch directory, and the python that has rosbag.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "record/exploration_sample.hpp"

namespace vfix::record::test {

// Sample number i at time t. Contact and normal are set even out of
// contact, so that a test sees that the bag does not carry them then.
inline ExplorationSample sample_at(uint64_t i, double t) {
  const double k = static_cast<double>(i);
  ExplorationSample s;
  s.t = t;
  s.tool_position_W = {0.001 * k, -0.0005 * k, 0.1 + 1e-6 * k};
  const double a = 0.001 * k;
  s.tool_orientation_W = {0, 0, std::sin(a / 2), std::cos(a / 2)};
  s.in_contact = i % 10 < 6;
  s.contact_W = {0.001 * k, -0.0005 * k, 0.098};
  s.normal_W = {0, 0.6, 0.8};
  s.force_W = {0.1 * static_cast<double>(i % 7), -0.2, -1.5 - 0.001 * k};
  return s;
}

// What a reader returns for it: contact and normal zero out of contact.
inline ExplorationSample as_read(ExplorationSample s) {
  if (!s.in_contact) s.contact_W = s.normal_W = {0, 0, 0};
  return s;
}

// A fresh directory under TMPDIR, removed at scope end.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "vfix-record-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::vector<uint8_t> file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// Debian's python3-rosbag lives in /usr/lib/python3/dist-packages, which a
// python3 first on PATH (pyenv, a venv) may not see: the system one first.
inline std::string python_with_rosbag() {
  for (const char* py : {"/usr/bin/python3", "python3"}) {
    const std::string cmd = std::string(py) + " -c 'import rosbag' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return {};
}

// Runs a command; its stdout+stderr into *output; the exit status.
inline int run_command(const std::string& cmd, std::string* output) {
  output->clear();
  std::FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) output->append(buf, n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string check_bag_script() { return std::string(VFIX_RECORD_TEST_DIR) + "/check_bag.py"; }

}  // namespace vfix::record::test
