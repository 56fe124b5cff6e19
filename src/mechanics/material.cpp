#include "punchline/material.hpp"

#include "punchline/errors.hpp"

namespace punchline {

using namespace GiNaC;

namespace {
numeric kappa(const Elastic& m, Plane p) { return p == Plane::strain ? 3 - 4 * m.nu : (3 - m.nu) / (1 + m.nu); }
numeric shear(const Elastic& m) { return m.E / (2 * (1 + m.nu)); }

void check(const Elastic& m, const std::string& who) {
    if (!m.E.is_positive()) throw UsageError(who + ": E must be > 0");
    check_poisson(m.nu, who);
}
}  // namespace

void check_poisson(const numeric& nu, const std::string& who) {
    if (nu.is_negative() || nu > numeric(1, 2)) throw UsageError(who + ": nu must be in [0, 1/2]");
}

void MaterialPair::validate() const {
    check(body, "material (body)");
    if (punch) check(*punch, "material.punch");
}

numeric MaterialPair::compliance() const {
    numeric A = (kappa(body, plane) + 1) / (4 * shear(body));
    if (punch) A += (kappa(*punch, plane) + 1) / (4 * shear(*punch));
    return A;
}

numeric MaterialPair::dundurs_beta() const {
    const numeric k2 = kappa(body, plane), G2 = shear(body);
    if (!punch) return (k2 - 1) / (k2 + 1);  // rigid punch: G1 -> infinity
    const numeric k1 = kappa(*punch, plane), G1 = shear(*punch);
    return (G1 * (k2 - 1) - G2 * (k1 - 1)) / (G1 * (k2 + 1) + G2 * (k1 + 1));
}

}  // namespace punchline
