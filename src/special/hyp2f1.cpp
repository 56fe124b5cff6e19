// The Gauss hypergeometric function as a GiNaC function, evaluated with Arb.
#include "punchline/special.hpp"

#include <acb_hypgeom.h>
#include <stdexcept>

#include "arb_bridge.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

// Registered with do_not_evalf_params(): exact arguments reach Arb exactly (1 - z near z = 1 keeps
// its digits); others are rounded here.
bool all_numeric(std::initializer_list<const ex*> xs) {
    for (const ex* x : xs)
        if (!is_a<numeric>(*x) && !is_a<numeric>(x->evalf())) return false;
    return true;
}

numeric as_number(const ex& e) { return is_a<numeric>(e) ? ex_to<numeric>(e) : ex_to<numeric>(e.evalf()); }

ex hyp2f1_eval(const ex& a, const ex& b, const ex& c, const ex& z) {
    if (z.is_zero() || a.is_zero() || b.is_zero()) return 1;
    return hyp2f1(a, b, c, z).hold();
}

ex hyp2f1_evalf(const ex& a, const ex& b, const ex& c, const ex& z) {
    if (!all_numeric({&a, &b, &c, &z})) return hyp2f1(a, b, c, z).hold();
    acb_t A, B, C, Z, R;
    acb_init(A);
    acb_init(B);
    acb_init(C);
    acb_init(Z);
    acb_init(R);
    const long want = detail::arb_precision_bits();
    // Arb returns a ball; raise the working precision until its midpoint is good to Digits
    // (near z = 1 or for large parameters the series loses bits).
    long prec = want;
    bool ok = false;
    for (int attempt = 0; attempt < 6 && !ok; ++attempt, prec *= 2) {
        detail::to_acb(A, as_number(a), prec);
        detail::to_acb(B, as_number(b), prec);
        detail::to_acb(C, as_number(c), prec);
        detail::to_acb(Z, as_number(z), prec);
        acb_hypgeom_2f1(R, A, B, C, Z, 0, prec);
        ok = acb_is_finite(R) && acb_rel_accuracy_bits(R) >= want - 60;
    }
    numeric result = ok ? detail::from_acb(R) : numeric(0);
    acb_clear(A);
    acb_clear(B);
    acb_clear(C);
    acb_clear(Z);
    acb_clear(R);
    if (!ok) throw std::runtime_error("hyp2f1: no finite value at this point (pole or z on the cut at 1)");
    return result;
}

ex hyp2f1_deriv(const ex& a, const ex& b, const ex& c, const ex& z, unsigned param) {
    if (param == 3) return a * b / c * hyp2f1(a + 1, b + 1, c + 1, z);
    // Parameter derivatives have no closed form; GiNaC keeps them as abstract derivatives.
    return fderivative(hyp2f1_SERIAL::serial, param, exvector{a, b, c, z}).hold();
}

void hyp2f1_print_latex(const ex& a, const ex& b, const ex& c, const ex& z, const print_context& pc) {
    pc.s << "{}_2F_1\\left(";
    a.print(pc);
    pc.s << ", ";
    b.print(pc);
    pc.s << "; ";
    c.print(pc);
    pc.s << "; ";
    z.print(pc);
    pc.s << "\\right)";
}

}  // namespace

REGISTER_FUNCTION(hyp2f1, eval_func(hyp2f1_eval)
                              .evalf_func(hyp2f1_evalf)
                              .derivative_func(hyp2f1_deriv)
                              .do_not_evalf_params()
                              .print_func<print_latex>(hyp2f1_print_latex))

}  // namespace punchline
