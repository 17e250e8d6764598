// The naming rules every name the engine checks follows: plugin names and
// parameter names (plugin/schema), model names (model/model_library, the
// DSL), plugin versions. In core because rooms on different sides of the
// plugin room check names: a model below it, the loader above it.
#pragma once

#include <string_view>

namespace vfix {

// [thread-safe] Lowercase ASCII letters and digits in words joined by single
// underscores, starting with a letter: "surface_following", "k2"; not
// "Wall", "a__b", "_x".
bool is_snake_case(std::string_view s);

// [thread-safe] Semantic Versioning 2.0: MAJOR.MINOR.PATCH without leading
// zeros, with an optional -prerelease and +build ("1.0.0", "0.3.1-rc.1+abc").
bool is_semver(std::string_view s);

}  // namespace vfix
