// The 'solve' unknown in double precision: the root u of the limit condition R(u) = K_left - K_right
// in its interval (lo, hi) at one contact length (theory.md §5). Compiled into libpunchline (the
// compiled back end) and pasted into exported headers of 'solve' profiles, so that both solve it
// the same way.
// Include guard, not #pragma once: the text is also pasted into exported headers, and two of
// them in one program must share one copy.
#ifndef PUNCHLINE_RUNTIME_LIMIT_ROOT
#define PUNCHLINE_RUNTIME_LIMIT_ROOT

#include <cmath>
#include <limits>

namespace punchline_runtime {

enum class RootStatus { found, empty_interval, no_sign_change };

struct LimitRoot {
    double u;
    RootStatus status;
};

// Illinois false position between lo and hi, whose residuals flo and fhi have opposite signs, with
// a bisection every sixth step (so that a flat residual cannot stall it), until done(lo, hi), a zero
// residual or `iterations` steps: the last iterate. Written once for every number type with
// arithmetic and comparisons against 0: doubles here, the exact back end's numbers at its working
// precision (exact_backend.cpp).
template <class T, class F, class Done>
T illinois(const F& residual, T lo, T hi, T flo, T fhi, const Done& done, int iterations) {
    T u = hi;
    int side = 0;
    for (int it = 0; it < iterations && !done(lo, hi); ++it) {
        u = (it % 6 == 5) ? (lo + hi) / 2 : (lo * fhi - hi * flo) / (fhi - flo);
        if (!(u > lo && u < hi)) u = (lo + hi) / 2;
        const T fu = residual(u);
        if (fu == 0) break;
        if ((fu > 0) == (fhi > 0)) {
            hi = u, fhi = fu;
            if (side == -1) flo /= 2;  // the same end kept twice: halve the other's weight
            side = -1;
        } else {
            lo = u, flo = fu;
            if (side == +1) fhi /= 2;
            side = +1;
        }
    }
    return u;
}

// The root to the last bit of u. The interval's ends are often where a rounding just starts, where
// the closed forms divide by zero: each end steps inside until the residual is finite there.
template <class F>
LimitRoot limit_root(const F& residual, double lo, double hi) {
    if (!(lo < hi)) return {lo, RootStatus::empty_interval};
    double flo = residual(lo), fhi = residual(hi);
    for (int k = 0; k < 8 && !std::isfinite(flo); ++k) flo = residual(lo += (hi - lo) * 1e-12 * std::pow(10.0, k));
    for (int k = 0; k < 8 && !std::isfinite(fhi); ++k) fhi = residual(hi -= (hi - lo) * 1e-12 * std::pow(10.0, k));
    if (flo == 0) return {lo, RootStatus::found};
    if (fhi == 0) return {hi, RootStatus::found};
    if (!std::isfinite(flo) || !std::isfinite(fhi) || (flo > 0) == (fhi > 0)) return {lo, RootStatus::no_sign_change};
    auto done = [](double l, double h) { return h - l <= 4 * std::numeric_limits<double>::epsilon() * std::abs(h); };
    return {illinois(residual, lo, hi, flo, fhi, done, 300), RootStatus::found};
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_LIMIT_ROOT
