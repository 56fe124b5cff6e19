// Special functions the derivation stage adds to GiNaC.
//
// Each is a GiNaC function (DECLARE_FUNCTION / REGISTER_FUNCTION) that stays symbolic (.hold())
// until all arguments are numbers, then evaluates at GiNaC's current precision (Digits). They carry
// their own derivative, so GiNaC's diff() works through them, and their own LaTeX printer.
#pragma once

#include <ginac/ginac.h>

namespace punchline {

// Gauss hypergeometric 2F1(a, b; c; z), principal branch (cut z in [1, inf)), complex z,
// arbitrary precision (evaluated with Arb's acb_hypgeom_2f1).
DECLARE_FUNCTION_4P(hyp2f1)

// Cauchy integral of one polynomial piece of a profile slope (theory.md §3):
//     cauchy(q, b, a, zeta) = int_b^a sqrt(t/(a - t)) q(t) / (t - zeta) dt,   q(t) = sum_k q[k] t^k
// with q a GiNaC lst of coefficients and 0 <= b < a. Analytic off the segment [b, a] (closed form
// M_k of section 3 near the contact, asymptotic series far from it, so no cancellation there).
DECLARE_FUNCTION_4P(cauchy)
// d/dzeta of cauchy(q, b, a, zeta).
DECLARE_FUNCTION_4P(dcauchy)
// Principal value on the segment: Re cauchy(q, b, a, x -+ i0) for real 0 < x < a.
DECLARE_FUNCTION_4P(cauchy_pv)

// Numeric helpers shared with tests and other back ends (exact at GiNaC's Digits).
// W_m(theta0) = int_theta0^{pi/2} sin^{2m} t dt with sin theta0 = sqrt(b/v), for m = 0..mmax.
std::vector<GiNaC::numeric> wallis_tail(int mmax, const GiNaC::numeric& b, const GiNaC::numeric& v);

// Forces the registration of the functions above (static initialisation order across TUs).
void register_special_functions();

}  // namespace punchline

namespace punchline {

// Gamma function of a real or complex number at the current Digits, with Arb (GiNaC's own
// tgamma evalf covers only a limited precision).
GiNaC::numeric gamma_arb(const GiNaC::numeric& z);

// evalf() that evaluates tgamma(number) with gamma_arb first.
GiNaC::ex evalf_special(const GiNaC::ex& e);

}  // namespace punchline
