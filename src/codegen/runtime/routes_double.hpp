// The routes of a line of pressures, written once for the compiled back end and exported C++
// headers (which paste this text): which points take the closed form (in blocks of SIMD lanes),
// which the growth superposition, which are outside the contact, and which the owner's own
// routes (the compiled back end's exact fallback and edge factors).
// Needs runtime/growth_double.hpp included (or pasted) before it.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_ROUTES
#define PUNCHLINE_RUNTIME_ROUTES

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

namespace punchline_runtime {

// A line of pressures at one contact length: the contact is x0 < x < x0 + a (punch frame).
struct PressureLine {
    double a = 0, x0 = 0;
    const Growth* growth = nullptr;  // the growth route's record, if the profile has one
    // the owner's own routes are taken within these distances of the edges (0: at the edges only)
    double special_left = 0, special_right = 0;
};

// p(a, x) at n points x: positions within 64 ulps of a at an edge are put on it; outside the
// contact 0; then the owner's `special(x, xi)` (an optional value: nullopt where it has no route
// of its own) for points within its distances of an edge and at the edges; within near_edge a of
// a smooth edge that moves with the growth, or anywhere in a short growth, the growth
// superposition with `density` (growth_double.hpp); elsewhere the closed form: `block(xi, out, m)`
// over chunks of points, NaN where a real function left its domain, `point(xi)` there.
template <class Block, class Point, class Special, class Density>
void pressure_line(const PressureLine& L, const Block& block, const Point& point, const Special& special,
                   const Density& density, const double* xs, double* out, size_t n) {
    const double a = L.a, x0 = L.x0, tol = 64 * std::numeric_limits<double>::epsilon() * a;
    const Growth* g = L.growth;
    // every route but the closed form is within these of an edge (or, in a short growth, anywhere):
    // points strictly inside [lo, hi] take the closed form without further tests
    const double margin_l = std::max({tol, L.special_left, g && g->moving_left() ? near_edge * a : 0.0});
    const double margin_r = std::max({tol, L.special_right, g && g->moving_right() ? near_edge * a : 0.0});
    const bool plain_inside = !(g && g->short_growth(a));
    const double lo = x0 + 2 * margin_l, hi = x0 + a - 2 * margin_r;  // 2x: the rounding of x - x0
    auto route = [&](double x) -> std::optional<double> {  // nullopt: the closed form at x - x0
        double xi = x - x0;
        if (std::abs(xi) <= tol) xi = 0;
        if (std::abs(xi - a) <= tol) xi = a;
        if (xi < 0 || xi > a) return 0.0;
        if (xi <= L.special_left || xi >= a - L.special_right)
            if (const std::optional<double> v = special(x, xi)) return v;
        // the distances to the edges from punch-frame positions (a - xi would round twice)
        const double dl = x - x0, dr = (x0 + a) - x;
        if (g && (g->near_moving_edge(a, dl, dr) || g->short_growth(a))) return pressure_by_growth(density, *g, a, dl, dr);
        return std::nullopt;
    };
    auto closed = [&](const double* xi, double* v, size_t m) {
        if (m == 1) {  // a single point: the point kernel, whose set-up is not separate
            v[0] = point(xi[0]);
            return;
        }
        block(xi, v, m);
        for (size_t j = 0; j < m; ++j)
            if (std::isnan(v[j])) v[j] = point(xi[j]);
    };
    constexpr size_t chunk = 4096;  // the block's set-up once per chunk: 96 KiB of stack
    double local[chunk], value[chunk];
    size_t index[chunk];
    for (size_t from = 0; from < n; from += chunk) {
        const size_t len = std::min(chunk, n - from);
        bool inside = plain_inside;
        for (size_t j = 0; j < len; ++j) {
            const double x = xs[from + j];
            local[j] = x - x0;
            inside &= x > lo && x < hi;
        }
        if (inside) {  // the common case: the whole chunk in one block call
            closed(local, out + from, len);
            continue;
        }
        size_t m = 0;  // the closed-form points, gathered at the front of local (m <= j)
        for (size_t j = 0; j < len; ++j) {
            if (const std::optional<double> v = route(xs[from + j])) out[from + j] = *v;
            else local[m] = local[j], index[m++] = from + j;
        }
        if (m == 0) continue;
        closed(local, value, m);
        for (size_t j = 0; j < m; ++j) out[index[j]] = value[j];
    }
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_ROUTES
