// Double-precision Cauchy integrals of polynomial profile pieces (theory.md §3), the counterpart of
// src/special/cauchy.cpp with the same branch and cancellation handling; a Piece holds what
// does not depend on the point (block kernels build it once per contact length):
//   cauchy(q, n, b, a, z)    = int_b^a sqrt(t/(a-t)) q(t)/(t - z) dt,  q(t) = sum_{k<n} q[k] t^k
//   dcauchy(q, n, b, a, z)   = d/dz of the above
//   cauchy_pv(q, n, b, a, x) = principal value on the contact, 0 < x < a
// Standard C++ only: this text is compiled into libpunchline (runtime.cpp) and copied verbatim into
// exported C++ headers (`punchline export --to cpp`), so both evaluate the same code.
// Needs runtime/simd_double.hpp included (or pasted) before it: sqrt_c, and the forms of cauchy_pv
// for a vreal and of cauchy and dcauchy for a vcplx (every lane a point).
// Include guard, not #pragma once: the text is also pasted into exported headers, and two of
// them in one program must share one copy.
#ifndef PUNCHLINE_RUNTIME_CAUCHY_DOUBLE
#define PUNCHLINE_RUNTIME_CAUCHY_DOUBLE

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace punchline_runtime {

using cplx = std::complex<double>;
constexpr double pi = 3.14159265358979323846;

// |z| > r, without a square root
inline bool beyond(cplx z, double r) { return std::norm(z) > r * r; }

// At most this many coefficients per piece (a polynomial slope of degree 23): the generator
// refuses longer ones, so a piece's set-up needs no allocation.
constexpr int max_piece_terms = 24;

// W_m(theta0) = int_theta0^{pi/2} sin^{2m} t dt with sin theta0 = sqrt(b/v), m = 0..mmax
template <class Out>
void wallis(int mmax, double b, double v, Out& W) {
    const double s2 = b / v, sn = std::sqrt(s2), cs = std::sqrt(1 - s2);
    W[0] = std::acos(sn);
    double sp = sn;
    for (int m = 1; m <= mmax; ++m) {
        W[m] = (2.0 * m - 1) / (2.0 * m) * W[m - 1] + sp * cs / (2 * m);
        sp *= s2;
    }
}

// N_j = int_b^a sqrt(t/(a-t)) t^j dt, j = 0..jmax
template <class Out>
void moments(double b, double a, int jmax, Out& N) {
    double W[2 * max_piece_terms + 256];
    std::vector<double> big;
    double* w = W;
    if (jmax + 2 > int(sizeof W / sizeof W[0])) big.resize(size_t(jmax) + 2), w = big.data();
    wallis(jmax + 1, b, a, w);
    double ap = a;
    for (int j = 0; j <= jmax; ++j, ap *= a) N[j] = 2 * ap * w[j + 1];
}

// One polynomial slope piece H(t - b) q(t) at one contact length a: everything its Cauchy
// integrals share between points, computed once (a kernel's set-up), so that a point costs a
// few multiplications, a square root and an inverse hyperbolic tangent.
struct Piece {
    double q[max_piece_terms];
    double c[max_piece_terms];  // the polynomial part sum_e c_e z^e (degree n - 2), from the moments
    int n = 0;
    double b = 0, a = 0;
    double m0_const = 0;  // Re M_0 on the flat part: 2 acos sqrt(b/a)
    double r = 0;         // sqrt(b/(a - b)): where M_0's arctanh changes branch
};

inline Piece piece(const double* q, int n, double b, double a) {
    Piece p;
    p.n = n < max_piece_terms ? n : max_piece_terms;
    p.b = b;
    p.a = a;
    double N[max_piece_terms + 1];
    moments(b, a, p.n, N);
    for (int k = 0; k < p.n; ++k) p.q[k] = q[k];
    // sum_k q_k sum_{j<k} z^{k-1-j} N_j = sum_e z^e sum_{k>e} q_k N_{k-1-e}
    for (int e = 0; e + 1 < p.n; ++e) {
        double ce = 0;
        for (int k = e + 1; k < p.n; ++k) ce += q[k] * N[k - 1 - e];
        p.c[e] = ce;
    }
    p.m0_const = 2 * std::acos(std::sqrt(b / a));
    p.r = b != 0 ? std::sqrt(b / (a - b)) : 0;
    return p;
}

// sum_{k<n} c[k] z^k, or its z-derivative
template <class T>
T horner(const double* c, int n, T z, bool derivative) {
    T r(0.0);
    for (int k = n; k-- > (derivative ? 1 : 0);) r = r * z + c[k] * (derivative ? double(k) : 1.0);
    return r;
}

// M_0(z) - 2 acos sqrt(b/a), written so that its only cut is [b, a]
inline cplx m0_excess(const Piece& p, cplx z) {
    if (p.b == 0) {
        if (!beyond(z, p.a)) return -pi * sqrt_c(z) / sqrt_c(z - p.a);
        return -pi / sqrt_c(1.0 - p.a / z);
    }
    const cplx S = sqrt_c(z / (p.a - z));
    return 2.0 * S * std::atanh(S / p.r);
}

// |z| > 3a: -sum_j mu_j / z^{j+1} (order 0) or its derivative (order 1), mu_j = sum_k q_k N_{j+k}
inline cplx far_series(const Piece& p, cplx z, int order) {
    // the terms fall like (a/|z|)^j (|z| > 3a): the moments for 1e-18 of the sum, at most 200 terms
    const int jmax = std::min(200, int(41.5 / std::log(std::sqrt(std::norm(z)) / p.a)) + 4);
    double N[200 + max_piece_terms + 1];
    moments(p.b, p.a, jmax + p.n, N);
    const cplx inv = 1.0 / z;
    cplx sum = 0, zp = order == 0 ? inv : inv * inv;  // 1 / z^(j + 1 + order)
    int small = 0;
    for (int j = 0; j <= jmax; ++j, zp *= inv) {
        double mu = 0;
        for (int k = 0; k < p.n; ++k) mu += p.q[k] * N[j + k];
        const cplx term = (order == 0 ? -mu : (j + 1) * mu) * zp;
        sum += term;
        if (std::norm(term) <= 1e-36 * std::norm(sum)) {
            if (++small >= 2) break;
        } else {
            small = 0;
        }
    }
    return sum;
}

// cauchy and dcauchy given E = m0_excess(p, z) (a kernel that needs both at one point computes
// E once), and without it
inline cplx cauchy(const Piece& p, cplx z, cplx E) {
    if (beyond(z, 3 * p.a)) return far_series(p, z, 0);
    cplx r = horner(p.c, p.n - 1, z, false);
    const cplx qz = horner(p.q, p.n, z, false);
    if (qz != 0.0) r += qz * (p.m0_const + E);
    return r;
}

inline cplx dcauchy(const Piece& p, cplx z, cplx E) {
    if (beyond(z, 3 * p.a)) return far_series(p, z, 1);
    cplx r = horner(p.c, p.n - 1, z, true) + horner(p.q, p.n, z, true) * (p.m0_const + E);
    const cplx qz = horner(p.q, p.n, z, false);
    if (qz != 0.0) {
        cplx dm0 = p.a * E / (2.0 * z * (p.a - z));
        if (p.b != 0) dm0 += std::sqrt(p.b * (p.a - p.b)) / ((p.a - z) * (p.b - z));
        r += qz * dm0;
    }
    return r;
}

inline cplx m0_excess_near(const Piece& p, cplx z) { return beyond(z, 3 * p.a) ? cplx(0.0) : m0_excess(p, z); }
inline cplx cauchy(const Piece& p, cplx z) { return cauchy(p, z, m0_excess_near(p, z)); }
inline cplx dcauchy(const Piece& p, cplx z) { return dcauchy(p, z, m0_excess_near(p, z)); }

// S = sqrt(x/(a - x)) given: a block kernel computes it once for the piece's integral and its own
// factor sqrt((a - x)/x) = 1/S (and, for a mirrored piece at a - x, for the other piece's S).
inline double cauchy_pv(const Piece& p, double x, double S) {
    double r = horner(p.c, p.n - 1, x, false);
    const double qx = horner(p.q, p.n, x, false);
    if (qx == 0) return r;
    double re_m0 = p.m0_const;
    if (p.b != 0) {
        const double y = S < p.r ? S / p.r : p.r / S;
        if (y >= 1) {
            // x = b to rounding: (x - b) log|x - b| -> 0 when q(b) = 0 (a smooth profile), a true
            // logarithmic singularity otherwise (a kink of the profile at b)
            double size = 0, xk = 1;
            for (int k = 0; k < p.n; ++k, xk *= x) size += std::abs(p.q[k] * xk);
            return std::abs(qx) <= 1e-12 * size ? r + qx * re_m0 : std::copysign(HUGE_VAL, qx);
        }
        re_m0 += 2 * S * std::atanh(y);
    }
    return r + qx * re_m0;
}

inline double cauchy_pv(const Piece& p, double x) { return cauchy_pv(p, x, p.b != 0 ? std::sqrt(x / (p.a - x)) : 0.0); }

#ifdef PUNCHLINE_SIMD
// cauchy_pv in every lane: the same formulas, the branch on S < r a select; where a lane sits at
// x = b to rounding (the rare branch), every lane takes the scalar code. With y = u / v (u < v),
// 2 atanh y = log1p(2u / (v - u)): one quotient and a log1p, which are cheaper in lanes than the
// quotient y and atanh (libmvec's log1p against its atanh), and v - u of the rounded S and r is
// exact near y = 1, where 1 - y would be formed from a rounded y.
inline vreal cauchy_pv(const Piece& p, const vreal& x, const vreal& S) {
    const vreal r = horner(p.c, p.n - 1, x, false), qx = horner(p.q, p.n, x, false);
    if (p.b == 0) return xsimd::select(qx == 0.0, r, r + qx * p.m0_const);
    const auto below = S < p.r;
    const vreal u = xsimd::select(below, S, vreal(p.r)), v = xsimd::select(below, vreal(p.r), S), d = v - u;
    // the scalar code's y = u / v rounds to 1 exactly where u / v >= 1 - 2^-54, i.e. where
    // v - u <= 2^-54 v (v - u is exact there, by Sterbenz's lemma; 2^-54 v is exact)
    if (xsimd::any(d <= 0x1p-54 * v))
        return vm::lanewise(x, S, [&](double xk, double sk) { return cauchy_pv(p, xk, sk); });
    return xsimd::select(qx == 0.0, r, r + qx * (p.m0_const + S * vm::log1p(2.0 * u / d)));
}

inline vreal cauchy_pv(const Piece& p, const vreal& x) {
    return cauchy_pv(p, x, p.b != 0 ? vm::sqrt(x / (p.a - x)) : vreal(0.0));
}

// cauchy and dcauchy in every lane (a complex point each): the scalar formulas, their branches
// selects; a block with a lane beyond 3a (the far series) takes the scalar code in every lane.
inline vmask beyond(const vcplx& z, double r) { return z.re * z.re + z.im * z.im > r * r; }

inline vcplx m0_excess(const Piece& p, const vcplx& z) {
    if (p.b == 0) {
        const vmask far = beyond(z, p.a);
        vcplx in, out;
        if (!vm::all(far)) in = -pi * vm::sqrt_c(z) / vm::sqrt_c(z - p.a);
        if (xsimd::any(far)) out = -pi / vm::sqrt_c(1.0 - p.a / z);
        return vm::select(far, out, in);
    }
    const vcplx S = vm::sqrt_c(z / (p.a - z));
    return 2.0 * S * vm::atanh(S / p.r);
}

inline vmask is_zero(const vcplx& z) { return (z.re == 0.0) & (z.im == 0.0); }

inline vcplx cauchy(const Piece& p, const vcplx& z, const vcplx& E) {
    if (xsimd::any(beyond(z, 3 * p.a))) return vm::lanewise_c(z, [&](cplx v) { return cauchy(p, v); });
    const vcplx r = horner(p.c, p.n - 1, z, false), qz = horner(p.q, p.n, z, false);
    const vmask zero = is_zero(qz);
    if (vm::all(zero)) return r;
    return vm::select(zero, r, r + qz * (p.m0_const + E));
}

inline vcplx dcauchy(const Piece& p, const vcplx& z, const vcplx& E) {
    if (xsimd::any(beyond(z, 3 * p.a))) return vm::lanewise_c(z, [&](cplx v) { return dcauchy(p, v); });
    const vcplx r = horner(p.c, p.n - 1, z, true) + horner(p.q, p.n, z, true) * (p.m0_const + E);
    const vcplx qz = horner(p.q, p.n, z, false);
    const vmask zero = is_zero(qz);
    if (vm::all(zero)) return r;
    vcplx dm0 = p.a * E / (2.0 * z * (p.a - z));
    if (p.b != 0) dm0 += std::sqrt(p.b * (p.a - p.b)) / ((p.a - z) * (p.b - z));
    return vm::select(zero, r, r + qz * dm0);
}

inline vcplx cauchy(const Piece& p, const vcplx& z) { return cauchy(p, z, m0_excess(p, z)); }
inline vcplx dcauchy(const Piece& p, const vcplx& z) { return dcauchy(p, z, m0_excess(p, z)); }
#endif

// The same for one call: the set-up and the point together.
inline cplx cauchy(const double* q, int n, double b, double a, cplx z) { return cauchy(piece(q, n, b, a), z); }
inline cplx dcauchy(const double* q, int n, double b, double a, cplx z) { return dcauchy(piece(q, n, b, a), z); }
inline double cauchy_pv(const double* q, int n, double b, double a, double x) {
    return cauchy_pv(piece(q, n, b, a), x);
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_CAUCHY_DOUBLE
