// Cauchy integrals of polynomial profile pieces (theory.md §3), written once for every number type:
//   cauchy(p, z)        = int_b^a sqrt(t/(a-t)) q(t)/(t - z) dt,  q(t) = sum_{k<n} q[k] t^k
//   dcauchy(p, z)       = d/dz of the above
//   cauchy_pv(p, x, S)  = principal value on the contact, 0 < x < a, given S = sqrt(x/(a - x))
// Near the contact M_k(z) = sum_{j<k} z^{k-1-j} N_j + z^k M_0(z) is used with the polynomial
// collected, q(z) M_0(z), so that pieces do not cancel near z = b; beyond |z| = 3a, where that form
// loses ~log10|z/a|^k digits, the series -sum_j (sum_k q_k N_{j+k}) / z^{j+1}.
//
// The exact back end (src/special/cauchy.cpp) instantiates it with GiNaC numbers, the compiled
// back end and exported C++ headers (runtime/cauchy_double.hpp, pasted after this text) with
// doubles. A policy `Num` says what differs:
//   real, complex                 the number types
//   list, scratch, series         lists of reals (resize(n), [k]): a piece's coefficients (at most
//                                 max_terms, clipped there), the moments (up to the far series'),
//                                 and the far series' coefficients
//   pi(), sqrt(complex)           pi; the principal square root
//   beyond(z, r)                  |z| > r
//   series_terms(z, a), negligible(term, sum)   the far series' length and its stopping test
//   at_kink(p, x, qx, value)      the principal value at x = b (to rounding): `value` if the
//                                 logarithm's factor q(b) vanishes, else the singularity
// Standard C++ only (the number types' functions are found by argument-dependent lookup); the
// literals are written real(k), so that exact numbers stay exact.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_CAUCHY
#define PUNCHLINE_RUNTIME_CAUCHY

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace punchline_runtime {

// W_m(theta0) = int_theta0^{pi/2} sin^{2m} t dt with sin theta0 = sqrt(b/v), m = 0..mmax
template <class R, class Out>
void wallis(int mmax, const R& b, const R& v, Out& W) {
    using std::acos, std::sqrt;
    const R s2 = b / v, sn = sqrt(s2), cs = sqrt(R(1) - s2);
    W[0] = acos(sn);
    R sp = sn;  // sin^{2m-1}(theta0)
    for (int m = 1; m <= mmax; ++m) {
        W[m] = R(2 * m - 1) / R(2 * m) * W[m - 1] + sp * cs / R(2 * m);
        sp *= s2;
    }
}

// N_j = int_b^a sqrt(t/(a-t)) t^j dt = 2 a^{j+1} W_{j+1}, j = 0..jmax
template <class Num>
void moments(const typename Num::real& b, const typename Num::real& a, int jmax, typename Num::scratch& N) {
    using R = typename Num::real;
    typename Num::scratch W;
    W.resize(jmax + 2);
    wallis(jmax + 1, b, a, W);
    N.resize(jmax + 1);
    R ap = a;
    for (int j = 0; j <= jmax; ++j, ap *= a) N[j] = R(2) * ap * W[j + 1];
}

// One polynomial slope piece H(t - b) q(t) at one contact length a: everything its Cauchy
// integrals share between points, computed once (a kernel's set-up), so that a point costs a
// few multiplications, a square root and an inverse hyperbolic tangent.
template <class Num>
struct PieceOf {
    using real = typename Num::real;
    typename Num::list q;  // q(t)'s coefficients
    typename Num::list c;  // the polynomial part sum_e c_e z^e (degree n - 2), from the moments
    int n = 0;
    real b = real(0), a = real(0);
    real m0_const = real(0);  // Re M_0 on the flat part: 2 acos sqrt(b/a)
    real r = real(0);         // sqrt(b/(a - b)): where M_0's arctanh changes branch
    // The far series' coefficients mu_j = sum_k q_k N_{j+k}, j < mu_count: computed at the series'
    // first use (most lines have no far point), then shared by every far point, which would
    // otherwise recompute ~40 moments each.
    mutable typename Num::series mu;
    mutable int mu_count = 0;
};

template <class Num, class Q>
PieceOf<Num> piece_of(const Q& q, int n, const typename Num::real& b, const typename Num::real& a) {
    using R = typename Num::real;
    using std::acos, std::sqrt;
    PieceOf<Num> p;
    p.n = std::min(n, Num::max_terms);
    p.b = b;
    p.a = a;
    typename Num::scratch N;
    moments<Num>(b, a, p.n, N);
    p.q.resize(p.n);
    p.c.resize(std::max(p.n - 1, 0));
    for (int k = 0; k < p.n; ++k) p.q[k] = q[k];
    // sum_k q_k sum_{j<k} z^{k-1-j} N_j = sum_e z^e sum_{k>e} q_k N_{k-1-e}
    for (int e = 0; e + 1 < p.n; ++e) {
        R ce = R(0);
        for (int k = e + 1; k < p.n; ++k) ce += p.q[k] * N[k - 1 - e];
        p.c[e] = ce;
    }
    p.m0_const = R(2) * acos(sqrt(b / a));
    p.r = b != R(0) ? R(sqrt(b / (a - b))) : R(0);
    return p;
}

// sum_{k<n} c[k] z^k, or its z-derivative (z: a number, or SIMD lanes of them)
template <class T, class List>
T horner(const List& c, int n, const T& z, bool derivative) {
    using E = std::decay_t<decltype(c[0])>;
    T r = T(E(0));
    for (int k = n; k-- > (derivative ? 1 : 0);) r = r * z + c[k] * (derivative ? E(k) : E(1));
    return r;
}

// M_0(z) - 2 acos sqrt(b/a), written so that its only cut is [b, a]: for b = 0 -pi sqrt(z)/sqrt(z - a)
// (two principal roots), for b > 0 2 S artanh(S / r), S^2 = z/(a - z), which is even in S (the
// choice of root does not matter)
template <class Num>
typename Num::complex m0_excess(const PieceOf<Num>& p, const typename Num::complex& z) {
    using R = typename Num::real;
    using std::atanh;
    if (p.b == R(0)) {
        if (!Num::beyond(z, p.a)) return -Num::pi() * Num::sqrt(z) / Num::sqrt(z - p.a);
        return -Num::pi() / Num::sqrt(R(1) - p.a / z);  // the same function, without the ratio of roots
    }
    const typename Num::complex S = Num::sqrt(z / (p.a - z));
    return R(2) * S * atanh(S / p.r);
}

// The far series' coefficients mu_j = sum_k q_k N_{j+k}, j = 0..jmax, into the piece (the same
// moments, so the same mu_j, whatever jmax was asked first)
template <class Num>
void far_coefficients(const PieceOf<Num>& p, int jmax) {
    using R = typename Num::real;
    if (p.mu_count > jmax) return;
    typename Num::scratch N;
    moments<Num>(p.b, p.a, jmax + p.n, N);
    p.mu.resize(jmax + 1);
    for (int j = 0; j <= jmax; ++j) {
        R mu = R(0);
        for (int k = 0; k < p.n; ++k) mu += p.q[k] * N[j + k];
        p.mu[j] = mu;
    }
    p.mu_count = jmax + 1;
}

// |z| > 3a: -sum_j mu_j / z^{j+1} (order 0) or its derivative (order 1), until two terms in a row
// are negligible
template <class Num>
typename Num::complex far_series(const PieceOf<Num>& p, const typename Num::complex& z, int order) {
    using R = typename Num::real;
    using C = typename Num::complex;
    const int jmax = Num::series_terms(z, p.a);
    far_coefficients(p, jmax);
    const C inv = R(1) / z;
    C sum = C(R(0)), zp = order == 0 ? inv : inv * inv;  // 1 / z^(j + 1 + order)
    int small = 0;
    for (int j = 0; j <= jmax; ++j, zp *= inv) {
        const R& mu = p.mu[j];
        const C term = (order == 0 ? -mu : R(j + 1) * mu) * zp;
        sum += term;
        if (Num::negligible(term, sum)) {
            if (++small >= 2) break;
        } else {
            small = 0;
        }
    }
    return sum;
}

// cauchy and dcauchy given E = m0_excess(p, z) (a kernel that needs both at one point computes
// E once), and without it
template <class Num>
typename Num::complex cauchy(const PieceOf<Num>& p, const typename Num::complex& z, const typename Num::complex& E) {
    using R = typename Num::real;
    if (Num::beyond(z, R(3) * p.a)) return far_series(p, z, 0);
    typename Num::complex r = horner(p.c, p.n - 1, z, false);
    const typename Num::complex qz = horner(p.q, p.n, z, false);
    if (qz != R(0)) r += qz * (p.m0_const + E);
    return r;
}

template <class Num>
typename Num::complex dcauchy(const PieceOf<Num>& p, const typename Num::complex& z, const typename Num::complex& E) {
    using R = typename Num::real;
    using C = typename Num::complex;
    using std::sqrt;
    if (Num::beyond(z, R(3) * p.a)) return far_series(p, z, 1);
    C r = horner(p.c, p.n - 1, z, true) + horner(p.q, p.n, z, true) * (p.m0_const + E);
    const C qz = horner(p.q, p.n, z, false);
    if (qz != R(0)) {
        // M_0' = a E / (2 z (a - z)) + sqrt(b (a - b)) / ((a - z)(b - z))
        C dm0 = p.a * E / (R(2) * z * (p.a - z));
        if (p.b != R(0)) dm0 += sqrt(p.b * (p.a - p.b)) / ((p.a - z) * (p.b - z));
        r += qz * dm0;
    }
    return r;
}

template <class Num>
typename Num::complex m0_excess_near(const PieceOf<Num>& p, const typename Num::complex& z) {
    using R = typename Num::real;
    return Num::beyond(z, R(3) * p.a) ? typename Num::complex(R(0)) : m0_excess(p, z);
}
template <class Num>
typename Num::complex cauchy(const PieceOf<Num>& p, const typename Num::complex& z) {
    return cauchy(p, z, m0_excess_near(p, z));
}
template <class Num>
typename Num::complex dcauchy(const PieceOf<Num>& p, const typename Num::complex& z) {
    return dcauchy(p, z, m0_excess_near(p, z));
}

// The principal value at 0 < x < a given S = sqrt(x/(a - x)): a block kernel computes S once for
// the piece's integral and its own factor sqrt((a - x)/x) = 1/S. Re artanh(y) = artanh(1/y) for
// y > 1 (across the cut), so the arctanh is taken of the smaller of S/r and r/S.
template <class Num>
typename Num::real cauchy_pv(const PieceOf<Num>& p, const typename Num::real& x, const typename Num::real& S) {
    using R = typename Num::real;
    using std::atanh;
    const R r = horner(p.c, p.n - 1, x, false);
    const R qx = horner(p.q, p.n, x, false);
    if (qx == R(0)) return r;
    R re_m0 = p.m0_const;  // for b = 0, Re E = 0 on the segment
    if (p.b != R(0)) {
        const R y = S < p.r ? R(S / p.r) : R(p.r / S);
        if (y >= R(1)) return Num::at_kink(p, x, qx, r + qx * re_m0);  // x = b, to rounding
        re_m0 += R(2) * S * atanh(y);
    }
    return r + qx * re_m0;
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_CAUCHY
