// The profile primitives as (held, never evaluated) GiNaC functions.
//
// A parsed gap is a GiNaC expression that is linear in these; the derivation stage takes it apart.
// In the profile language they are written hertz(R), rounded(b, R), power(alpha, C),
// sympower(alpha, C), flat() or flat(P), mirror(G); all in the local coordinate xi = x - x0.
#pragma once

#include <ginac/ginac.h>

namespace punchline {

DECLARE_FUNCTION_1P(prim_hertz)     // xi^2 / (2 R), square edge at xi = 0
DECLARE_FUNCTION_2P(prim_rounded)   // H(xi - b) (xi - b)^2 / (2 R)
DECLARE_FUNCTION_2P(prim_power)     // C xi^alpha
DECLARE_FUNCTION_2P(prim_sympower)  // C |xi - a/2|^alpha
DECLARE_FUNCTION_1P(prim_flat)      // zero gap; a flat punch with two square edges carrying force P
DECLARE_FUNCTION_1P(prim_mirror)    // G(a - xi)

// True for a call of one of the functions above.
bool is_primitive(const GiNaC::ex& e);

}  // namespace punchline
