// Cauchy integrals of polynomial profile pieces (theory.md §3) as GiNaC functions.
//
//   cauchy(q, b, a, zeta)    = int_b^a sqrt(t/(a-t)) q(t)/(t - zeta) dt
//   dcauchy(q, b, a, zeta)   = d/dzeta of the above
//   cauchy_pv(q, b, a, x)    = principal value on the contact segment
//
// Near the contact the closed form M_k(zeta) = sum_{j<k} zeta^{k-1-j} N_j + zeta^k M_0(zeta) is
// used with the polynomial collected, q(zeta) M_0(zeta), so that no cancellation between pieces
// happens near zeta = b. Far from the contact (|zeta| > 3a) the closed form loses ~log10|zeta/a|^k
// digits; there the asymptotic series -sum_j (sum_k q_k N_{j+k}) / zeta^{j+1} is summed instead.
#include <cln/cln.h>

#include <optional>
#include <stdexcept>
#include <vector>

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

std::vector<numeric> wallis_tail(int mmax, const numeric& b, const numeric& v) {
    std::vector<numeric> W(static_cast<size_t>(mmax) + 1);
    const numeric s2 = b / v;
    const numeric sn = sqrt(s2), cs = sqrt(1 - s2);
    W[0] = acos(sn);
    numeric sp = sn;  // sin^{2m-1}(theta0)
    for (int m = 1; m <= mmax; ++m) {
        W[m] = numeric(2 * m - 1, 2 * m) * W[m - 1] + sp * cs / (2 * m);
        sp *= s2;
    }
    return W;
}

namespace {

numeric ipow(const numeric& z, int e) { return z.power(numeric(e)); }

struct Piece {
    std::vector<numeric> q;  // coefficients of q(t)
    numeric b, a;
};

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

Piece make_piece(const ex& q, const ex& b, const ex& a, const char* who) {
    Piece p;
    for (const ex& c : ex_to<lst>(q)) p.q.push_back(*number(c));
    p.b = *number(b);
    p.a = *number(a);
    if (!p.a.is_real() || !p.b.is_real() || !p.a.is_positive() || p.b.is_negative() || p.b >= p.a)
        throw std::domain_error(std::string(who) + ": needs real 0 <= b < a");
    return p;
}

// N_j = int_b^a t^j sqrt(t/(a-t)) dt = 2 a^{j+1} W_{j+1}, for j = 0..jmax.
std::vector<numeric> moments(const Piece& p, int jmax) {
    const std::vector<numeric> W = wallis_tail(jmax + 1, p.b, p.a);
    std::vector<numeric> N(static_cast<size_t>(jmax) + 1);
    numeric apow = p.a;
    for (int j = 0; j <= jmax; ++j, apow *= p.a) N[j] = 2 * apow * W[j + 1];
    return N;
}

numeric poly(const std::vector<numeric>& q, const numeric& z) {
    numeric r = 0;
    for (size_t k = q.size(); k-- > 0;) r = r * z + q[k];
    return r;
}

numeric dpoly(const std::vector<numeric>& q, const numeric& z) {
    numeric r = 0;
    for (size_t k = q.size(); k-- > 1;) r = r * z + q[k] * static_cast<int>(k);
    return r;
}

// E(zeta) = M_0(zeta) - 2 arccos sqrt(b/a). For b = 0 this is -pi sqrt(zeta)/sqrt(zeta - a)
// (two principal roots); for b > 0 it is 2 S artanh(S / r), S^2 = zeta/(a - zeta), r^2 = b/(a - b),
// which is even in S, so the choice of root does not matter and the only cut is [b, a].
numeric m0_excess(const Piece& p, const numeric& z) {
    if (p.b.is_zero()) {
        if (abs(z) < p.a) return -pi_value() * sqrt(z) / sqrt(z - p.a);
        const numeric u = p.a / z;  // same function, written without the ratio of roots
        return -pi_value() / sqrt(1 - u);
    }
    const numeric S = sqrt(z / (p.a - z)), r = sqrt(p.b / (p.a - p.b));
    return 2 * S * atanh(S / r);
}

numeric m0_base(const Piece& p) { return 2 * acos(sqrt(p.b / p.a)); }

// sum_k q_k sum_{j<k} zeta^{k-1-j} N_j  and its zeta-derivative
numeric polynomial_part(const Piece& p, const std::vector<numeric>& N, const numeric& z, bool derivative) {
    numeric r = 0;
    for (size_t k = 1; k < p.q.size(); ++k) {
        numeric inner = 0;
        for (size_t j = 0; j < k; ++j) {
            const int e = static_cast<int>(k - 1 - j);
            if (!derivative) inner += ipow(z, e) * N[j];
            else if (e > 0) inner += e * ipow(z, e - 1) * N[j];
        }
        r += p.q[k] * inner;
    }
    return r;
}

// -sum_j (sum_k q_k N_{j+k}) / zeta^{j+1}  (order 0) or its derivative (order 1)
numeric far_series(const Piece& p, const numeric& z, int order) {
    const int K = static_cast<int>(p.q.size());
    int jmax = 8 * Digits + 40;
    const std::vector<numeric> N = moments(p, jmax + K);
    const numeric tol = ipow(numeric(10), -static_cast<int>(Digits) - 4);
    numeric sum = 0, zp = ipow(z, order + 1);
    int small_terms = 0;
    for (int j = 0; j <= jmax; ++j, zp *= z) {
        numeric mu = 0;
        for (int k = 0; k < K; ++k) mu += p.q[k] * N[j + k];
        const numeric term = (order == 0 ? -mu : numeric(j + 1) * mu) / zp;
        sum += term;
        if (abs(term) <= tol * abs(sum)) {
            if (++small_terms >= 2) return sum;
        } else {
            small_terms = 0;
        }
    }
    return sum;
}

bool far(const Piece& p, const numeric& z) { return abs(z) > 3 * p.a; }

ex cauchy_evalf(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (!numeric_args(q, b, a, z)) return cauchy(q, b, a, z).hold();
    const Piece p = make_piece(q, b, a, "cauchy");
    const numeric x = *number(z);
    if (far(p, x)) return far_series(p, ex_to<numeric>(x.evalf()), 0);
    const std::vector<numeric> N = moments(p, static_cast<int>(p.q.size()));
    const numeric qz = poly(p.q, x);
    numeric r = polynomial_part(p, N, x, false);
    if (!qz.is_zero()) r += qz * (m0_base(p) + m0_excess(p, x));
    return r;
}

ex dcauchy_evalf(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (!numeric_args(q, b, a, z)) return dcauchy(q, b, a, z).hold();
    const Piece p = make_piece(q, b, a, "dcauchy");
    const numeric x = *number(z);
    if (far(p, x)) return far_series(p, ex_to<numeric>(x.evalf()), 1);
    const std::vector<numeric> N = moments(p, static_cast<int>(p.q.size()));
    const numeric E = m0_excess(p, x);
    // M_0' = a E / (2 zeta (a - zeta)) + sqrt(b (a - b)) / ((a - zeta)(b - zeta))
    numeric r = polynomial_part(p, N, x, true) + dpoly(p.q, x) * (m0_base(p) + E);
    const numeric qz = poly(p.q, x);
    if (!qz.is_zero()) {
        numeric dm0 = p.a * E / (2 * x * (p.a - x));
        if (!p.b.is_zero()) dm0 += sqrt(p.b * (p.a - p.b)) / ((p.a - x) * (p.b - x));
        r += qz * dm0;
    }
    return r;
}

ex cauchy_pv_evalf(const ex& q, const ex& b, const ex& a, const ex& z) {
    if (!numeric_args(q, b, a, z)) return cauchy_pv(q, b, a, z).hold();
    const Piece p = make_piece(q, b, a, "cauchy_pv");
    const numeric x = *number(z);
    if (!x.is_real() || !x.is_positive() || x >= p.a) throw std::domain_error("cauchy_pv: needs real 0 < x < a");
    const std::vector<numeric> N = moments(p, static_cast<int>(p.q.size()));
    numeric r = polynomial_part(p, N, x, false);
    const numeric qx = poly(p.q, x);
    if (qx.is_zero()) return r;
    numeric re_m0 = m0_base(p);  // for b = 0, Re E = 0 on the segment
    if (!p.b.is_zero()) {
        const numeric S = sqrt(x / (p.a - x)), rr = sqrt(p.b / (p.a - p.b));
        // Re artanh(y) = artanh(1/y) for y > 1: the principal value across the cut (b, a)
        if (S < rr) re_m0 += 2 * S * atanh(S / rr);
        else if (S > rr) re_m0 += 2 * S * atanh(rr / S);
        else throw pole_error("cauchy_pv: logarithmic singularity at x = b", 1);
    }
    return r + qx * re_m0;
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
