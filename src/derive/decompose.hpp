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

Decomposition decompose_gap(const Profile& p, const std::map<std::string, GiNaC::numeric>& values);

}  // namespace punchline::detail
