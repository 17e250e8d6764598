// "Did you mean ...?" for names typed by people (plugin and parameter names).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace vfix::plugin {

// Optimal string alignment distance: insertions, deletions, substitutions and
// transpositions of adjacent bytes each cost 1.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidates close to `name`, best first, at most `limit`: within an edit
// distance of max(1, |name| / 3), then those that `name` is a prefix of
// (at least 3 bytes typed). Ties are broken alphabetically.
std::vector<std::string> suggest_names(std::string_view name,
                                       const std::vector<std::string_view>& candidates,
                                       std::size_t limit = 3);

// " (did you mean 'a'?)", " (did you mean 'a' or 'b'?)" or "".
std::string did_you_mean(const std::vector<std::string>& suggestions);

}  // namespace vfix::plugin
