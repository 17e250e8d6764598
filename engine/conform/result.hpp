// What one conformance check says about one plugin.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vfix::conform {

enum class Status { kPass, kFail, kWarn, kSkip };

// "PASS", "FAIL", "WARN", "SKIP".
std::string_view status_name(Status s) noexcept;

struct CheckResult {
  Status status = Status::kPass;
  std::string detail;  // one line: the reason of a FAIL/WARN/SKIP, the figures of a PASS
  // Measured figures, for --json ("worst_ratio", "energy_j", "p99_us"...).
  std::vector<std::pair<std::string, double>> metrics;
  // Facts as text ("name", "kind", "version": what descriptor-valid learns).
  std::vector<std::pair<std::string, std::string>> notes;
  double seconds = 0;  // wall time of the check, child process included

  static CheckResult pass(std::string detail) { return {Status::kPass, std::move(detail), {}, {}, 0}; }
  static CheckResult fail(std::string detail) { return {Status::kFail, std::move(detail), {}, {}, 0}; }
  static CheckResult warn(std::string detail) { return {Status::kWarn, std::move(detail), {}, {}, 0}; }
  static CheckResult skip(std::string detail) { return {Status::kSkip, std::move(detail), {}, {}, 0}; }

  CheckResult& metric(std::string name, double value) {
    metrics.emplace_back(std::move(name), value);
    return *this;
  }
  CheckResult& note(std::string name, std::string value) {
    notes.emplace_back(std::move(name), std::move(value));
    return *this;
  }
  const std::string* find_note(std::string_view name) const;
};

// The flat text a child process writes into its pipe, and its inverse
// (false for a truncated or garbled record).
std::string serialize(const CheckResult& r);
bool deserialize(std::string_view text, CheckResult& out);

}  // namespace vfix::conform
