// Reads one profile expression: checks every token against the names in scope (so errors carry a
// column), rewrites decimal literals as exact rationals, and hands the text to GiNaC's parser.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

#include "punchline/errors.hpp"

namespace punchline::detail {

struct ExpressionScope {
    GiNaC::symtab names;  // params, a, lets, the unknown, pi
    bool allow_primitives = false;
};

// The names of the functions an expression may call: the mathematical ones and the primitives.
std::vector<std::string> function_names();

// `text` starts at column `where.column` of line `where.line`.
GiNaC::ex read_expression(const std::string& text, const SourceLocation& where, const ExpressionScope& scope);

}  // namespace punchline::detail
