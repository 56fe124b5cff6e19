// Special functions the derivation stage adds to GiNaC.
//
// Each is a GiNaC function (DECLARE_FUNCTION / REGISTER_FUNCTION) that stays symbolic (.hold())
// until all arguments are numbers, then evaluates at GiNaC's current precision (Digits). They carry
// their own derivative, so GiNaC's diff() works through them, and their own LaTeX printer.
#pragma once

#include <ginac/ginac.h>

#include <functional>
#include <optional>
#include <vector>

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

// Integrals of a profile slope over the contact, for gap terms without a closed form (theory.md §2's
// direct forms with t = a u, so that the contact is 0 < u < 1; theory.md §11):
//     slope_abel(G)            = int_0^1 sqrt(u/(1 - u)) G(u) du
//     slope_edge(G)            = int_0^1 G(u) / sqrt(u (1 - u)) du
//     slope_cauchy(G, zeta, n) = int_0^1 sqrt(u/(1 - u)) G(u) / (u - zeta)^n du,   n = 1, 2, ...
// G is an expression in slope_variable() (the slope z'(a u) of the term). For real 0 < zeta < 1
// slope_cauchy is the principal value (n = 1) or Hadamard's finite part (n > 1), the real part of
// the values from either side; elsewhere it is analytic in zeta off the segment [0, 1]. They are
// evaluated by quadrature at the current Digits, and differentiate under the integral sign by any
// symbol (GiNaC's expl_derivative), so dP/da and d phi/dw are integrals of the same kind.
DECLARE_FUNCTION_1P(slope_abel)
DECLARE_FUNCTION_1P(slope_edge)
DECLARE_FUNCTION_3P(slope_cauchy)
const GiNaC::symbol& slope_variable();
DECLARE_FUNCTION_1P(unit_step)
// A sum kept as one operand where it meets other terms, so that generated code forms it first:
// GiNaC flattens (s - b) - s r into s - b - s r, whose double evaluation may lose the digits of
// s - b. The value and derivative are those of its argument.
DECLARE_FUNCTION_1P(grouped)

// The unit step H(x) (1 for x > 0, 0 for x < 0, 1/2 at 0) of a slope piece that starts inside
// the contact, when the quadrature routes take a profile's primitives as formulas (a rounding is
// H(xi - b) (xi - b)^2/(2R)). Its derivative is taken as 0: it multiplies a function that vanishes
// where it jumps (the decomposition refuses a slope that jumps), so no delta term is lost.
// Where e is not smooth in v: v = -c0/c1 for each unit_step or abs of an argument c1 v + c0 linear
// in v (symbolic in the other symbols), each once. The slope integrals split there.
std::vector<GiNaC::ex> breakpoints(const GiNaC::ex& e, const GiNaC::symbol& v);
inline std::vector<GiNaC::ex> slope_breakpoints(const GiNaC::ex& G) { return breakpoints(G, slope_variable()); }
// The quadrature tolerance as a kernel input: a profile evaluated by the quadrature routes has a
// parameter with this symbol (Profile::add_quadrature_tolerance), which the printed slope integrals
// take as their tolerance; other kernels print the default.
const GiNaC::symbol& quadrature_tolerance();

// pi at the current Digits, computed once per precision and thread.
const GiNaC::numeric& pi_value();

// Forces the registration of the functions above (static initialisation order across TUs).
void register_special_functions();

}  // namespace punchline

namespace punchline {

// Gamma function of a real or complex number at the current Digits, with Arb (GiNaC's own
// tgamma evalf covers only a limited precision).
GiNaC::numeric gamma_arb(const GiNaC::numeric& z);

// evalf() that evaluates tgamma(number) with gamma_arb first.
GiNaC::ex evalf_special(const GiNaC::ex& e);

// int_lo^hi f(t) dt by double-exponential (tanh-sinh) quadrature at GiNaC's Digits; it converges
// exponentially also for integrable end singularities (square edges), which the displacement
// integrals have. Throws if it does not converge.
// `tol`: relative tolerance (default: 10^-(Digits - 12)); `levels`: halvings of the step at most.
// With `strict` false the last estimate is returned instead of throwing. `scale`: a size below
// which the integral counts as small (the tolerance is then relative to it, for a remainder that
// may vanish); negative: the integral of |f| (for integrands whose parts cancel, such as an odd one).
// `magnitude`: if given, receives the estimate of the integral of |f|.
GiNaC::numeric tanh_sinh(const std::function<GiNaC::numeric(const GiNaC::numeric&)>& f, const GiNaC::numeric& lo,
                         const GiNaC::numeric& hi, const std::optional<GiNaC::numeric>& tol = std::nullopt,
                         int levels = 12, bool strict = true, const GiNaC::numeric& scale = 0,
                         GiNaC::numeric* magnitude = nullptr);

}  // namespace punchline
