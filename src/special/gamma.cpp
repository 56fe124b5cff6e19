// Gamma at any precision (Arb), and an evalf that uses it for GiNaC's tgamma.
#include <acb_hypgeom.h>

#include <stdexcept>

#include "arb_bridge.hpp"
#include "punchline/special.hpp"

namespace punchline {

using namespace GiNaC;

numeric gamma_arb(const numeric& z) {
    const long prec = detail::arb_precision_bits();
    acb_t Z, R;
    acb_init(Z);
    acb_init(R);
    detail::to_acb(Z, z, prec);
    acb_gamma(R, Z, prec);
    const bool ok = acb_is_finite(R);
    const numeric out = ok ? detail::from_acb(R) : numeric(0);
    acb_clear(Z);
    acb_clear(R);
    if (!ok) throw pole_error("gamma: pole", 1);
    return out;
}

namespace {
struct GammaToArb : map_function {
    ex operator()(const ex& e) override {
        if (is_ex_the_function(e, tgamma)) {
            const ex arg = (*this)(e.op(0)).evalf();
            if (is_a<numeric>(arg)) return gamma_arb(ex_to<numeric>(arg));
            return tgamma(arg);
        }
        return e.map(*this);
    }
};
}  // namespace

ex evalf_special(const ex& e) {
    if (!e.has(tgamma(wild()))) return e.evalf();
    GammaToArb g;
    return g(e).evalf();
}

}  // namespace punchline
