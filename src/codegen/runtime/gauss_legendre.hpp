// Gauss-Legendre quadrature on [0, 1] and graded composite rules towards near-singular points, in
// double precision, for the growth superpositions (runtime/growth_double.hpp). Compiled into
// libpunchline and pasted into exported C++ headers. Standard C++17 only.
// Include guard, not #pragma once: the text is also pasted into exported headers, and two of
// them in one program must share one copy.
#ifndef PUNCHLINE_RUNTIME_GAUSS_LEGENDRE
#define PUNCHLINE_RUNTIME_GAUSS_LEGENDRE

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace punchline_runtime {

struct QuadratureRule {
    std::vector<double> nodes, weights;
};

// Newton's iteration on P_n from Tricomi's first guesses.
inline QuadratureRule gauss_legendre_rule(int n) {
    QuadratureRule r;
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < n; ++i) {
        double x = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            const double step = p1 / dp;
            x -= step;
            if (std::abs(step) < 1e-16) break;
        }
        r.nodes.push_back((1 - x) / 2);
        r.weights.push_back(1 / ((1 - x * x) * dp * dp));  // 2/((1-x^2) P'^2), halved for [0, 1]
    }
    return r;
}

// the nodes of each panel of graded_integral: an integrand that takes arrays gets this many at once
constexpr size_t panel_nodes = 16;

// The two rules in use, each built once (function-local statics: thread-safe, no lock after).
inline const QuadratureRule& gauss_legendre16() {
    static const QuadratureRule r = gauss_legendre_rule(int(panel_nodes));
    return r;
}
inline const QuadratureRule& gauss_legendre4() {
    static const QuadratureRule r = gauss_legendre_rule(4);
    return r;
}
inline const QuadratureRule& gauss_legendre24() {
    static const QuadratureRule r = gauss_legendre_rule(24);
    return r;
}

// Sums of several integrands over the same nodes (values of type T: double or std::complex<double>),
// for graded_integral: one evaluation a node serves all N (a separation line's points, phi and phi').
template <class T, size_t N>
struct Sums {
    T v[N] = {};
    Sums() = default;
    Sums(double c) {  // NOLINT: graded_integral starts its sums from 0
        for (T& x : v) x = c;
    }
    Sums& operator+=(const Sums& o) {
        for (size_t k = 0; k < N; ++k) v[k] += o.v[k];
        return *this;
    }
    friend Sums operator*(double w, Sums s) {
        for (T& x : s.v) x *= w;
        return s;
    }
    friend Sums operator*(Sums s, double w) { return w * s; }
    friend Sums operator+(Sums s, const Sums& o) { return s += o; }
    friend Sums operator-(Sums s, const Sums& o) { return s += -1.0 * o; }
};

// The panels of graded_integral(from, to, dist) below, oriented, appended in the order it sums them.
inline void graded_panels(double from, double to, double dist, std::vector<std::pair<double, double>>& out) {
    double len = to - from;  // signed length from `to` back to the current start
    for (int level = 0; level < 2000 && len != 0; ++level) {
        const double next = std::abs(len) > dist / 4 ? len / 2 : 0;
        out.push_back({to - len, to - next});
        len = next;
    }
}

// f's 16-point Gauss-Legendre sums over the panels (lo, hi), oriented, each times hi - lo. An f
// that takes arrays gets the nodes of `batch` / 16 panels in one call (its buffers' size: 16 by
// default, a march's line of nodes where its integrand takes one).
template <class T, size_t batch = panel_nodes, class F>
std::vector<T> panel_sums(const F& f, const std::vector<std::pair<double, double>>& panels) {
    const QuadratureRule& g = gauss_legendre16();
    std::vector<T> sums(panels.size(), T(0));
    if constexpr (std::is_invocable_v<const F&, const double*, T*, size_t>) {
        constexpr size_t n = panel_nodes, per_call = batch / n > 0 ? batch / n : 1;
        // zeroed: GCC 12 cannot see the loop below fill t and warns at f's call (-Wmaybe-uninitialized,
        // an error where exported headers build with -Werror)
        double t[per_call * n] = {};
        T v[per_call * n];
        for (size_t first = 0; first < panels.size(); first += per_call) {
            const size_t m = std::min(per_call, panels.size() - first);
            for (size_t i = 0; i < m; ++i)
                for (size_t k = 0; k < n; ++k) {
                    const auto [lo, hi] = panels[first + i];
                    t[i * n + k] = lo + (hi - lo) * g.nodes[k];
                }
            f(static_cast<const double*>(t), v, m * n);
            for (size_t i = 0; i < m; ++i) {
                T sum = 0;
                for (size_t k = 0; k < n; ++k) sum += g.weights[k] * v[i * n + k];
                sums[first + i] = sum * (panels[first + i].second - panels[first + i].first);
            }
        }
    } else {
        for (size_t i = 0; i < panels.size(); ++i) {
            const auto [lo, hi] = panels[i];
            T sum = 0;
            for (size_t k = 0; k < g.nodes.size(); ++k) sum += g.weights[k] * f(lo + (hi - lo) * g.nodes[k]);
            sums[i] = sum * (hi - lo);
        }
    }
    return sums;
}

// int f over [from, to] (either order: the sign follows) for an f that is nearly singular at a
// point `dist` away from `to`: composite 16-point Gauss-Legendre on intervals halving towards
// `to` (each as long as its distance to `to`, so the singular point lies at least two
// half-lengths away and the rule converges to rounding), down to a quarter of `dist`, then one
// interval to `to`.
template <class T, size_t batch = panel_nodes, class F>
T graded_integral(const F& f, double from, double to, double dist) {
    std::vector<std::pair<double, double>> panels;
    graded_panels(from, to, dist, panels);
    T total = 0;
    for (const T& s : panel_sums<T, batch>(f, panels)) total += s;
    return total;
}

// int f over [lo, hi] for an f nearly singular at points (t, dist) (a branch point `dist` off the
// real axis at t, or dist 0: an integrable singularity of f or of a derivative at t): split at
// the points and half way between, each piece graded towards its point. Every piece's panels go
// to f together (`batch`: as graded_integral's).
template <class T, size_t batch = panel_nodes, class F>
T graded_integral_over(const F& f, double lo, double hi, std::vector<std::pair<double, double>> points) {
    // a singular point on the axis (dist 0) is graded to 1e-15 of the interval; one off it to its
    // own distance, however small against the interval (a far piece of a march outside the
    // contact spans decades: floored, its panels would stop decades short of its near end)
    const double floor = 1e-15 * (hi - lo);
    for (auto& p : points) p = {std::clamp(p.first, lo, hi), p.second > 0 ? p.second : floor};
    points.push_back({lo, HUGE_VAL});
    points.push_back({hi, HUGE_VAL});
    std::sort(points.begin(), points.end());
    std::vector<std::pair<double, double>> merged;  // one entry per point, its smallest distance
    for (const auto& p : points) {
        if (!merged.empty() && merged.back().first == p.first)
            merged.back().second = std::min(merged.back().second, p.second);
        else merged.push_back(p);
    }
    // each piece from its middle to both ends: the panels towards q, then those towards p
    std::vector<std::pair<double, double>> panels;
    std::vector<size_t> bounds = {0};  // where each half's panels start
    for (size_t i = 0; i + 1 < merged.size(); ++i) {
        const auto [p, dp] = merged[i];
        const auto [q, dq] = merged[i + 1];
        if (!(q > p)) continue;
        const double m = (p + q) / 2;
        graded_panels(m, q, dq, panels), bounds.push_back(panels.size());
        graded_panels(m, p, dp, panels), bounds.push_back(panels.size());
    }
    const std::vector<T> sums = panel_sums<T, batch>(f, panels);
    T total = 0;
    for (size_t h = 0; h + 2 < bounds.size(); h += 2) {  // piece h / 2: its halves
        T towards_q = 0, towards_p = 0;
        for (size_t k = bounds[h]; k < bounds[h + 1]; ++k) towards_q += sums[k];
        for (size_t k = bounds[h + 1]; k < bounds[h + 2]; ++k) towards_p += sums[k];
        total += towards_q - towards_p;
    }
    return total;
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_GAUSS_LEGENDRE
