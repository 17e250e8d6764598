#include "plugin/suggest.hpp"

#include "plugin/text.hpp"

#include <algorithm>
#include <tuple>

namespace vfix::plugin {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic-programming table are enough for transpositions.
  std::vector<std::size_t> prev2(b.size() + 1), prev(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        row[j] = std::min(row[j], prev2[j - 2] + 1);
    }
    std::swap(prev2, prev);
    std::swap(prev, row);
  }
  return prev[b.size()];
}

std::vector<std::string> suggest_names(std::string_view name,
                                       const std::vector<std::string_view>& candidates,
                                       std::size_t limit) {
  const std::size_t threshold = std::max<std::size_t>(1, name.size() / 3);
  // (rank, distance, name): rank 0 = close in spelling, 1 = completes a prefix.
  std::vector<std::tuple<int, std::size_t, std::string_view>> found;
  for (std::string_view c : candidates) {
    if (c == name) continue;
    const std::size_t d = edit_distance(name, c);
    if (d <= threshold) {
      found.emplace_back(0, d, c);
    } else if (name.size() >= 3 && c.starts_with(name)) {
      found.emplace_back(1, d, c);
    }
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  std::vector<std::string> out;
  for (const auto& f : found) {
    if (out.size() == limit) break;
    out.emplace_back(std::get<2>(f));
  }
  return out;
}

std::string did_you_mean(const std::vector<std::string>& suggestions) {
  if (suggestions.empty()) return {};
  std::string s = " (did you mean ";
  for (std::size_t i = 0; i < suggestions.size(); ++i) {
    if (i > 0) s += (i + 1 == suggestions.size()) ? " or " : ", ";
    s += cat("'", suggestions[i], "'");
  }
  s += "?)";
  return s;
}

}  // namespace vfix::plugin
