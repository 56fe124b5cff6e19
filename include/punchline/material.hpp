// Elastic material pairs: the compliance A of theory.md §0 and Dundurs' beta (coupling).
#pragma once

#include <ginac/ginac.h>

#include <optional>
#include <string>

#include "punchline/mechanics.hpp"

namespace punchline {

struct Elastic {
    GiNaC::numeric E, nu;
};

// Throws UsageError (`who`: nu must be in [0, 1/2]) for a Poisson's ratio outside [0, 1/2].
void check_poisson(const GiNaC::numeric& nu, const std::string& who);

struct MaterialPair {
    Elastic body;                  // the half plane z < 0
    std::optional<Elastic> punch;  // none: rigid punch
    Plane plane = Plane::strain;

    // A = (kappa1 + 1)/(4 G1) + (kappa2 + 1)/(4 G2); kappa = 3 - 4 nu (strain), (3 - nu)/(1 + nu) (stress)
    GiNaC::numeric compliance() const;
    // beta = [G1 (kappa2 - 1) - G2 (kappa1 - 1)] / [G1 (kappa2 + 1) + G2 (kappa1 + 1)]; 0 means the
    // normal and tangential problems are uncoupled (equal materials, or rigid on nu = 1/2)
    GiNaC::numeric dundurs_beta() const;
    // Throws UsageError naming the parameter for E <= 0 or nu outside [0, 1/2].
    void validate() const;
};

}  // namespace punchline
