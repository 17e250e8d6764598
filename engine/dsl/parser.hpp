// Tokens of one file to statements (include statements left in place for
// the loader to splice). Recursive descent in the manner of Lua's lparser:
// one token of lookahead (two to tell `name:` from a value), errors
// reported where they are found, then a skip to the next statement keyword
// so that one pass reports every statement's first error.
#pragma once

#include <vector>

#include "dsl/ast.hpp"
#include "dsl/reporter.hpp"
#include "dsl/token.hpp"

namespace vfix::dsl {

// `reporter` may be null. `tokens` must end with kEnd (as lex() makes them).
std::vector<Stmt> parse(const SourceSet& sources, const std::vector<Token>& tokens,
                        Reporter* reporter);

}  // namespace vfix::dsl
