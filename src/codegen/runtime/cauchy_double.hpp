// Double-precision Cauchy integrals of polynomial profile pieces (theory.md §3): runtime/cauchy.hpp's
// formulas at doubles, and their SIMD lanes. A Piece holds what does not depend on the point
// (block kernels build it once per contact length):
//   cauchy(q, n, b, a, z)    = int_b^a sqrt(t/(a-t)) q(t)/(t - z) dt,  q(t) = sum_{k<n} q[k] t^k
//   dcauchy(q, n, b, a, z)   = d/dz of the above
//   cauchy_pv(q, n, b, a, x) = principal value on the contact, 0 < x < a
// Standard C++ only: this text is compiled into libpunchline (runtime.cpp) and copied verbatim into
// exported C++ headers (`punchline export --to cpp`), so both evaluate the same code.
// Needs runtime/simd_double.hpp included (or pasted) before it: sqrt_c, and the forms of cauchy_pv
// for a vreal and of cauchy and dcauchy for a vcplx (every lane a point). The embedded text
// (cauchy_double_text) is runtime/cauchy.hpp followed by this file.
// Include guard, not #pragma once: the text is also pasted into exported headers, and two of
// them in one program must share one copy.
#ifndef PUNCHLINE_RUNTIME_CAUCHY_DOUBLE
#define PUNCHLINE_RUNTIME_CAUCHY_DOUBLE

#ifndef PUNCHLINE_RUNTIME_CAUCHY  // pasted text has it above this file
#include "cauchy.hpp"
#endif

#include <algorithm>
#include <cmath>
#include <complex>

namespace punchline_runtime {

using cplx = std::complex<double>;
constexpr double pi = 3.14159265358979323846;

// |z| > r, without a square root
inline bool beyond(cplx z, double r) { return std::norm(z) > r * r; }

// At most this many coefficients per piece (a polynomial slope of degree 23): the generator
// refuses longer ones, so a piece's set-up needs no allocation.
constexpr int max_piece_terms = 24;
// The far series (|z| > 3a) sums at most this many terms: its terms fall like (a/|z|)^j.
constexpr int max_series_terms = 200;

// Up to N doubles on the stack: a piece's set-up and the far series allocate nothing (every
// caller stays within N by the two limits above).
template <int N>
struct FixedList {
    double v[N];
    void resize(int) {}
    double& operator[](int k) { return v[k]; }
    const double& operator[](int k) const { return v[k]; }
};

// runtime/cauchy.hpp's policy for doubles
struct DoubleNumbers {
    using real = double;
    using complex = cplx;
    using list = FixedList<max_piece_terms>;
    using scratch = FixedList<max_series_terms + max_piece_terms + 2>;
    using series = FixedList<max_series_terms + 1>;
    static constexpr int max_terms = max_piece_terms;
    static double pi() { return punchline_runtime::pi; }
    static cplx sqrt(cplx z) { return sqrt_c(z); }
    static bool beyond(cplx z, double r) { return punchline_runtime::beyond(z, r); }
    // the terms for 1e-18 of the sum
    static int series_terms(cplx z, double a) {
        return std::min(max_series_terms, int(41.5 / std::log(std::sqrt(std::norm(z)) / a)) + 4);
    }
    static bool negligible(cplx term, cplx sum) { return std::norm(term) <= 1e-36 * std::norm(sum); }
    // x = b to rounding: (x - b) log|x - b| -> 0 when q(b) = 0 (a smooth profile), a true
    // logarithmic singularity otherwise (a kink of the profile at b)
    template <class P>
    static double at_kink(const P& p, double x, double qx, double value) {
        double size = 0, xk = 1;
        for (int k = 0; k < p.n; ++k, xk *= x) size += std::abs(p.q[k] * xk);
        return std::abs(qx) <= 1e-12 * size ? value : std::copysign(HUGE_VAL, qx);
    }
};

using Piece = PieceOf<DoubleNumbers>;

inline Piece piece(const double* q, int n, double b, double a) { return piece_of<DoubleNumbers>(q, n, b, a); }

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
// selects; a block with every lane beyond 3a takes the far series in lanes, a block with some the
// scalar code in every lane.
inline vmask beyond(const vcplx& z, double r) { return z.re * z.re + z.im * z.im > r * r; }

// The far series in lanes, every one beyond 3a: as many terms as the lane nearest the contact
// needs (the scalar code's length there, without its early stop), summed from the last (Horner in
// 1/z), the piece's mu_j shared with the scalar code.
inline vcplx far_series(const Piece& p, const vcplx& z, int order) {
    double r2[lanes];
    (z.re * z.re + z.im * z.im).store_unaligned(r2);
    const double nearest = std::sqrt(*std::min_element(r2, r2 + lanes));
    const int jmax = DoubleNumbers::series_terms(cplx(nearest, 0.0), p.a);
    far_coefficients(p, jmax);
    const vcplx inv = 1.0 / z;
    vcplx s(0.0);
    for (int j = jmax; j >= 0; --j) s = s * inv + (order == 0 ? -p.mu[j] : (j + 1) * p.mu[j]);
    return order == 0 ? s * inv : s * inv * inv;
}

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

// As the scalar m0_excess_near: a block wholly beyond 3a (the far series) needs no M_0; in a block
// with some lanes there, theirs are not used (the block takes the scalar code).
inline vcplx m0_excess_near(const Piece& p, const vcplx& z) {
    return vm::all(beyond(z, 3 * p.a)) ? vcplx(0.0) : m0_excess(p, z);
}

inline vmask is_zero(const vcplx& z) { return (z.re == 0.0) & (z.im == 0.0); }

inline vcplx cauchy(const Piece& p, const vcplx& z, const vcplx& E) {
    const vmask far = beyond(z, 3 * p.a);
    if (vm::all(far)) return far_series(p, z, 0);
    if (xsimd::any(far)) return vm::lanewise_c(z, [&](cplx v) { return cauchy(p, v); });
    const vcplx r = horner(p.c, p.n - 1, z, false), qz = horner(p.q, p.n, z, false);
    const vmask zero = is_zero(qz);
    if (vm::all(zero)) return r;
    return vm::select(zero, r, r + qz * (p.m0_const + E));
}

inline vcplx dcauchy(const Piece& p, const vcplx& z, const vcplx& E) {
    const vmask far = beyond(z, 3 * p.a);
    if (vm::all(far)) return far_series(p, z, 1);
    if (xsimd::any(far)) return vm::lanewise_c(z, [&](cplx v) { return dcauchy(p, v); });
    const vcplx r = horner(p.c, p.n - 1, z, true) + horner(p.q, p.n, z, true) * (p.m0_const + E);
    const vcplx qz = horner(p.q, p.n, z, false);
    const vmask zero = is_zero(qz);
    if (vm::all(zero)) return r;
    vcplx dm0 = p.a * E / (2.0 * z * (p.a - z));
    if (p.b != 0) dm0 += std::sqrt(p.b * (p.a - p.b)) / ((p.a - z) * (p.b - z));
    return vm::select(zero, r, r + qz * dm0);
}

inline vcplx cauchy(const Piece& p, const vcplx& z) { return cauchy(p, z, m0_excess_near(p, z)); }
inline vcplx dcauchy(const Piece& p, const vcplx& z) { return dcauchy(p, z, m0_excess_near(p, z)); }
#endif

// The same for one call: the set-up and the point together.
inline cplx cauchy(const double* q, int n, double b, double a, cplx z) { return cauchy(piece(q, n, b, a), z); }
inline cplx dcauchy(const double* q, int n, double b, double a, cplx z) { return dcauchy(piece(q, n, b, a), z); }
inline double cauchy_pv(const double* q, int n, double b, double a, double x) {
    return cauchy_pv(piece(q, n, b, a), x);
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_CAUCHY_DOUBLE
