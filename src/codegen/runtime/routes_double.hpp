// The routes of a line of pressures and of potentials, written once for the compiled back end and
// exported C++ headers (which paste this text): which points take the closed form (in blocks of
// SIMD lanes), which the growth superposition, which are outside the contact, and which the
// owner's own routes (the compiled back end's exact fallback and edge factors).
// Needs runtime/simd_double.hpp and runtime/growth_double.hpp included (or pasted) before it, and
// runtime/stresses.hpp for the stresses' line.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_ROUTES
#define PUNCHLINE_RUNTIME_ROUTES

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <optional>

namespace punchline_runtime {

// A stack buffer of N values left uninitialised: an array of std::complex<double> is zeroed each
// time it comes into scope (its default constructor), which costs more than a line of a few points
// (an optimiser's, one at a time). Each element is assigned before it is read.
template <class T, size_t N>
struct Uninitialised {
    union {
        T v[N];
    };
    Uninitialised() {}   // NOLINT: no initialisation is the point
    ~Uninitialised() {}  // T is trivially destructible
    operator T*() { return v; }
};

// A real field at m local points: `block(xi, out, m)` (a real block kernel: NaN where a real
// function left its domain), `point(xi)` (the point kernel, complex arithmetic) there. A single
// point is a block too (one padded vector of lanes): a point's value is then the same bits in a
// block of any size and at any place in it.
template <class Block, class Point>
void real_block(const Block& block, const Point& point, const double* xi, double* v, size_t m,
                const LaneLoops& loops = {}) {
    block(xi, v, m);
    if (!loops.any_nan(v, long(m))) return;  // looked for in SIMD lanes first: the point kernel is rare
    for (size_t j = 0; j < m; ++j)
        if (std::isnan(v[j])) v[j] = point(xi[j]);
}

// A line of pressures at one contact length: the contact is x0 < x < x0 + a (punch frame).
struct PressureLine {
    double a = 0, x0 = 0;
    const Growth* growth = nullptr;  // the growth route's record, if the profile has one
    // the owner's own routes are taken within these distances of the edges (0: at the edges only)
    double special_left = 0, special_right = 0;
    LaneLoops loops;
    // The points are a quadrature's nodes (the force left of each point): next to a smooth edge
    // the closed form too. It loses about sqrt(a / d) of the scale's digits at a distance d, which
    // integrates to about 2 eps a of the integral; a short growth keeps its route.
    bool nodes = false;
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
    const bool edge_growth = g && !L.nodes;  // the growth route next to a moving smooth edge
    const double margin_l = std::max({tol, L.special_left, edge_growth && g->moving_left() ? near_edge * a : 0.0});
    const double margin_r = std::max({tol, L.special_right, edge_growth && g->moving_right() ? near_edge * a : 0.0});
    const bool plain_inside = !(g && g->short_growth(a));
    const double lo = x0 + 2 * margin_l, hi = x0 + a - 2 * margin_r;  // 2x: the rounding of x - x0
    auto route = [&](double x) -> std::optional<double> {             // nullopt: the closed form at x - x0
        double xi = x - x0;
        if (std::abs(xi) <= tol) xi = 0;
        if (std::abs(xi - a) <= tol) xi = a;
        if (xi < 0 || xi > a) return 0.0;
        if (xi <= L.special_left || xi >= a - L.special_right)
            if (const std::optional<double> v = special(x, xi)) return v;
        // the distances to the edges from punch-frame positions (a - xi would round twice)
        const double dl = x - x0, dr = (x0 + a) - x;
        if (g && ((edge_growth && g->near_moving_edge(a, dl, dr)) || g->short_growth(a)))
            return pressure_by_growth(density, *g, a, dl, dr);
        return std::nullopt;
    };
    auto closed = [&](const double* xi, double* v, size_t m) { real_block(block, point, xi, v, m, L.loops); };
    constexpr size_t chunk = 4096;  // the block's set-up once per chunk: 96 KiB of stack
    double local[chunk], value[chunk];
    size_t index[chunk];
    for (size_t from = 0; from < n; from += chunk) {
        const size_t len = std::min(chunk, n - from);
        // in SIMD lanes, at the kernels' width where the owner passes a kernel module's loops; NaN
        // is outside
        const bool outside = L.loops.shift_outside(xs + from, x0, lo, hi, local, long(len));
        if (plain_inside && !outside) {  // the common case: the whole chunk in one block call
            closed(local, out + from, len);
            continue;
        }
        size_t m = 0;  // the closed-form points, gathered at the front of local (m <= j)
        for (size_t j = 0; j < len; ++j) {
            const double x = xs[from + j], xi = local[j];
            // route()'s answers where it is plain: the closed form well inside, 0 well outside
            // (neither within tol of an edge; NaN takes route())
            if (plain_inside && x > lo && x < hi) {
                local[m] = xi, index[m++] = from + j;
            } else if (xi < -tol || xi > a + tol) {
                out[from + j] = 0;
            } else if (const std::optional<double> v = route(x)) {
                out[from + j] = *v;
            } else {
                local[m] = xi, index[m++] = from + j;
            }
        }
        if (m == 0) continue;
        closed(local, value, m);
        for (size_t j = 0; j < m; ++j) out[index[j]] = value[j];
    }
}

// The potentials' kernels (kernel_generator.hpp's signatures), null where not generated: blocks
// of phi and phi' together, of each, and the point kernels; `inputs` are the kernels' P at a.
using PotentialBlock = void (*)(const double*, double, const double*, const double*, double*, long);
using PotentialPoint = void (*)(const double*, double, double, double, double*);
using FrameKernel = double (*)(const double*, double);
struct PotentialKernels {
    const double* inputs = nullptr;
    FrameKernel frame = nullptr;
    PotentialBlock both = nullptr, value = nullptr, derivative = nullptr;
    PotentialPoint value_point = nullptr, derivative_point = nullptr;
};

constexpr size_t potential_chunk = 1024;  // points per block call: the set-up once per chunk

// The closed forms at m local points (w - x0): both potentials in one block where both are wanted,
// each in its own otherwise; one point by the point kernel (its set-up is not separate).
inline void closed_potentials(const PotentialKernels& k, double a, const double* re, const double* im, size_t m,
                              std::complex<double>* phi, std::complex<double>* dphi) {
    double value[4 * potential_chunk];
    const long len = static_cast<long>(m);
    if (phi && dphi && k.both && m > 1) {
        k.both(k.inputs, a, re, im, value, len);
        for (size_t j = 0; j < m; ++j)
            phi[j] = {value[4 * j], value[4 * j + 1]}, dphi[j] = {value[4 * j + 2], value[4 * j + 3]};
        return;
    }
    for (const bool derivative : {false, true}) {
        std::complex<double>* out = derivative ? dphi : phi;
        if (!out) continue;
        const PotentialBlock block = m > 1 ? (derivative ? k.derivative : k.value) : nullptr;
        if (block) block(k.inputs, a, re, im, value, len);
        const PotentialPoint point = derivative ? k.derivative_point : k.value_point;
        for (size_t j = 0; j < m; ++j) {
            if (!block) point(k.inputs, a, re[j], im[j], value + 2 * j);
            out[j] = {value[2 * j], value[2 * j + 1]};
        }
    }
}

// phi(a, w) and phi'(a, w) at n points w (either output may be null: not wanted) of one contact
// length, frame x0: first the owner's `special(w, derivative)` (an optional value: nullopt where
// it has no route of its own; the compiled back end's exact fallback), then within near_edge a of
// a smooth edge that moves with the growth, or anywhere in a short growth, the growth
// superposition (its closed part from the point kernels at the shorter contact length), elsewhere
// the closed forms in blocks over chunks of points.
struct PotentialLine {
    double a = 0, x0 = 0;
    const Growth* growth = nullptr;
    // The points are a quadrature's nodes (the displacement march): next to a smooth edge the
    // closed forms too. Their cancellation there, about eps a / d of the field at a distance d,
    // integrates to about eps a ln(a / d) of the integral; the growth route stays for a short
    // growth, where the closed forms cancel everywhere.
    bool nodes = false;
};

template <class Special, class Density>
void potentials_line(const PotentialLine& L, const PotentialKernels& k, const Special& special, const Density& density,
                     const std::complex<double>* ws, std::complex<double>* phi, std::complex<double>* dphi, size_t n) {
    using cd = std::complex<double>;
    constexpr size_t chunk = potential_chunk;  // 64 KiB of stack
    double re[chunk], im[chunk];
    Uninitialised<cd, chunk> p_buffer, dp_buffer;
    cd *const p = p_buffer, *const dp = dp_buffer;
    size_t index[chunk], m = 0;
    double scale[chunk];      // |u1 / u| of a point taken far_field a out instead (1 elsewhere)
    bool far_points = false;  // whether this chunk has any
    const double far = far_field * L.a;
    auto flush = [&] {
        if (m == 0) return;
        closed_potentials(k, L.a, re, im, m, phi ? p : nullptr, dphi ? dp : nullptr);
        for (size_t j = 0; far_points && j < m; ++j) {
            if (phi) p[j] *= scale[j];
            if (dphi) dp[j] *= scale[j] * scale[j];
        }
        for (size_t j = 0; j < m; ++j) {
            if (phi) phi[index[j]] = p[j];
            if (dphi) dphi[index[j]] = dp[j];
        }
        m = 0, far_points = false;
    };
    for (size_t i = 0; i < n; ++i) {
        const cd w = ws[i];
        const std::optional<cd> s0 = special(w, false);
        if (s0) {
            if (phi) phi[i] = *s0;
            if (dphi) dphi[i] = *special(w, true);
            continue;
        }
        if (L.growth && (L.nodes ? L.growth->short_growth(L.a) : potential_takes_growth(*L.growth, L.a, L.x0, w))) {
            auto closed = [&](double a1, cd v, bool derivative) {  // the growth's profiles keep their parameters
                double o[2];
                const cd u = v - k.frame(k.inputs, a1);
                (derivative ? k.derivative_point : k.value_point)(k.inputs, a1, u.real(), u.imag(), o);
                return cd(o[0], o[1]);
            };
            const PotentialPair v =
                *potentials_by_growth(density, closed, *L.growth, L.a, L.x0, w, phi != nullptr, dphi != nullptr);
            if (phi) phi[i] = v.v[0];
            if (dphi) dphi[i] = v.v[1];
            continue;
        }
        // far out phi = C / u (1 + O(a / u)) with u = w - x0: phi(u1) u1 / u at u1 = u far / |u| leaves
        // a relative error of about 1 / far_field, phi' likewise with the square (a norm that overflows
        // is far)
        const cd u(w.real() - L.x0, w.imag());
        scale[m] = 1;
        if (std::norm(u) > far * far) scale[m] = far / std::abs(u), far_points = true;
        re[m] = u.real() * scale[m];
        im[m] = u.imag() * scale[m];
        index[m++] = i;
        if (m == chunk) flush();
    }
    flush();
}

#ifdef PUNCHLINE_RUNTIME_STRESSES
// The stresses at n points x + i z (out[4i .. 4i + 3]) under a memory (coulomb.hpp): phi and phi' at
// a and at each of the memory's widths with a contact from `potentials(len, w, phi, dphi, m)`, a
// chunk of points at a time, combined into the total potential as runtime/coulomb.hpp's
// total_potential, then stresses_from_potentials. Phibar comes from the symmetry of real densities,
// phi(conj w) = -conj(phi(w)), which makes it the total potential of -phi with the coefficients
// negated (no evaluation at conj w; the exact mechanics evaluate it there, a check of the symmetry).
// `contact(len)`: a contact of that length exists.
template <class Potentials, class Contact>
void stress_line(const Potentials& potentials, const Contact& contact, double a, const Memory<double>& mem,
                 const double* x, const double* z, size_t n, double nu, bool plane_strain, double* out) {
    using cd = std::complex<double>;
    const cd i(0, 1);
    constexpr size_t chunk = potential_chunk;
    const size_t widths = mem.pieces + 1;
    Uninitialised<cd, chunk> buffers[3];
    Uninitialised<cd, 4 * chunk> two;
    cd *const w = buffers[0], *const phi = buffers[1], *const dphi = buffers[2];
    // phi, phi' at width j: at[(2 j) chunk ..], at[(2 j + 1) chunk ..]; the buffers hold two widths
    // (monotonic loading: no allocation for a point's stresses), a longer memory allocates
    std::vector<cd> more(widths > 2 ? 2 * widths * chunk : 0);
    cd* const at = widths > 2 ? more.data() : static_cast<cd*>(two);
    char has_two[2];  // whether width j's potentials are needed: on the stack for two widths, too
    std::vector<char> has_more(widths > 2 ? widths : 0);
    char* const has = widths > 2 ? has_more.data() : has_two;
    for (size_t j = 0; j < widths; ++j)  // the widest folded into phi(a)'s factor when it is a
        has[j] = mem.loaded() && !(j == mem.pieces && mem.width[j] == a) && contact(mem.width[j]);
    for (size_t start = 0; start < n; start += chunk) {
        const size_t m = std::min(chunk, n - start);
        for (size_t j = 0; j < m; ++j) w[j] = cd(x[start + j], z[start + j]);
        potentials(a, static_cast<const cd*>(w), phi, dphi, m);
        for (size_t j = 0; j < widths; ++j)
            if (has[j])
                potentials(mem.width[j], static_cast<const cd*>(w), &at[2 * j * chunk], &at[(2 * j + 1) * chunk], m);
        for (size_t k = 0; k < m; ++k) {
            auto one = [&](size_t d) { return [&, d](size_t j) { return at[(2 * j + d) * chunk + k]; }; };
            auto with = [&](size_t j) { return bool(has[j]); };
            const cd p = total_potential(phi[k], a, mem, one(0), with, i);
            const cd dp = total_potential(dphi[k], a, mem, one(1), with, i);
            const cd pbar = total_potential(phi[k], a, mem, one(0), with, i, -1);
            stresses_from_potentials(w[k], p, dp, pbar, nu, plane_strain, i, out + 4 * (start + k));
        }
    }
}

// The same after monotonic loading to stick length a* (`stick`: a* has a contact) with friction f.
template <class Potentials>
void stress_line(const Potentials& potentials, double a, double astar, double f, bool stick, const double* x,
                 const double* z, size_t n, double nu, bool plane_strain, double* out) {
    const double width[2] = {astar, a}, g[1] = {f};
    stress_line(
        potentials, [&](double len) { return len == a || stick; }, a, Memory<double>{width, g, 1}, x, z, n, nu,
        plane_strain, out);
}
#endif

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_ROUTES
