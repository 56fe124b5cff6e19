// The surface mechanics on the double-precision fields (generalized Coulomb law, tangential force,
// surface displacements), written once for the compiled back end and exported C++ headers (which
// paste this text). Each function takes the owner's fields as a `Fields` object with these members:
//   double frame_x0(double a)                       the left contact edge (punch frame)
//   void pressure_line(double a, const double* x, double* out, size_t n)   p(a, x), 0 outside
//   void pressure_nodes(double a, const double* x, double* out, size_t n)  the same at a quadrature's
//                                                   nodes (PressureLine::nodes)
//   double force(double a)                          P(a)
//   std::pair<double, double> edge_factors(double a)        K0(a), Ka(a)
//   void potentials(double a, const std::complex<double>* w, std::complex<double>* phi, size_t n)
//   void potential_nodes(double a, const std::complex<double>* w, std::complex<double>* phi, size_t n)
//                                                   the same at a quadrature's nodes (PotentialLine::nodes)
//   void gap_line(double a, const double* xi, double* out, size_t n)   the gap at local positions x - x0
//   std::vector<double> pressure_kinks(double a)    local positions in (0, a) where p has kinks
//   bool has_contact(double len)                    a contact of this length exists
//   const Growth* growth()                          the growth route's record, or null
//   double density(double sigma); void density(const double* sigma, double* out, size_t n)
//                                                   p'(origin + sigma) for the growth routes
//   double compliance()                             A = 2 (1 - nu^2) / E of the pair
//   bool left_square(), right_square()              the profile's edges
// The exact back end's ExactMechanics computes the same fields at any precision; the tests hold
// the two together.
// Needs runtime/simd_double.hpp, runtime/gauss_legendre.hpp, runtime/growth_double.hpp,
// runtime/panels_double.hpp, runtime/march.hpp and runtime/coulomb.hpp included (or pasted) before it.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_MECHANICS
#define PUNCHLINE_RUNTIME_MECHANICS

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace punchline_runtime {

// a* this close to a (relative): p(a) - p(a*) and P(a) - P(a*) cancel, and the growth from a* to a
// is integrated instead
constexpr double near_stick = 0.05;

template <class Fields>
bool stick_near_contact(Fields& F, double a, double astar) {
    return astar > 0 && astar < a && F.growth() && a - astar < near_stick * a;
}

// Q = f (P(a) - P(a*)); within near_stick of a* = a the growth from a* to a, integrated directly.
template <class Fields>
double tforce(Fields& F, double a, double astar, double f) {
    if (stick_near_contact(F, a, astar))
        return f * force_growth_between([&](double sigma) { return F.density(sigma); }, *F.growth(), astar, a);
    return f * (F.force(a) - (F.has_contact(astar) ? F.force(astar) : 0.0));
}

// Q = sum_k g_k (P(w_k+1) - P(w_k)) under a memory (coulomb.hpp), each piece as above.
template <class Fields>
double tforce(Fields& F, const Memory<double>& m) {
    double q = 0;
    for (size_t k = m.pieces; k-- > 0;) q += tforce(F, m.width[k + 1], m.width[k], m.g[k]);
    return q;
}

// q = f (p(a) - p(a*)) from both pressures at x, with the signs of the square-root singularities at
// square edges: both infinite, the sign of f (K(a) - K(a*)) at the nearer edge.
template <class Fields>
double coulomb_traction(Fields& F, double a, double astar, double f, double x, double p, double pstar) {
    if (std::isinf(p) && std::isinf(pstar)) {
        if (f == 0) return 0;
        const double x0 = F.frame_x0(a);
        const auto k = F.edge_factors(a), ks = F.edge_factors(astar);
        const double dk = std::abs(x - x0) < std::abs(x - (x0 + a)) ? k.first - ks.first : k.second - ks.second;
        return dk > 0 ? HUGE_VAL : dk < 0 ? -HUGE_VAL : NAN;
    }
    if (std::isinf(p) || std::isinf(pstar)) return f == 0 ? 0.0 : std::isinf(p) ? HUGE_VAL : -HUGE_VAL;
    return f * (p - pstar);
}

// In the stick zone of a* within near_stick of a: p(a) - p(a*) is the growth from a* to a, the flat
// punches of widths a - tau (0 < tau < a - a*) integrated directly. nullopt in the slip zone
// (where p(a*) = 0 and the closed form has nothing to cancel).
template <class Fields>
std::optional<double> traction_by_growth(Fields& F, double a, double astar, double f, double x) {
    const Growth& g = *F.growth();
    const double beta = g.beta, x0 = F.frame_x0(a), x0s = F.frame_x0(astar);
    if (!(x > x0s && x < x0s + astar)) return std::nullopt;
    const double span = a - astar, dl = x - x0, dr = (x0 + a) - x, from_origin = a - g.origin();
    // flat punch of width s = a - tau: distances dl + beta tau, dr - (1 + beta) tau
    auto integrand = [&](double tau) {
        const double pi = 3.14159265358979323846;
        return F.density(from_origin - tau) / (pi * std::sqrt((dl + beta * tau) * (dr - (1 + beta) * tau)));
    };
    // the nearer edge of the stick zone: where a distance vanishes beyond tau = span
    double dist = HUGE_VAL;
    if (beta < 0) dist = std::min(dist, dl / -beta - span);
    if (beta > -1) dist = std::min(dist, dr / (1 + beta) - span);
    std::vector<std::pair<double, double>> points = {{span, std::max(dist, 0.0)}};
    for (const double b : g.breaks)  // p'(s) is not smooth where a term switches on (or just below a*)
        if (b < a) points.push_back({from_origin - (b - g.origin()), std::max(astar - b, 0.0)});
    return f * graded_integral_over<double>(integrand, 0, span, points);
}

// q(x) = f (p(a, x) - p(a*, x)) at n points by the generalized Coulomb law (f = 0 or no stick zone:
// f p(a, x)), both pressures by the owner's lines a chunk at a time; the law by `loops` (a kernel
// module's copy at its SIMD set, or this code's).
template <class Fields>
void traction_line(Fields& F, double a, double astar, double f, const double* xs, double* out, size_t n,
                   const LaneLoops& loops = {}) {
    constexpr size_t chunk = 2048;
    double p[chunk], ps[chunk];
    const bool stick = F.has_contact(astar);
    const bool near_a = stick_near_contact(F, a, astar);  // the line's condition, not the point's
    for (size_t start = 0; start < n; start += chunk) {
        const size_t m = std::min(chunk, n - start);
        F.pressure_line(a, xs + start, p, m);
        if (stick) F.pressure_line(astar, xs + start, ps, m);
        // Coulomb's law in SIMD lanes; square edges (p infinite) and the growth route after
        const bool edge = loops.coulomb_difference(p, stick ? ps : nullptr, f, out + start, long(m));
        for (size_t j = 0; (edge || near_a) && j < m; ++j) {
            const double x = xs[start + j], pa = p[j], pb = stick ? ps[j] : 0.0;
            if (near_a)
                if (const auto q = traction_by_growth(F, a, astar, f, x)) {
                    out[start + j] = *q;
                    continue;
                }
            if (std::isinf(pa) || std::isinf(pb)) out[start + j] = coulomb_traction(F, a, astar, f, x, pa, pb);
        }
    }
}

// q under a memory (coulomb.hpp) at n points: its pieces' tractions g_k (p(w_k+1) - p(w_k)), each
// as above (a piece within near_stick by the growth between its widths), summed. Where square edges
// make pieces infinite, the sign of sum_j omega_j K_j over the widths with an edge at the point.
template <class Fields>
void traction_line(Fields& F, const Memory<double>& mem, const double* xs, double* out, size_t n,
                   const LaneLoops& loops = {}) {
    if (mem.pieces == 0) {
        std::fill(out, out + n, 0.0);
        return;
    }
    size_t k = mem.pieces - 1;
    traction_line(F, mem.width[k + 1], mem.width[k], mem.g[k], xs, out, n, loops);
    if (k == 0) return;
    std::vector<double> piece(n);
    std::vector<char> infinite(n);
    for (size_t j = 0; j < n; ++j) infinite[j] = std::isinf(out[j]);
    while (k-- > 0) {
        traction_line(F, mem.width[k + 1], mem.width[k], mem.g[k], xs, piece.data(), n, loops);
        for (size_t j = 0; j < n; ++j) out[j] += piece[j], infinite[j] |= std::isinf(piece[j]);
    }
    for (size_t j = 0; j < n; ++j) {
        if (!infinite[j]) continue;
        double dk = 0;  // sum_j omega_j K_j at the edge of each width that is singular at x
        double p;
        for (size_t w = 0; w <= mem.pieces; ++w) {
            const double len = mem.width[w];
            if (!F.has_contact(len)) continue;
            F.pressure_line(len, xs + j, &p, 1);
            if (!std::isinf(p)) continue;
            const double x0 = F.frame_x0(len);
            const auto kf = F.edge_factors(len);
            dk += mem.weight(w) * (std::abs(xs[j] - x0) < std::abs(xs[j] - (x0 + len)) ? kf.first : kf.second);
        }
        out[j] = dk > 0 ? HUGE_VAL : dk < 0 ? -HUGE_VAL : NAN;
    }
}

// Nodes a line of a marched integrand takes at most (its callers' buffers).
constexpr size_t march_batch = 256;

// The values v at a quadrature's m nodes `at`, from the closed forms (the fields' *_nodes): a node
// where `failed(v[j])` takes the field's own routes, `full(nodes, out, k)`, instead. Such nodes are
// rare (next to an edge, where a closed form fails outright): the buffers exist only for them.
template <class In, class Out, class Failed, class Full>
void retake_failed_nodes(const In* at, Out* v, size_t m, const Failed& failed, const Full& full) {
    std::vector<size_t> which;
    for (size_t j = 0; j < m; ++j)
        if (failed(v[j])) which.push_back(j);
    if (which.empty()) return;
    std::vector<In> again;
    for (const size_t j : which) again.push_back(at[j]);
    std::vector<Out> fixed(which.size());
    full(again.data(), fixed.data(), which.size());
    for (size_t k = 0; k < which.size(); ++k) v[which[k]] = fixed[k];
}

// The table's values at the points xs[index[k]] - origin (index null: k itself), k < n, into
// out[index[k]], a chunk at a time; the indices of the points no panel holds.
inline std::vector<size_t> tabulated(const AntiderivativeTable& table, const double* xs, const size_t* index, size_t n,
                                     double origin, double* out, const LaneLoops& loops) {
    constexpr size_t chunk = 1024;
    double x[chunk], v[chunk];
    char held[chunk];
    std::vector<size_t> rest;
    for (size_t start = 0; start < n; start += chunk) {
        const size_t m = std::min(chunk, n - start);
        auto at = [&](size_t j) { return index ? index[start + j] : start + j; };
        for (size_t j = 0; j < m; ++j) x[j] = xs[at(j)] - origin;
        table.evaluate(x, m, v, held, loops);
        for (size_t j = 0; j < m; ++j)
            if (held[j]) out[at(j)] = v[j];
            else rest.push_back(at(j));
    }
    return rest;
}

// A march's pieces: I[k] = int f from ends[k - 1] to ends[k] (ends[-1] = start; either direction),
// each by `graded(from, to)`, or, where `smooth(lo, hi)` (the piece is short against its distance
// to every singular point), by one 4-point Gauss panel, the nodes of such pieces given to
// f(nodes, values, m) a batch at a time: a dense line costs 4 nodes a point, not two graded 16-point
// panels, in lines of march_batch nodes, not 16.
template <class F, class Graded, class Smooth>
void march_pieces(const F& f, const Graded& graded, const Smooth& smooth, double start, const double* ends, size_t n,
                  double* I) {
    const QuadratureRule& rule = gauss_legendre4();
    constexpr size_t per_piece = 4, batch = march_batch / per_piece;
    double nodes[march_batch], values[march_batch];
    size_t pending[batch], waiting = 0;
    auto flush = [&] {
        f(static_cast<const double*>(nodes), values, waiting * per_piece);
        for (size_t b = 0; b < waiting; ++b) {
            double v = 0;
            for (size_t k = 0; k < per_piece; ++k) v += rule.weights[k] * values[b * per_piece + k];
            I[pending[b]] *= v;  // its signed length, set when it was queued
        }
        waiting = 0;
    };
    double at = start;
    for (size_t k = 0; k < n; at = ends[k++]) {
        const double to = ends[k];
        I[k] = 0;
        if (to == at) continue;
        if (!smooth(std::min(at, to), std::max(at, to))) {
            I[k] = graded(at, to);
            continue;
        }
        for (size_t j = 0; j < per_piece; ++j) nodes[waiting * per_piece + j] = at + (to - at) * rule.nodes[j];
        I[k] = to - at;
        pending[waiting++] = k;
        if (waiting == batch) flush();
    }
    if (waiting) flush();
}

// The normal surface displacement u(x) of contact length a at each x, relative to the left contact
// edge. Inside the contact it follows the profile (the gap relation u = -(gap(x) - gap(x0))); outside,
// u' = -2A Im phi(t - i0), marched outwards from each edge through the points in order.
template <class Fields>
void displacement_line(Fields& F, double a, const double* xs, size_t n, double* out, const LaneLoops& loops = {}) {
    using cd = std::complex<double>;
    const double x0 = F.frame_x0(a), xl = x0, xr = x0 + a, A = F.compliance();
    double edges[2] = {xl - x0, xr - x0}, gap[2];  // the edges as the points see them
    F.gap_line(a, edges, gap, 2);
    const double zl = gap[0];
    // inside: the gap relation; outside: marched (march.hpp's split, shared with the exact back end)
    const LineSides<double> sides = split_line(xs, n, xl, xr);
    gap_relation(
        xs, n, sides, xl, xr, x0, zl, [&](const double* t, double* o, size_t m) { F.gap_line(a, t, o, m); }, out);
    if (sides.count[0] + sides.count[1] == 0) return;
    constexpr size_t chunk = march_chunk<double>;
    // At a square edge with factor K, u' is +A K / sqrt(d) left of the contact and -A K / sqrt(d)
    // right of it (d: the distance to the edge; the flat punch's arccosh), which is integrated in
    // closed form; the rest is bounded. The singular part is taken at the very distance the kernel
    // sees (the local coordinate t - x0 as the potential kernels get it), so the two cancel to
    // rounding and the quadrature is free of the ~ulp(edge)/d error of a distance formed twice.
    // Only within d < a: farther out u' ~ 1/d, and K / sqrt(d) taken off and added back would
    // cancel to nothing (the march a 1e50 a away lost every digit).
    const auto k = F.edge_factors(a);
    const double kl = F.left_square() ? k.first : 0, kr = F.right_square() ? k.second : 0;
    // nodes within 64 ulps of an edge (where the closed forms lose every digit, and the pressure
    // puts a point on its edge) count 0: their weights are below rounding, the integrand bounded
    const double tol = 64 * std::numeric_limits<double>::epsilon() * a;
    // A panel's nodes: one potential line, the closed forms next to a smooth edge too (their
    // cancellation integrates to rounding); a node where they fail outright (NaN, inf) takes the
    // potentials' own routes (growth, or the owner's fallback).
    auto potentials_at = [&](const double* t, cd* phi, size_t m) {
        cd w[march_batch];
        for (size_t j = 0; j < m; ++j) w[j] = cd(t[j], 0.0);
        F.potential_nodes(a, w, phi, m);
        retake_failed_nodes(
            w, phi, m, [](cd p) { return !std::isfinite(p.imag()); },
            [&](const cd* at, cd* o, size_t k) { F.potentials(a, at, o, k); });
    };
    auto regular = [&](const double* t, double* v, size_t m) {
        cd phi[march_batch];
        potentials_at(t, phi, m);
        for (size_t j = 0; j < m; ++j) {
            const double wl = t[j] - x0;
            v[j] = 0;
            if (std::abs(wl) <= tol || std::abs(wl - a) <= tol) continue;
            v[j] = -2 * A * phi[j].imag();
            if (wl < 0 && -wl < a) v[j] -= A * kl / std::sqrt(-wl);
            if (wl > a && wl - a < a) v[j] += A * kr / std::sqrt(wl - a);
        }
    };
    // march outwards from each edge; the bounded part has a square-root singularity (or one of its
    // derivative) at the edge, graded towards. Next to a smooth edge u' - u'(edge) ~ sqrt(d): panels
    // down to 1e-7 a leave 16-point Gauss 1e-14 of the field there, and no closer; a square edge's
    // regular part is graded to rounding, 1e-15 a (not 1e-15 of a piece, which may span decades)
    const double square = 1e-15 * a, smooth_floor = 4e-7 * a;
    const double floor_l = F.left_square() ? square : smooth_floor, floor_r = F.right_square() ? square : smooth_floor;
    // the potentials are analytic off the contact: a piece's singular point is the nearer edge
    // a side's pieces (march.hpp's march_side): the bounded part by march_pieces, the edge's
    // K / sqrt(d) within d < a in closed form
    auto pieces = [&](bool right_side) {
        const double edge = right_side ? xr : xl, floor = right_side ? floor_r : floor_l;
        const double K = right_side ? kr : kl;
        // (cut where the edge's K / sqrt(d) stops being taken off, d = a: split there, each side
        // graded towards it as towards a point a away from the edge's branch point)
        const double cut = right_side ? xr + a : xl - a;
        return [&, right_side, edge, floor, K, cut](double start, const double* ends, size_t m, double* I) {
            auto graded = [&](double from, double to) {  // towards `from`, each piece knowing its distance
                const std::vector<std::pair<double, double>> at = {{from, std::max(std::abs(from - edge), floor)},
                                                                   {cut, a}};
                return right_side ? graded_integral_over<double, march_batch>(regular, from, to, at)
                                  : -graded_integral_over<double, march_batch>(regular, to, from, at);
            };
            auto smooth = [&](double lo, double hi) {
                return 32 * (hi - lo) <= (right_side ? lo - xr : xl - hi) && !(lo < cut && cut < hi);
            };
            march_pieces(regular, graded, smooth, start, ends, m, I);
            auto root = [&](double x) { return std::sqrt(std::min(right_side ? x - xr : xl - x, a)); };
            for (size_t k = 0; k < m; start = ends[k++]) I[k] -= 2 * A * K * (root(ends[k]) - root(start));
        };
    };
    // a long side: a table of panels (u' = -2A Im phi, from the edge outwards) takes the points it
    // holds, the march the others (left and right: the points it takes, in the line's order)
    auto table = [&](int side, double edge, double dir) -> std::optional<AntiderivativeTable> {
        const double hole = table_hole * a;
        const double reach = sides.reach[side];
        if (sides.count[side] < table_points || !(reach > 2 * hole) || !std::isfinite(reach)) return {};
        const std::vector<double> ends = doubling_ends(edge + dir * hole, dir, reach, hole);
        double probe[2] = {ends.front(), ends.back()}, at[2];
        displacement_line(F, a, probe, 2, at);  // a short line: marched
        auto slope = [&](const double* t, double* v, size_t m) {
            cd phi[march_batch];
            potentials_at(t, phi, m);
            for (size_t j = 0; j < m; ++j) v[j] = -2 * A * phi[j].imag();
        };
        std::vector<AntiderivativePanel> panels;
        if (!chain_panels(slope, ends, dir > 0, dir > 0 ? at[0] : at[1], panels).meets(dir > 0 ? at[1] : at[0]))
            return {};
        return AntiderivativeTable(std::move(panels));
    };
    const std::optional<AntiderivativeTable> tables[2] = {table(0, xl, -1.0), table(1, xr, 1.0)};
    std::vector<size_t> left, right;
    auto side_range = [&](int side, size_t from, size_t to, std::vector<size_t>& into) {
        if (!tables[side])
            for (size_t i = from; i < to; ++i) into.push_back(i);
        else
            for (const size_t k : tabulated(*tables[side], xs + from, nullptr, to - from, 0.0, out + from, loops))
                into.push_back(from + k);
    };
    if (sides.ordered) side_range(0, 0, sides.i0, left), side_range(1, sides.i1, n, right);
    for (size_t start = 0; !sides.ordered && start < n; start += chunk) {
        size_t held[2][chunk], count_held[2] = {0, 0};
        for (size_t i = start; i < std::min(n, start + chunk); ++i) {
            const int side = xs[i] < xl ? 0 : xs[i] > xr ? 1 : -1;
            if (side < 0) continue;
            if (tables[side]) held[side][count_held[side]++] = i;
            else (side ? right : left).push_back(i);
        }
        for (int side = 0; side < 2; ++side) {
            if (!count_held[side]) continue;
            const std::vector<size_t> rest =
                tabulated(*tables[side], xs, held[side], count_held[side], 0.0, out, loops);
            std::vector<size_t>& to = side ? right : left;
            to.insert(to.end(), rest.begin(), rest.end());
        }
    }
    march_side(xs, right, true, xr, -(gap[1] - zl), pieces(true), out);
    march_side(xs, left, false, xl, 0.0, pieces(false), out);
}

// p at a quadrature's m nodes x: the closed form next to a smooth edge too, a node where it is not
// finite (as at a square edge) by the pressure's own routes
template <class Fields>
void pressure_at_nodes(Fields& F, double len, const double* x, double* v, size_t m) {
    F.pressure_nodes(len, x, v, m);
    retake_failed_nodes(
        x, v, m, [](double p) { return !std::isfinite(p); },
        [&](const double* at, double* o, size_t k) { F.pressure_line(len, at, o, k); });
}

// F(len, x) = int_xL^x p(len, t) dt, the force left of each x, marched through the points in order
// (compensated sums), a piece from each point to the next (from the local position `from` on:
// then the force between it and x, 0 for x left of it). A piece short against its distance to
// the singular points (both ends, the kinks, the centre) is one 4-point Gauss panel in x, its nodes
// shared with other such pieces (theory.md §9); the others are taken in theta,
// xi = len sin^2(theta/2), where the edges' inverse square roots (and square roots) become smooth,
// graded towards the kinks, where p has (x - b) log|x - b| terms, and towards both ends, where p
// may have x log x terms (a power law's at a square edge). There, at a square edge with factor K,
// the part K / sqrt(d) is integrated in closed form, taken at the very distance d the pressure's
// kernel sees at each node, so the two cancel to rounding: near an edge a node's position is known
// to ulp(x0)/d, which p ~ K / sqrt(d) would feel. No buffer grows with the line; a line not in
// order is sorted (by index) first.
template <class Fields>
void force_march(Fields& F, double len, const double* xs, size_t n, double* out, double from = 0) {
    const double x0 = F.frame_x0(len), pi = 3.14159265358979323846;
    const auto k = F.edge_factors(len);
    const double kl = F.left_square() ? k.first : 0, kr = F.right_square() ? k.second : 0;
    const std::vector<double> kinks = F.pressure_kinks(len);
    auto theta = [&](double xi) { return 2 * std::asin(std::sqrt(std::clamp(xi / len, 0.0, 1.0))); };
    // the integrand's singular points in theta, each with its distance: the kinks, the centre (a
    // sympower's apex), both ends graded down to panels of 1e-3/4 (their nodes stay off the 64 ulps
    // within which the pressure puts a point on its edge)
    std::vector<std::pair<double, double>> singular = {{theta(len / 2), 0.0}, {0.0, 1e-3}, {pi, 1e-3}};
    for (const double b : kinks) singular.push_back({theta(b), 0.0});
    // the integrand at m nodes theta: one pressure line (x = x0 + len sin^2(theta/2), the Jacobian
    // len sin(theta/2) cos(theta/2)), the square edges' K / sqrt(d) taken off
    auto g = [&](const double* th, double* v, size_t m) {
        // x zeroed: GCC 12 cannot see the lane stores fill it and warns at the pressure line's call
        // (-Wmaybe-uninitialized, an error where exported headers build with -Werror)
        double x[march_batch] = {}, jac[march_batch];
        for (long j = 0; j < long(m); j += lanes) {
            const vreal half = 0.5 * vm::load(th, j, long(m)), s = vm::sin(half), c = vm::cos(half);
            vm::store(x, j, long(m), x0 + len * (s * s));
            vm::store(jac, j, long(m), len * (s * c));
        }
        pressure_at_nodes(F, len, x, v, m);
        for (size_t j = 0; j < m; ++j) {
            const double xi = x[j] - x0;  // the local position the pressure line gives its kernel
            if (kl != 0) v[j] -= kl / std::sqrt(xi);
            if (kr != 0) v[j] -= kr / std::sqrt(len - xi);
            v[j] *= jac[j];
        }
    };
    // int_lo^hi of the square edges' K / sqrt(d) (each difference of square roots as a quotient)
    auto edges = [&](double lo, double hi) {
        const double l = kl == 0 ? 0 : 2 * kl * (hi - lo) / (std::sqrt(hi) + std::sqrt(lo));
        return l + (kr == 0 ? 0 : 2 * kr * (hi - lo) / (std::sqrt(len - lo) + std::sqrt(len - hi)));
    };
    // a piece in theta, each singular point at its distance from it, and the edges' part
    auto graded = [&](double from, double to) {
        const double lo = theta(std::min(from, to)), hi = theta(std::max(from, to));
        std::vector<std::pair<double, double>> points;
        for (const auto& [t, d] : singular) {
            const double c = std::clamp(t, lo, hi);
            points.push_back({c, std::max(d, std::abs(t - c))});
        }
        const double v = graded_integral_over<double, march_batch>(g, lo, hi, points) +
                         edges(std::min(from, to), std::max(from, to));
        return to >= from ? v : -v;
    };
    // p itself at m nodes in x: analytic in a disc of 64 half-lengths about a smooth piece
    auto direct = [&](const double* xi, double* v, size_t m) {
        double x[march_batch];
        for (size_t j = 0; j < m; ++j) x[j] = x0 + xi[j];
        pressure_at_nodes(F, len, x, v, m);
    };
    auto smooth = [&](double lo, double hi) {
        double dist = std::min(lo, len - hi);
        for (const double b : kinks) dist = std::min(dist, std::abs(b - std::clamp(b, lo, hi)));
        dist = std::min(dist, std::abs(len / 2 - std::clamp(len / 2, lo, hi)));
        return 32 * (hi - lo) <= dist;
    };
    // the points by position in the contact, each one's piece from the one before (march.hpp's
    // march_through, shared with the exact back end), the pieces a batch at a time
    auto local = [&](size_t i) { return std::min(xs[i] - x0, len); };
    march_through(
        n, in_order(xs, n), local, from,
        [&](double start, const double* ends, size_t m, double* I) {
            march_pieces(direct, graded, smooth, start, ends, m, I);
        },
        out);
}

// The force left of each x (force_march's), a long line's points from a table of panels between
// the pressure's singular points (both ends, the centre, the kinks) and, within table_hole of
// one, by the march from the hole's start. Across a hole inside the contact p is integrated in x
// itself, graded towards its point (p is bounded there, or has a log at a profile's corner); the
// hole at an end is the march's. The total against the closed-form P(len) checks the whole.
template <class Fields>
void cumulative_force(Fields& F, double len, const double* xs, size_t n, double* out, const LaneLoops& loops = {}) {
    if (n < table_points) return force_march(F, len, xs, n, out);
    const double x0 = F.frame_x0(len), hole = table_hole * len;
    std::vector<double> s = {0.0, len / 2, len};  // local positions
    for (const double b : F.pressure_kinks(len))
        if (b > 0 && b < len) s.push_back(b);
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    auto pressure = [&](const double* xi, double* v, size_t m) {
        double x[march_batch];
        for (size_t j = 0; j < m; ++j) x[j] = x0 + xi[j];
        pressure_at_nodes(F, len, x, v, m);
    };
    auto march_from = [&](double from, double to) {
        double x = x0 + to, v;
        force_march(F, len, &x, 1, &v, from);
        return v;
    };
    // the holes: where each starts, F there; chains of panels from each hole's end to the next start
    std::vector<double> start = {0.0}, at_start = {0.0};
    std::vector<AntiderivativePanel> panels;
    double size = 0;
    for (size_t i = 0; i + 1 < s.size(); ++i) {
        const std::vector<double> e = halving_ends(s[i] + hole, s[i + 1] - hole, hole);
        if (e.empty()) continue;
        // from the hole's start: the march from the left end, or graded towards every point inside
        std::vector<std::pair<double, double>> inside;
        for (const double b : s)
            if (b > start.back() && b < e.front()) inside.push_back({b, 0.0});
        const double across =
            start.size() == 1 ? march_from(0, e.front())
                              : graded_integral_over<double, march_batch>(pressure, start.back(), e.front(), inside);
        const ChainEnd end = chain_panels(pressure, e, true, at_start.back() + across, panels);
        start.push_back(e.back()), at_start.push_back(end.value), size = std::max(size, end.size);
    }
    // P's closed form is itself good to some tens of ulps (27 for flat_rounded at a = 12.4); a
    // table gone wrong is off by far more (each panel's own error is bounded by its tail)
    if (!ChainEnd{at_start.back() + march_from(start.back(), len), size}.meets(F.force(len), 512)) {
        panels.clear();
        start = {0.0}, at_start = {0.0};
    }
    const std::vector<size_t> rest = tabulated(AntiderivativeTable(std::move(panels)), xs, nullptr, n, x0, out, loops);
    // the other points by the march from their hole's start, a hole at a time
    std::vector<std::vector<size_t>> in_hole(start.size());
    for (const size_t i : rest) {
        const double xi = xs[i] - x0;
        const size_t h = xi >= 0 ? size_t(std::upper_bound(start.begin(), start.end(), xi) - start.begin()) - 1 : 0;
        in_hole[h].push_back(i);
    }
    for (size_t h = 0; h < start.size(); ++h) {
        std::vector<double> x(in_hole[h].size()), v(in_hole[h].size());
        for (size_t k = 0; k < x.size(); ++k) x[k] = xs[in_hole[h][k]];
        force_march(F, len, x.data(), x.size(), v.data(), start[h]);
        for (size_t k = 0; k < x.size(); ++k) out[in_hole[h][k]] = at_start[h] + v[k];
    }
}

// The separation beyond the contact at n points x outside it: (uz(a,x) - uz(a,xL)) + (z(x) - z(xL)),
// > 0 where the deformed surface stays below the punch. By Flamant's kernel over the pressure at a,
//   uz(a,x) - uz(a,xL) = -(A/pi) int_xL^xR p(a,t) ln|(x - t)/(t - xL)| dt,
// which holds also for a punch that moves in its frame as the contact grows. In theta, with
// t = xL + a sin^2(theta/2) (the edges' square roots become smooth), cut at the kinks and graded
// towards the left end (ln(t - xL)); 8 points share each panel's nodes. Within 64 ulps of a square
// edge, where the pressure line gives inf, p is its edge term K / sqrt(d): in theta those nodes
// span ~1e-7, which would otherwise drop ~1e-6 of the integral. To about 10 digits: it serves a
// sign test.
template <class Fields>
void separation_line(Fields& F, double a, const double* xs, size_t n, double* out) {
    constexpr size_t batch = 8;
    const double xl = F.frame_x0(a), A = F.compliance(), pi = 3.14159265358979323846;
    auto theta = [&](double xi) { return 2 * std::asin(std::sqrt(std::clamp(xi / a, 0.0, 1.0))); };
    // the kinks (and the centre, a sympower's apex) are (x - b) log|x - b| terms: panels down to 1e-6
    // leave ~1e-12 there
    std::vector<std::pair<double, double>> singular = {{theta(a / 2), 1e-6}, {0.0, 1e-7}, {pi, 0.1}};
    for (const double b : F.pressure_kinks(a)) singular.push_back({theta(b), 1e-6});
    std::vector<double> local(n + 1), z(n + 1);  // the gap: the left edge first
    for (size_t i = 0; i < n; ++i) local[i + 1] = xs[i] - xl;
    F.gap_line(a, local.data(), z.data(), n + 1);
    const auto edge = F.edge_factors(a);
    const double kl = F.left_square() ? edge.first : 0, kr = F.right_square() ? edge.second : 0;
    for (size_t first = 0; first < n; first += batch) {
        const size_t m = std::min(batch, n - first);
        auto g = [&](const double* th, Sums<double, batch>* v, size_t k) {  // a panel's nodes: one pressure line
            // t zeroed: as force_march's x (GCC 12)
            double t[panel_nodes] = {}, p[panel_nodes];
            for (size_t j = 0; j < k; ++j) {
                const double s = std::sin(th[j] / 2);
                t[j] = xl + a * s * s;
            }
            F.pressure_line(a, t, p, k);
            for (size_t j = 0; j < k; ++j) {
                const double s = std::sin(th[j] / 2), d = a * s * s, jac = (a / 2) * std::sin(th[j]);
                const double pj = std::isfinite(p[j]) ? p[j] : d < a / 2 ? kl / std::sqrt(d) : kr / std::sqrt(a - d);
                for (size_t i = 0; i < batch; ++i)
                    v[j].v[i] = i < m && d > 0 && d < a ? pj * std::log(std::abs(xs[first + i] - t[j]) / d) * jac : 0.0;
            }
        };
        const Sums<double, batch> total = graded_integral_over<Sums<double, batch>>(g, 0.0, pi, singular);
        for (size_t i = 0; i < m; ++i) out[first + i] = -A / pi * total.v[i] + (z[first + i + 1] - z[0]);
    }
}

// The surface displacements under a memory (coulomb.hpp) at n points relative to their values at
// xref (beta: Dundurs' coupling of normal and tangential loads): the terms of coulomb.hpp's
// surface_terms, each a line of its own, the first written into out and the others added.
template <class Fields>
void surface_displacements(Fields& F, double a, const Memory<double>& mem, double beta, bool tangential,
                           const double* xs, size_t n, double xref, double* out, const LaneLoops& loops = {}) {
    const std::vector<SurfaceTerm<double>> terms =
        surface_terms(a, mem, beta * F.compliance(), tangential, [&](double len) { return F.has_contact(len); });
    std::unique_ptr<double[]> v;  // the second term on (not zeroed: every value is written)
    for (size_t j = 0; j < terms.size(); ++j) {
        const SurfaceTerm<double>& t = terms[j];
        auto line = [&](const double* x, size_t m, double* o) {
            if (t.force) cumulative_force(F, t.len, x, m, o, loops);
            else displacement_line(F, t.len, x, m, o, loops);
        };
        double ref;
        line(&xref, 1, &ref);
        if (j == 0) {
            line(xs, n, out);
            for (size_t k = 0; k < n; ++k) out[k] = t.c * (out[k] - ref);
            continue;
        }
        if (!v) v.reset(new double[n]);
        line(xs, n, v.get());
        for (size_t k = 0; k < n; ++k) out[k] += t.c * (v[k] - ref);
    }
    if (terms.empty()) std::fill(out, out + n, 0.0);  // no term: no load that moves the surface
}

// The same after monotonic loading to stick length a* with friction f.
template <class Fields>
void surface_displacements(Fields& F, double a, double astar, double f, double beta, bool tangential, const double* xs,
                           size_t n, double xref, double* out, const LaneLoops& loops = {}) {
    const double width[2] = {astar, a}, g[1] = {f};
    surface_displacements(F, a, Memory<double>{width, g, 1}, beta, tangential, xs, n, xref, out, loops);
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_MECHANICS
