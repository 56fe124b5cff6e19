// Cauchy integrals of polynomial profile pieces (theory.md §3) as GiNaC functions.
//
//   cauchy(q, b, a, zeta)    = int_b^a sqrt(t/(a-t)) q(t)/(t - zeta) dt
//   dcauchy(q, b, a, zeta)   = d/dzeta of the above
//   cauchy_pv(q, b, a, x)    = principal value on the contact segment
//
// The formulas (the polynomial part, M_0 with its one cut, the far series) are runtime/cauchy.hpp's,
// the compiled back end's too, here at GiNaC's Digits; this file checks the arguments and registers
// the functions.
#include <cln/cln.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "../codegen/runtime/cauchy.hpp"
#include "punchline/special.hpp"

namespace punchline {

using namespace GiNaC;

const numeric& pi_value() {
    static thread_local long digits = 0;
    static thread_local numeric pi;
    if (digits != Digits) {
        pi = ex_to<numeric>(Pi.evalf());
        digits = Digits;
    }
    return pi;
}

namespace {

// runtime/cauchy.hpp's policy for GiNaC numbers at the current Digits
struct ExactNumbers {
    using real = numeric;
    using complex = numeric;
    using list = std::vector<numeric>;
    using scratch = std::vector<numeric>;
    using series = std::vector<numeric>;
    static constexpr int max_terms = std::numeric_limits<int>::max();
    static numeric pi() { return pi_value(); }
    static numeric sqrt(const numeric& z) { return GiNaC::sqrt(z); }
    static bool beyond(const numeric& z, const numeric& r) { return abs(z) > r; }
    // the terms for 10^-(Digits + 4) of the sum: the series falls as (a/|z|)^j, |z| > 3a
    static int series_terms(const numeric& z, const numeric& a) {
        const double ratio = GiNaC::log(abs(z) / a).to_double();
        return static_cast<int>(std::ceil((Digits + 4) * std::log(10.0) / ratio)) + 4;
    }
    static bool negligible(const numeric& term, const numeric& sum) {
        static thread_local long digits = 0;
        static thread_local numeric tol;
        if (digits != Digits) tol = numeric(10).power(-static_cast<long>(Digits) - 4), digits = Digits;
        return abs(term) <= tol * abs(sum);
    }
    template <class P>
    static numeric at_kink(const P&, const numeric&, const numeric&, const numeric&) {
        throw pole_error("cauchy_pv: logarithmic singularity at x = b", 1);
    }
};

using Piece = punchline_runtime::PieceOf<ExactNumbers>;

// The functions are registered with do_not_evalf_params(): exact arguments arrive exact, so that
// a - zeta is formed before rounding (a quadrature node 1e-60 from the contact edge stays there).
// Non-numeric arguments (sqrt(2), Pi, ...) are rounded here.
std::optional<numeric> number(const ex& e) {
    if (is_a<numeric>(e)) return ex_to<numeric>(e);
    const ex v = e.evalf();
    if (is_a<numeric>(v)) return ex_to<numeric>(v);
    return std::nullopt;
}

bool numeric_args(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (!is_a<lst>(q) || !number(b) || !number(a) || !number(z)) return false;
    for (const ex& c : ex_to<lst>(q))
        if (!number(c)) return false;
    return true;
}

numeric rounded(const numeric& x) { return ex_to<numeric>(x.evalf()); }

// `far`: the point is where the far series takes it (|z| > 3a), which cancels nothing, so a, b and
// the point are rounded to the working precision: exact powers of exact numbers (the moments'
// a^j, the series' z^-j) would grow without bound
Piece make_piece(const ex& q, const ex& b, const ex& a, const ex& z, const char* who) {
    std::vector<numeric> coefficients;
    for (const ex& c : ex_to<lst>(q)) coefficients.push_back(*number(c));
    numeric nb = *number(b), na = *number(a);
    if (!na.is_real() || !nb.is_real() || !na.is_positive() || nb.is_negative() || nb >= na)
        throw std::domain_error(std::string(who) + ": needs real 0 <= b < a");
    if (ExactNumbers::beyond(*number(z), 3 * na)) nb = rounded(nb), na = rounded(na);
    return punchline_runtime::piece_of<ExactNumbers>(coefficients, static_cast<int>(coefficients.size()), nb, na);
}

numeric point(const Piece& p, const ex& z) {
    const numeric x = *number(z);
    return ExactNumbers::beyond(x, 3 * p.a) ? rounded(x) : x;
}

ex cauchy_evalf(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (!numeric_args(q, b, a, z)) return cauchy(q, b, a, z).hold();
    const Piece p = make_piece(q, b, a, z, "cauchy");
    return punchline_runtime::cauchy(p, point(p, z));
}

ex dcauchy_evalf(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (!numeric_args(q, b, a, z)) return dcauchy(q, b, a, z).hold();
    const Piece p = make_piece(q, b, a, z, "dcauchy");
    return punchline_runtime::dcauchy(p, point(p, z));
}

ex cauchy_pv_evalf(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (!numeric_args(q, b, a, z)) return cauchy_pv(q, b, a, z).hold();
    const Piece p = make_piece(q, b, a, z, "cauchy_pv");
    const numeric x = *number(z);
    if (!x.is_real() || !x.is_positive() || x >= p.a) throw std::domain_error("cauchy_pv: needs real 0 < x < a");
    const numeric S = p.b.is_zero() ? numeric(0) : sqrt(x / (p.a - x));
    return punchline_runtime::cauchy_pv(p, x, S);
}

ex cauchy_eval(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (is_a<lst>(q)) {
        bool zero = true;
        for (const ex& c : ex_to<lst>(q)) zero = zero && c.is_zero();
        if (zero) return 0;
    }
    return cauchy(q, b, a, z).hold();
}
ex dcauchy_eval(const ex& q, const ex& b, const ex& a, const ex& z) { return dcauchy(q, b, a, z).hold(); }
ex cauchy_pv_eval(const ex& q, const ex& b, const ex& a, const ex& z) { return cauchy_pv(q, b, a, z).hold(); }

ex cauchy_deriv(const ex& q, const ex& b, const ex& a, const ex& z, unsigned param) {
    if (param == 3) return dcauchy(q, b, a, z);
    return fderivative(cauchy_SERIAL::serial, param, exvector{q, b, a, z}).hold();
}

void print_piece_latex(const char* name, const ex& q, const ex& b, const ex& a, const ex& z, const print_context& c) {
    c.s << name << "\\left[";
    q.print(c);
    c.s << "; ";
    b.print(c);
    c.s << ", ";
    a.print(c);
    c.s << "\\right](";
    z.print(c);
    c.s << ")";
}
void cauchy_latex(const ex& q, const ex& b, const ex& a, const ex& z, const print_context& c) {
    print_piece_latex("\\mathcal{C}", q, b, a, z, c);
}
void dcauchy_latex(const ex& q, const ex& b, const ex& a, const ex& z, const print_context& c) {
    print_piece_latex("\\mathcal{C}'", q, b, a, z, c);
}
void cauchy_pv_latex(const ex& q, const ex& b, const ex& a, const ex& z, const print_context& c) {
    print_piece_latex("\\operatorname{PV}\\mathcal{C}", q, b, a, z, c);
}

}  // namespace

REGISTER_FUNCTION(cauchy, eval_func(cauchy_eval)
                              .evalf_func(cauchy_evalf)
                              .derivative_func(cauchy_deriv)
                              .do_not_evalf_params()
                              .print_func<print_latex>(cauchy_latex))
REGISTER_FUNCTION(
    dcauchy,
    eval_func(dcauchy_eval).evalf_func(dcauchy_evalf).do_not_evalf_params().print_func<print_latex>(dcauchy_latex))
REGISTER_FUNCTION(cauchy_pv, eval_func(cauchy_pv_eval)
                                 .evalf_func(cauchy_pv_evalf)
                                 .do_not_evalf_params()
                                 .print_func<print_latex>(cauchy_pv_latex))

void register_special_functions() {
    // Touching the serials forces the registration objects of this translation unit to exist.
    (void)cauchy_SERIAL::serial;
    (void)hyp2f1_SERIAL::serial;
    (void)slope_abel_SERIAL::serial;
}

}  // namespace punchline
