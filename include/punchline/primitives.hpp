// The profile primitives as (held, never evaluated) GiNaC functions.
//
// A parsed gap is a GiNaC expression that is linear in these; the derivation stage takes it apart.
// In the profile language they are written hertz(R), rounded(b, R), power(alpha, C),
// sympower(alpha, C), flat() or flat(P), mirror(G); all in the local coordinate xi = x - x0.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace punchline {

DECLARE_FUNCTION_1P(prim_hertz)     // xi^2 / (2 R), square edge at xi = 0
DECLARE_FUNCTION_2P(prim_rounded)   // H(xi - b) (xi - b)^2 / (2 R)
DECLARE_FUNCTION_2P(prim_power)     // C xi^alpha
DECLARE_FUNCTION_2P(prim_sympower)  // C |xi - a/2|^alpha
DECLARE_FUNCTION_1P(prim_flat)      // zero gap; a flat punch with two square edges carrying force P
DECLARE_FUNCTION_1P(prim_mirror)    // G(a - xi)

// The primitives, one row each: what the profile language reads (its name, its arity: from
// min_args to max_args), the call it builds (the GiNaC function above, held) and what it is. The
// reader's tables, the reserved names, is_primitive and the messages listing the primitives are
// derived from this list; the derivation stage (decompose.cpp) says how each one decomposes.
struct PrimitiveSpec {
    const char* name;
    int min_args, max_args;
    GiNaC::ex (*build)(const GiNaC::exvector& args);  // args: as written, min_args to max_args of them
    unsigned serial;                                  // the GiNaC function's
    const char* meaning;
};
const std::vector<PrimitiveSpec>& primitives();

// True for a call of one of the functions above.
bool is_primitive(const GiNaC::ex& e);
// "hertz, rounded, ...": the primitives' names in the table's order, for messages
std::string primitive_names();

}  // namespace punchline
