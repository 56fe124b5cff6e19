// Stage 1 record: a parsed profile file. Knows nothing of mechanics.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "punchline/errors.hpp"

namespace punchline {

enum class Edge { square, smooth };

struct ParamDecl {
    std::string name;
    GiNaC::symbol symbol;
    GiNaC::numeric value;  // default, exact (decimal literals are read as rationals)
    SourceLocation where;
};

struct LetDecl {
    std::string name;
    GiNaC::ex value;  // in params, a, the unknown and earlier lets (already substituted)
    SourceLocation where;
};

// `solve NAME in (LO, HI)`: an unknown fixed by the limit conditions at each contact length.
struct UnknownDecl {
    std::string name;
    GiNaC::symbol symbol;
    GiNaC::ex lo, hi;
    SourceLocation where;
};

// The parameter name of the quadrature tolerance (Profile::add_quadrature_tolerance).
constexpr const char* quadrature_tolerance_name = "quadrature.tol";

struct Profile {
    std::string file;
    std::string text;      // the file's text (identifies the profile, e.g. for the kernel cache)
    GiNaC::symbol a{"a"};  // contact length, always symbolic
    // the local coordinate of the gap, xi = x - x0 (0 < xi < a on the contact); a gap formula in
    // the punch-frame coordinate x is stored with x = x0 + xi
    GiNaC::symbol xi{"xi"};
    std::vector<ParamDecl> params;
    std::vector<LetDecl> lets;
    std::optional<UnknownDecl> unknown;
    // the primitives of primitives.hpp and formula terms in xi, combined linearly; lets substituted
    GiNaC::ex gap;
    SourceLocation gap_where;
    GiNaC::ex frame_x0 = 0;  // left contact edge in the punch frame
    Edge left = Edge::square, right = Edge::smooth;

    const ParamDecl* find_param(const std::string& name) const;
    GiNaC::ex compliance() const;  // A, declared as a param or a let
    // Replaces A by a parameter with this value (a scene's material decides the compliance).
    void set_compliance(const GiNaC::numeric& A);
    // Adds the quadrature tolerance (special.hpp) as the last parameter, named `quadrature.tol` (no
    // identifier of the language), so that the quadrature backend's kernels take it as an input.
    void add_quadrature_tolerance();
};

// Parses profile text; `file` names it in error messages. Throws ProfileError.
Profile parse_profile(const std::string& text, const std::string& file);
Profile load_profile(const std::string& path);

// An exact number from a decimal, scientific or rational literal ("12.4", "-1e-3", "3/7").
// Returns nullopt if the text is not such a literal.
std::optional<GiNaC::numeric> parse_exact_number(const std::string& text);

}  // namespace punchline
