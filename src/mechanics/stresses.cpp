#include "punchline/mechanics.hpp"

namespace punchline {

using namespace GiNaC;

StressState stresses_from_potential(const numeric& w, const numeric& phi, const numeric& dphi, const numeric& phibar,
                                    const numeric& nu, Plane plane) {
    const numeric c1 = (phi + conj(phi)).real();
    const numeric d1 = (conj(w) - w) * dphi - phibar - phi;
    StressState s;
    s.sigma_x = c1 - d1.real();
    s.sigma_z = c1 + d1.real();
    s.tau_xz = d1.imag();
    const numeric mean = plane == Plane::strain ? (1 - 2 * nu) * c1 : c1;
    s.von_mises = sqrt(mean * mean + 3 * (d1.real() * d1.real() + d1.imag() * d1.imag()));
    return s;
}

}  // namespace punchline
