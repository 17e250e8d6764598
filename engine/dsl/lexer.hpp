// Text to tokens, all at once (scripts are small). Errors are reported and
// leave a kError token, so the parser neither stops nor reports them again.
#pragma once

#include <vector>

#include "dsl/reporter.hpp"
#include "dsl/token.hpp"

namespace vfix::dsl {

// The tokens of source `file`, ending with one kEnd. `reporter` may be null
// (needed_plugin_dirs only wants the statements).
std::vector<Token> lex(const SourceSet& sources, uint32_t file, Reporter* reporter);

}  // namespace vfix::dsl
