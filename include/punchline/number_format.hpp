// Decimal output of exact and CLN numbers.
#pragma once

#include <ginac/ginac.h>

#include <string>

namespace punchline {

// Scientific notation with `digits` significant digits, correctly rounded: "-1.2345e-03".
// `v` must be real.
std::string format_number(const GiNaC::numeric& v, int digits);

}  // namespace punchline
