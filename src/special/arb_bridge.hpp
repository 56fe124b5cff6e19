// Exact conversions between GiNaC/CLN numbers and Arb balls. Internal to src/special.
#pragma once

#include <acb.h>
#include <ginac/ginac.h>

namespace punchline::detail {

// Working precision in bits for GiNaC's current Digits, with guard bits.
long arb_precision_bits();

// z (real or complex GiNaC numeric) -> acb midpoint, exactly (floats) or rounded to prec (rationals).
void to_acb(acb_t out, const GiNaC::numeric& z, long prec);

// Midpoint of an acb ball -> GiNaC numeric (a CLN float with the current Digits).
GiNaC::numeric from_acb(const acb_t z);

}  // namespace punchline::detail
