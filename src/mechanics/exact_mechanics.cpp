#include <algorithm>

#include "punchline/errors.hpp"
#include "punchline/mechanics.hpp"

#include "../codegen/runtime/coulomb.hpp"
#include "../codegen/runtime/march.hpp"
#include "../codegen/runtime/stresses.hpp"
#include "pressure_nodes.hpp"

namespace punchline {

using namespace GiNaC;

namespace rt = punchline_runtime;

namespace {
const numeric i_unit = ex_to<numeric>(I);
}  // namespace

void check_tangential(const numeric& a, const Tangential& t) {
    if (!t.astar.is_real() || t.astar.is_negative() || t.astar > a)
        throw UsageError("the stick length astar must satisfy 0 <= astar <= a");
    if (!t.f.is_real() || t.f.is_negative()) throw UsageError("the friction coefficient f must be >= 0");
}

namespace {
// Whether p(len, x) is infinite: x is a square edge of the contact of length len.
bool singular_pressure(ExactBackend& b, const numeric& len, const numeric& x) {
    try {
        b.pressure_once(len, x);
        return false;
    } catch (const pole_error&) {
        return true;
    }
}
}  // namespace

FrictionMemory<numeric> monotonic_memory(const numeric& a, const Tangential& t) {
    check_tangential(a, t);
    return FrictionMemory<numeric>::monotonic(a, t.astar, t.f);
}

FrictionMemory<double> in_doubles(const FrictionMemory<numeric>& m) {
    FrictionMemory<double> d;
    for (const numeric& w : m.width) d.width.push_back(w.to_double());
    for (const numeric& g : m.g) d.g.push_back(g.to_double());
    return d;
}

namespace {
rt::Memory<numeric> view(const FrictionMemory<numeric>& m) { return rt::memory_of(m.width, m.g); }
}  // namespace

numeric ExactMechanics::traction(const FrictionMemory<numeric>& m, const numeric& x) {
    const rt::Memory<numeric> mem = view(m);
    if (!mem.loaded()) return 0;
    // a square edge of a width at x: q ~ (sum_j omega_j K_j) / sqrt(distance) over the widths with an
    // edge there (an edge-aligned memory's widths share theirs), +-inf by its sign
    std::optional<numeric> dk;
    for (size_t j = 0; j <= mem.pieces; ++j) {
        const numeric& len = mem.width[j];
        if (!b_.has_contact(len) || !singular_pressure(b_, len, x)) continue;
        const auto e = b_.edge_factors(len);
        dk = dk.value_or(0) + mem.weight(j) * (x == b_.frame_x0(len) ? e.first : e.second);
    }
    if (dk) {
        if (dk->is_zero()) throw std::domain_error("traction: the square edge factors of the memory's widths cancel");
        throw InfiniteValue(dk->is_positive() ? 1 : -1);
    }
    // q = sum_k g_k (p(w_k+1, x) - p(w_k, x)); converged as a difference (w_k -> w_k+1 cancels)
    return b_.converged([&] {
        auto p = [&](const numeric& len) { return b_.has_contact(len) ? b_.pressure_once(len, x) : numeric(0); };
        numeric q = 0;
        for (size_t k = mem.pieces; k-- > 0;) q += mem.g[k] * (p(mem.width[k + 1]) - p(mem.width[k]));
        return q;
    });
}

numeric ExactMechanics::tforce(const FrictionMemory<numeric>& m) {
    const rt::Memory<numeric> mem = view(m);
    return b_.converged([&] {
        auto P = [&](const numeric& len) { return b_.has_contact(len) ? b_.force_once(len) : numeric(0); };
        numeric q = 0;
        for (size_t k = mem.pieces; k-- > 0;) q += mem.g[k] * (P(mem.width[k + 1]) - P(mem.width[k]));
        return q;
    });
}

std::vector<numeric> ExactMechanics::displacement_line_once(const numeric& a, const std::vector<numeric>& xs) {
    const numeric xl = b_.frame_x0(a), xr = xl + a;
    const numeric A = b_.compliance();
    const numeric zl = b_.gap_once(a, xl);
    auto slope = [&](const numeric& t) { return -2 * A * b_.potential_once(a, t).imag(); };
    // int slope over [lo, hi] off the contact. Beyond a from the edge the slope decays as 1/d over as
    // many decades as the point is away (1e300 a: one tanh-sinh piece in t never converges), so there
    // it is integrated in u = ln d, where slope(edge +- e^u) e^u is smooth and nearly constant
    auto outside = [&](const numeric& lo, const numeric& hi, const numeric& edge) {
        const bool right = lo >= edge;
        const numeric near = right ? edge + a : edge - a;  // where the distance is a
        numeric total = 0;
        const numeric nlo = right ? lo : std::max(lo, near), nhi = right ? std::min(hi, near) : hi;
        if (nlo < nhi) total += tanh_sinh(slope, nlo, nhi);
        const numeric flo = right ? std::max(lo, near) : lo, fhi = right ? hi : std::min(hi, near);
        if (flo < fhi) {
            auto in_log = [&](const numeric& u) {
                const numeric d = exp(u);
                return slope(right ? edge + d : edge - d) * d;
            };
            const numeric u0 = log(right ? flo - edge : edge - fhi), u1 = log(right ? fhi - edge : edge - flo);
            total += tanh_sinh(in_log, u0, u1);  // u0: the nearer end, on either side
        }
        return total;
    };
    // march.hpp's shape, as the double back end's: the gap relation inside (gap_once takes the
    // position itself: local positions from the origin 0), each side marched outwards from its edge
    std::vector<numeric> out(xs.size());
    const rt::LineSides<numeric> sides = rt::split_line(xs.data(), xs.size(), xl, xr);
    auto gap = [&](const numeric* x, numeric* z, size_t m) {
        for (size_t j = 0; j < m; ++j) z[j] = b_.gap_once(a, x[j]);
    };
    rt::gap_relation(xs.data(), xs.size(), sides, xl, xr, numeric(0), zl, gap, out.data());
    std::vector<size_t> side[2];
    for (size_t i = 0; i < xs.size(); ++i)
        if (xs[i] < xl) side[0].push_back(i);
        else if (xr < xs[i]) side[1].push_back(i);
    auto pieces = [&](const numeric& edge) {
        return rt::piece_by_piece([&, edge](const numeric& from, const numeric& to) {
            return from < to ? outside(from, to, edge) : -outside(to, from, edge);
        });
    };
    rt::march_side(xs.data(), side[1], true, xr, numeric(-(b_.gap_once(a, xr) - zl)), pieces(xr), out.data());
    rt::march_side(xs.data(), side[0], false, xl, numeric(0), pieces(xl), out.data());
    return out;
}

std::vector<numeric> ExactMechanics::cumulative_force_once(const numeric& len, const std::vector<numeric>& xs) {
    // F(x) = int_xL^x p dt. A square edge's K / sqrt(distance) is integrated in closed form
    // (2 K sqrt(distance)); the rest, bounded, by tanh-sinh cut at the pressure's kinks
    const numeric xl = b_.frame_x0(len), xr = xl + len;
    const std::pair<numeric, numeric> k = b_.edge_factors_once(len);  // at the working precision; 0 at smooth edges
    const numeric k_left = k.first, k_right = k.second;
    detail::PressureNodes nodes(b_, len);
    auto rest = [&](const numeric& t) {
        const std::optional<numeric> p = nodes(t);
        return p ? *p - k_left / sqrt(t - xl) - k_right / sqrt(xr - t) : numeric(0);
    };
    // Each piece's tolerance is relative to the whole force P at least: a piece from a cut to a
    // point just past it (x within ~1e-16 of the centre, say) is tiny, and the nodes next to the
    // cut that PressureNodes leaves out are a sizeable share of it, but not of F.
    const numeric scale = abs(b_.force_once(len));
    auto piece = [&](const numeric& lo, const numeric& hi) {
        return tanh_sinh(rest, lo, hi, std::nullopt, 12, true, scale);
    };
    // march.hpp's march through the points by position, as the double back end's: a piece from each
    // point to the next, the edges' part in closed form, the rest cut at the kinks
    auto between = [&](const numeric& from, const numeric& to) {
        if (!(from < to)) return numeric(0);
        numeric total =
            2 * k_left * (sqrt(to - xl) - sqrt(from - xl)) + 2 * k_right * (sqrt(xr - from) - sqrt(xr - to));
        numeric at = from;
        for (const numeric& c : nodes.cuts())
            if (c > at && c < to) total += piece(at, c), at = c;
        return numeric(total + piece(at, to));
    };
    auto position = [&](size_t i) { return std::min(std::max(xs[i], xl), xr); };
    std::vector<numeric> out(xs.size());
    rt::march_through(xs.size(), rt::in_order(xs.data(), xs.size()), position, xl, rt::piece_by_piece(between),
                      out.data());
    return out;
}

// The displacements along a line relative to xref, with the coupling of the normal and
// tangential problems (Dundurs' beta; Flamant and Cerruti): uz' = -2A Im phi(x - i0) + beta A q(x),
// ux' = -2A Im phi_q(x - i0) - beta A p(x), which by the generalized Coulomb law are the terms of
// coulomb.hpp's surface_terms (the compiled back end's too). Each term's scale is |c| (|v(x)| +
// |v(xref)|): what the convergence test measures the change against.
std::vector<numeric> ExactMechanics::relative_line(const numeric& a, const FrictionMemory<numeric>& m,
                                                   const numeric& beta, bool tangential_component,
                                                   const std::vector<numeric>& xs, const numeric& xref) {
    std::vector<numeric> pts = xs;
    pts.push_back(xref);
    const std::vector<rt::SurfaceTerm<numeric>> terms =
        rt::surface_terms(a, view(m), numeric(beta * b_.compliance()), tangential_component,
                          [&](const numeric& len) { return b_.has_contact(len); });
    std::vector<numeric> scale(xs.size());
    return b_.converged_all(
        [&] {
            std::vector<numeric> r(xs.size(), numeric(0));
            std::fill(scale.begin(), scale.end(), numeric(0));
            for (const rt::SurfaceTerm<numeric>& term : terms) {
                const std::vector<numeric> v =
                    term.force ? cumulative_force_once(term.len, pts) : displacement_line_once(term.len, pts);
                for (size_t k = 0; k < xs.size(); ++k) {
                    r[k] += term.c * (v[k] - v.back());
                    scale[k] += abs(term.c) * (abs(v[k]) + abs(v.back()));
                }
            }
            return r;
        },
        &scale);
}

std::vector<numeric> ExactMechanics::uz_line(const numeric& a, const FrictionMemory<numeric>& m,
                                             const std::vector<numeric>& xs, const numeric& xref, const numeric& beta) {
    return relative_line(a, m, beta, false, xs, xref);
}

std::vector<numeric> ExactMechanics::ux_line(const numeric& a, const FrictionMemory<numeric>& m,
                                             const std::vector<numeric>& xs, const numeric& xref, const numeric& beta) {
    return relative_line(a, m, beta, true, xs, xref);
}

StressState ExactMechanics::stress(const numeric& a, const FrictionMemory<numeric>& m, const numeric& x,
                                   const numeric& z, const numeric& nu, Plane plane) {
    if (!z.is_real() || !z.is_negative()) throw UsageError("stress: z must be < 0 (the body is z < 0)");
    const numeric w = x + i_unit * z, wbar = conj(w);
    const rt::Memory<numeric> mem = view(m);
    const std::vector<numeric> v = b_.converged_all([&] {
        // the total potential phi(a) + i sum_j omega_j phi(w_j) and its derivative (J22)
        auto total = [&](bool derivative, const numeric& at) {
            auto one = [&](const numeric& len) {
                return derivative ? b_.dpotential_once(len, at) : b_.potential_once(len, at);
            };
            return rt::total_potential(
                one(a), a, mem, [&](size_t j) { return one(mem.width[j]); },
                [&](size_t j) { return b_.has_contact(mem.width[j]); }, i_unit);
        };
        const StressState s =
            stresses_from_potential(w, total(false, w), total(true, w), conj(total(false, wbar)), nu, plane);
        return std::vector<numeric>{s.sigma_x, s.sigma_z, s.tau_xz, s.von_mises};
    });
    return {v[0], v[1], v[2], v[3]};
}

}  // namespace punchline
