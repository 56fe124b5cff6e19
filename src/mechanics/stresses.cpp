#include "punchline/mechanics.hpp"

#include "../codegen/runtime/coulomb.hpp"
#include "../codegen/runtime/stresses.hpp"

namespace punchline {

using namespace GiNaC;

StressState stresses_from_potential(const numeric& w, const numeric& phi, const numeric& dphi, const numeric& phibar,
                                    const numeric& nu, Plane plane) {
    numeric out[4];
    const numeric i = ex_to<numeric>(I);
    punchline_runtime::stresses_from_potentials(w, phi, dphi, phibar, nu, plane == Plane::strain, i, out);
    return {out[0], out[1], out[2], out[3]};
}

}  // namespace punchline
