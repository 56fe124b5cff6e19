// The growth superposition in double precision (theory.md §2): where the closed forms cancel (within
// 1e-3 a of a smooth edge, their inverse square roots; a contact just past where its growth
// starts, (a - b)/a) a field is the sum of the flat punches the contact grew through,
// int p'(s) (flat punch of width s) ds, which has no cancellation. Valid for a punch that keeps
// its shape as the contact grows and a contact [x0(s), x0(s) + s] with x0 linear in s. Used by
// the compiled back end and pasted into exported C++ headers, so both take the same routes.
// Needs runtime/simd_double.hpp (sqrt_c) and runtime/gauss_legendre.hpp included (or pasted) before it.
//
// The density is passed as p'(origin + sigma), a function of the offset sigma from the growth's
// origin (its start, 0 without one): right at a growth start the fields scale like a power of
// a - start, and a width s = a - tau formed in double next to start would carry ulp(a)/(a - start)
// of them; the offsets formed here from a - start carry none. A density kernel with s - start
// replaced by sigma symbolically (Derivation::dforce_from_start) keeps them exact.
// Include guard, not #pragma once: the text is also pasted into exported headers, and two of
// them in one program must share one copy.
#ifndef PUNCHLINE_RUNTIME_GROWTH
#define PUNCHLINE_RUNTIME_GROWTH

#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace punchline_runtime {

// Where the closed forms cancel, as fractions of the contact length a (the reasons: above, and
// compiled_backend.cpp); written once here for the compiled back end and the exported headers.
constexpr double near_edge = 1e-3;              // pressure and potentials, next to a smooth edge
constexpr double short_growth_fraction = 0.05;  // a contact this little past its growth start
// Beyond this many a from the contact the potentials' closed forms can under- or overflow in their
// products of powers of w (a 1/sqrt(w) taken before the sqrt(w - a) that cancels it): they are taken
// this far out in the same direction and scaled (routes_double.hpp's potentials_line)
constexpr double far_field = 1e30;

struct Growth {
    double beta = 0;             // x0(s) = x0(a) - beta (a - s)
    std::vector<double> breaks;  // widths where a term of p'(s) switches on (p' is not smooth there)
    bool has_start = false;      // p'(s) = 0 below `start` (no load before the contact reaches it)
    double start = 0;
    int start_term = -1;  // the term of p'(s) whose gate opens at `start` (the first such)
    bool smooth_left = false, smooth_right = false;

    // where the density's offsets are counted from
    double origin() const { return has_start ? start : 0.0; }

    // the contact has grown less than 5% beyond its start: every field by growth
    bool short_growth(double a) const { return has_start && a - start < short_growth_fraction * a; }
    // whether the left (right) edge is smooth and moves as the contact grows
    bool moving_left() const { return smooth_left && beta < 0; }
    bool moving_right() const { return smooth_right && beta > -1; }
    // distances dl, dr to the edges: the nearer one is within 1e-3 a, smooth, and moves as the
    // contact grows. Points farther than that from each moving edge never take the route.
    bool near_moving_edge(double a, double dl, double dr) const {
        return std::min(dl, dr) < near_edge * a && ((dl < dr && moving_left()) || (dl >= dr && moving_right()));
    }
};

// `gates`: per term of p'(s), (root, rise) of its gate when that is linear in s, NaN otherwise.
// The growth starts at the first root if every term switches on that way (square-square
// profiles excepted: a flat punch of their own carries load from the start).
inline Growth make_growth(double beta, const std::vector<std::pair<double, double>>& gates, bool square_square,
                          bool smooth_left, bool smooth_right) {
    Growth g;
    g.beta = beta;
    g.smooth_left = smooth_left;
    g.smooth_right = smooth_right;
    bool all_switch_on = true;
    for (const auto& [root, rise] : gates) {
        if (std::isfinite(root) && rise > 0) g.breaks.push_back(root);
        else all_switch_on = false;  // e.g. a term on from s = 0
    }
    if (all_switch_on && !g.breaks.empty() && !square_square) {
        const auto first = std::min_element(g.breaks.begin(), g.breaks.end());
        if (*first > 0) g.has_start = true, g.start = *first, g.start_term = static_cast<int>(first - g.breaks.begin());
    }
    return g;
}

// P(a) = int_start^a p'(s) ds (for a short growth, where the closed form cancels as (a - b)/a),
// integrated over the offset sigma = s - origin
// P(hi) - P(lo) = int_lo^hi p'(s) ds without the difference (which cancels as lo -> hi: the
// tangential force as a* -> a); widths below the origin carry nothing.
template <class Density>
double force_growth_between(const Density& density, const Growth& g, double lo, double hi) {
    const double o = g.origin();
    lo = std::max(lo, o);
    if (!(hi > lo)) return 0;
    std::vector<std::pair<double, double>> kinks;
    for (const double k : g.breaks)
        if (k >= lo && k < hi) kinks.push_back({k - o, 0});
    return graded_integral_over<double>(density, lo - o, hi - o, kinks);
}

template <class Density>
double force_by_growth(const Density& density, const Growth& g, double a) {
    return force_growth_between(density, g, g.origin(), a);
}

// The density at n offsets: in one call where the caller's density takes arrays (a block
// kernel: SIMD lanes), else offset by offset.
template <class Density>
void densities(const Density& density, const double* sigma, double* out, size_t n) {
    if constexpr (std::is_invocable_v<const Density&, const double*, double*, size_t>) {
        density(sigma, out, n);
    } else {
        for (size_t i = 0; i < n; ++i) out[i] = density(sigma[i]);
    }
}

// The density at n offsets by block kernels (kernel_generator.hpp's pl_dforce_block signature):
// `from_start` of the offsets themselves (p'(start + sigma)), else `widths` of origin + sigma, a
// stack buffer at a time; where a real block left its domain (NaN), `point(sigma)`.
using DensityBlock = void (*)(const double*, const double*, double*, long);
template <class Point>
void block_densities(DensityBlock from_start, DensityBlock widths, const double* P, double origin, const Point& point,
                     const double* sigma, double* out, size_t n) {
    if (from_start) {
        from_start(P, sigma, out, static_cast<long>(n));
    } else {
        constexpr size_t chunk = 64;
        double s[chunk];
        for (size_t from = 0; from < n; from += chunk) {
            const size_t m = std::min(chunk, n - from);
            for (size_t i = 0; i < m; ++i) s[i] = origin + sigma[from + i];
            widths(P, s, out + from, static_cast<long>(m));
        }
    }
    for (size_t i = 0; i < n; ++i)
        if (std::isnan(out[i])) out[i] = point(sigma[i]);
}

// p(a, x) at distances dl, dr (from punch-frame positions) to the edges; nullopt where the growth
// is not bounded. Contact at width s: [x0(s), x0(s) + s], x0(s) = x0(a) - beta (a - s). With
// tau = a - s the flat punch of width s sees the point at distances dl + beta tau (left) and
// dr - (1 + beta) tau (right). The growth is integrated back to tau_end: where the point leaves
// the contact (a distance closes: it is then c (tau_end - tau) exactly, no difference of nearby
// numbers) or the width below which p' vanishes, whichever comes first. tau = tau_end (1 - v^2)
// removes the inverse square root: the integrand is smooth in v.
template <class Density>
std::optional<double> pressure_by_growth(const Density& density, const Growth& g, double a, double dl, double dr) {
    const double beta = g.beta;
    double tau_end = HUGE_VAL;
    int closing = 0;  // -1: the left distance closes at tau_end, 1: the right one, 0: neither
    if (beta < 0 && dl / -beta < tau_end) tau_end = dl / -beta, closing = -1;
    if (beta > -1 && dr / (1 + beta) < tau_end) tau_end = dr / (1 + beta), closing = 1;
    if (g.has_start && a - g.start < tau_end) tau_end = a - g.start, closing = 0;
    if (!(tau_end < HUGE_VAL) || tau_end <= 0) return std::nullopt;
    // the offset of width s = a - tau from the origin: rest + tau_end v^2 (rest = 0 when the
    // integral runs back to the start, so that sigma is exact there)
    const double rest = (a - g.origin()) - tau_end;
    // p'(s) / (pi sqrt(nl nr)) dtau, dtau = 2 tau_end v dv, with p'(s) given
    auto with_density = [&](double v, double p) {
        const double tau = tau_end * (1 - v * v);
        const double nl = closing == -1 ? -beta * tau_end * v * v : dl + beta * tau;
        const double nr = closing == 1 ? (1 + beta) * tau_end * v * v : dr - (1 + beta) * tau;
        return p * 2 * tau_end * v / (3.14159265358979323846 * std::sqrt(nl * nr));
    };
    auto offset = [&](double v) { return rest + tau_end * v * v; };
    auto integrand = [&](double v) { return with_density(v, density(offset(v))); };
    // where a term of p'(s) switches on among the widths integrated (at v^2 = u), p' is not
    // smooth: grade there; one that switches on just below them (u < 0, as the point nears where
    // a rounding starts) puts a branch point sqrt(-u) off v = 0: grade towards 0. At u = 0 (the
    // integral runs back to the growth start) p' ~ sigma^(k/2) = (tau_end v^2)^(k/2) is smooth in v
    std::vector<std::pair<double, double>> kinks;
    for (const double b : g.breaks) {
        const double u = ((b - g.origin()) - rest) / tau_end;
        if (u > 0 && u < 1) kinks.push_back({std::sqrt(u), 0});
        else if (u < 0 && u > -1) kinks.push_back({0, std::sqrt(-u)});
    }
    // a distance that does not close at tau_end but nearly does (the point just outside where a
    // rounding starts, when the integral runs back to the growth start) is rem + kappa tau_end v^2
    // there: a branch point sqrt(rem / (kappa tau_end)) off v = 0
    auto nearly_closing = [&](double rem, double kappa) {
        if (kappa > 0 && rem < kappa * tau_end) kinks.push_back({0, std::sqrt(std::max(rem, 0.0) / (kappa * tau_end))});
    };
    if (closing != -1) nearly_closing(dl + beta * tau_end, -beta);
    if (closing != 1) nearly_closing(dr - (1 + beta) * tau_end, 1 + beta);
    if (kinks.empty()) {
        const QuadratureRule& r = gauss_legendre24();
        constexpr size_t m = 24;  // the rule's nodes
        double sigma[m], p[m];
        for (size_t i = 0; i < m; ++i) sigma[i] = offset(r.nodes[i]);
        densities(density, sigma, p, m);
        double sum = 0;
        for (size_t i = 0; i < m; ++i) sum += r.weights[i] * with_density(r.nodes[i], p[i]);
        return sum;
    }
    return graded_integral_over<double>(integrand, 0, 1, kinks);
}

// phi(a, w) and phi'(a, w) by growth, within 1e-3 a of the nearer edge if that one is smooth and
// moves with the growth, or at any w while the growth is short:
//   phi(a, w) = phi(a1, w) + int_{a1}^{a} p'(s) phi_flat(s, w) ds  (the growth from a1 to a):
// at a1 = a - 0.05 a the edges are 1e-2 a away from w and the closed form is accurate (below the
// first width where p'(s) switches on it is 0, which it also is).
// Whether potentials_by_growth takes w: a few multiplications, no square root (every point of a
// line or grid asks).
inline bool potential_takes_growth(const Growth& g, double a, double x0, std::complex<double> w) {
    if (g.short_growth(a)) return true;
    const double nl = std::norm(w - x0), nr = std::norm(w - (x0 + a)), r = near_edge * a;
    return nl < nr ? nl < r * r && g.moving_left() : nr < r * r && g.moving_right();
}

// phi (v[0]) and phi' (v[1]) at one point: the growth route integrates both at once (one density
// and two square roots a node serve both)
using PotentialPair = Sums<std::complex<double>, 2>;

// 1/q by its conjugate over |q|^2, away from overflow and underflow (the growth route's q: the
// product of two distances' square roots, far from both); GCC's general division elsewhere.
inline std::complex<double> reciprocal(std::complex<double> q) {
    const double n = q.real() * q.real() + q.imag() * q.imag();
    if (!(n > 1e-290 && n < 1e290)) return 1.0 / q;
    const double r = 1 / n;
    return {q.real() * r, -q.imag() * r};
}

#ifdef PUNCHLINE_SIMD
// reciprocal in every lane; where a lane is out of its range, the scalar form in every lane
inline vcplx reciprocal(const vcplx& q) {
    const vreal n = q.re * q.re + q.im * q.im;
    if (!xsimd::all((n > 1e-290) & (n < 1e290)))
        return vm::lanewise_c(q, [](std::complex<double> v) { return reciprocal(v); });
    const vreal r = 1.0 / n;
    return {q.re * r, vm::neg(q.im) * r};
}
inline vcplx times_i(const vcplx& z) { return {vm::neg(z.im), z.re}; }
#endif
inline std::complex<double> times_i(std::complex<double> z) { return {-z.imag(), z.real()}; }

// The growth route of the potentials at w: nullopt where potential_takes_growth says no. `closed(a1,
// w, derivative)` is the closed form at contact length a1, asked only for the potentials wanted
// (want_phi, want_dphi; the other comes back 0); x0 the left edge at a.
template <class Density, class Closed>
std::optional<PotentialPair> potentials_by_growth(const Density& density, const Closed& closed, const Growth& g,
                                                  double a, double x0, std::complex<double> w, bool want_phi,
                                                  bool want_dphi) {
    using cd = std::complex<double>;
    if (!potential_takes_growth(g, a, x0, w)) return std::nullopt;
    const double beta = g.beta;
    const cd eps_l = w - x0, eps_r = w - (x0 + a);  // formed once: small and exact to rounding
    const bool shortg = g.short_growth(a);
    const double tau0 = shortg ? a - g.start : short_growth_fraction * a, a1 = a - tau0, span = a - g.origin();
    PotentialPair base(0.0);  // no load at the growth's start
    if (!shortg && want_phi) base.v[0] = closed(a1, w, false);
    if (!shortg && want_dphi) base.v[1] = closed(a1, w, true);
    // At tau = a - s: w - l(s) = eps_l + beta tau, w - r(s) = eps_r + (1 + beta) tau. Sums keep
    // the imaginary part of w as it is (its sign of zero picks the side of a cut on the real axis).
    const double pi = 3.14159265358979323846;
    // the flat punch of width s at w: phi = i / (2 pi rl rr), phi' = -i / (4 pi) (1 / (nl rl rr) +
    // 1 / (rl nr rr)) = -i / (4 pi) (nl + nr) / (rl rr)^3, with rl^2 = nl, rr^2 = nr; the nodes of
    // a panel in SIMD lanes (this route is most of a displacement line next to a smooth edge)
    const double im_l = eps_l.imag(), im_r = eps_r.imag();
    auto flat = [&](const vreal& tau, const vreal& p, vcplx& phi, vcplx& dphi) {
        const vcplx nl(eps_l.real() + beta * tau, vreal(im_l)), nr(eps_r.real() + (1 + beta) * tau, vreal(im_r));
        const vcplx q = reciprocal(vm::sqrt_c(nl) * vm::sqrt_c(nr));
        const vreal c = p / (2 * pi);
        phi = times_i(vcplx(c * vm::re(q), c * vm::im(q)));
        dphi = -0.5 * (phi * ((nl + nr) * (q * q)));
    };
    // a quadrature panel's nodes at once: the density in one call (a block kernel's SIMD lanes)
    auto integrand = [&](const double* tau, PotentialPair* out, size_t n) {
        // n: graded_integral's panel. sigma is zeroed first: without SIMD, GCC 12 warns that it
        // may be read unset (-Wmaybe-uninitialized, an exported header built with -Werror)
        double sigma[panel_nodes] = {}, p[panel_nodes];
        for (size_t k = 0; k < n; ++k) sigma[k] = span - tau[k];  // width a - tau
        densities(density, sigma, p, n);
        double v[2][2 * panel_nodes];  // phi and phi', real and imaginary parts interleaved
        for (long k = 0; k < long(n); k += lanes) {
            vcplx phi, dphi;
            flat(vm::load(tau, k, long(n)), vm::load(p, k, long(n)), phi, dphi);
            vm::store_c(v[0], k, long(n), phi);
            vm::store_c(v[1], k, long(n), dphi);
        }
        for (size_t k = 0; k < n; ++k) {
            out[k].v[0] = cd(v[0][2 * k], v[0][2 * k + 1]);
            out[k].v[1] = cd(v[1][2 * k], v[1][2 * k + 1]);
        }
    };
    // the factor of each moving edge is singular at tau_s = -eps / kappa, off the real axis by
    // |Im eps| / kappa: graded towards its nearest real point from both sides
    std::vector<std::pair<double, double>> points;
    for (const auto& [e, kappa] : {std::pair<cd, double>{eps_l, beta}, std::pair<cd, double>{eps_r, 1 + beta}}) {
        if (kappa == 0) continue;  // an edge fixed in the punch frame: its factor is constant
        const cd ts = -e / kappa;
        const double tc = std::clamp(ts.real(), 0.0, tau0);
        points.push_back({tc, std::max(std::abs(ts - tc), 1e-300)});
    }
    for (const double b : g.breaks)  // p'(s) is not smooth where a term switches on (or just below a1)
        if (b < a) points.push_back({span - (b - g.origin()), std::max(a1 - b, 0.0)});
    PotentialPair sum = base + graded_integral_over<PotentialPair>(integrand, 0, tau0, points);
    if (!want_phi) sum.v[0] = 0;
    if (!want_dphi) sum.v[1] = 0;
    return sum;
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_GROWTH
