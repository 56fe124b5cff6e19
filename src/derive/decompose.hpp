// Takes a parsed gap apart into components (one per primitive, with its coefficient).
#pragma once

#include <map>
#include <vector>

#include "punchline/derivation.hpp"

namespace punchline::detail {

struct Decomposition {
    std::vector<Component> components;
    std::vector<Constraint> constraints;
    std::map<std::string, GiNaC::numeric> fixed;  // structural parameters fixed for the closed form
};

// `routes` quadrature: every component but the flat punches is taken as a formula (integrated from
// its slope, theory.md §11): one general component per orientation.
Decomposition decompose_gap(const Profile& p, const std::map<std::string, GiNaC::numeric>& values,
                            Routes routes = Routes::closed_forms);

}  // namespace punchline::detail
