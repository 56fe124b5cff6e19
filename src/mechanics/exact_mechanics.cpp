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

numeric ExactMechanics::traction(const numeric& a, const Tangential& t, const numeric& x) {
    check_tangential(a, t);
    const bool at_edge = singular_pressure(b_, a, x),
               at_stick_edge = b_.has_contact(t.astar) && singular_pressure(b_, t.astar, x);
    if (at_edge || at_stick_edge) {
        // a square edge: q ~ f (K(a) - K(a*)) / sqrt(distance) where both contacts have it (an
        // edge-aligned stick zone), else f p(a) = +inf or -f p(a*) = -inf
        if (t.f.is_zero()) return 0;
        numeric dk = at_edge ? 1 : -1;
        if (at_edge && at_stick_edge) {
            const bool left = x == b_.frame_x0(a);
            auto k = [&](const numeric& len) {
                const auto e = b_.edge_factors(len);
                return left ? e.first : e.second;
            };
            dk = k(a) - k(t.astar);
        }
        if (dk.is_zero()) throw std::domain_error("traction: the square edge factors of a and a* are equal");
        throw InfiniteValue(dk.is_positive() ? 1 : -1);
    }
    // q = f (p(a,x) - p(a*,x)); converged as a difference (a* -> a cancels)
    return b_.converged([&] {
        const numeric pstar = b_.has_contact(t.astar) ? b_.pressure_once(t.astar, x) : numeric(0);
        return t.f * (b_.pressure_once(a, x) - pstar);
    });
}

numeric ExactMechanics::tforce(const numeric& a, const Tangential& t) {
    check_tangential(a, t);
    return b_.converged([&] {
        const numeric Pstar = b_.has_contact(t.astar) ? b_.force_once(t.astar) : numeric(0);
        return t.f * (b_.force_once(a) - Pstar);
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
std::vector<numeric> ExactMechanics::relative_line(const numeric& a, const std::optional<Tangential>& t,
                                                   const numeric& beta, bool tangential_component,
                                                   const std::vector<numeric>& xs, const numeric& xref) {
    std::vector<numeric> pts = xs;
    pts.push_back(xref);
    const numeric f = t ? t->f : numeric(0);
    const bool stick = t && b_.has_contact(t->astar) && !f.is_zero();
    punchline_runtime::SurfaceTerm<numeric> terms[4];
    const int count = punchline_runtime::surface_terms(f, beta * b_.compliance(), tangential_component, stick, terms);
    std::vector<numeric> scale(xs.size());
    return b_.converged_all(
        [&] {
            std::vector<numeric> r(xs.size(), numeric(0));
            std::fill(scale.begin(), scale.end(), numeric(0));
            for (int j = 0; j < count; ++j) {
                const punchline_runtime::SurfaceTerm<numeric>& term = terms[j];
                const numeric& len = term.at_stick ? t->astar : a;
                const std::vector<numeric> v =
                    term.force ? cumulative_force_once(len, pts) : displacement_line_once(len, pts);
                for (size_t k = 0; k < xs.size(); ++k) {
                    r[k] += term.c * (v[k] - v.back());
                    scale[k] += abs(term.c) * (abs(v[k]) + abs(v.back()));
                }
            }
            return r;
        },
        &scale);
}

std::vector<numeric> ExactMechanics::uz_line(const numeric& a, const std::vector<numeric>& xs, const numeric& xref,
                                             const std::optional<Tangential>& t, const numeric& beta) {
    if (t) check_tangential(a, *t);
    return relative_line(a, t, beta, false, xs, xref);
}

std::vector<numeric> ExactMechanics::ux_line(const numeric& a, const std::optional<Tangential>& t,
                                             const std::vector<numeric>& xs, const numeric& xref, const numeric& beta) {
    if (t) check_tangential(a, *t);
    return relative_line(a, t, beta, true, xs, xref);
}

numeric ExactMechanics::uz(const numeric& a, const numeric& x, const numeric& xref, const std::optional<Tangential>& t,
                           const numeric& beta) {
    return uz_line(a, {x}, xref, t, beta)[0];
}

numeric ExactMechanics::ux(const numeric& a, const std::optional<Tangential>& t, const numeric& x, const numeric& xref,
                           const numeric& beta) {
    return ux_line(a, t, {x}, xref, beta)[0];
}

StressState ExactMechanics::stress(const numeric& a, const std::optional<Tangential>& t, const numeric& x,
                                   const numeric& z, const numeric& nu, Plane plane) {
    if (!z.is_real() || !z.is_negative()) throw UsageError("stress: z must be < 0 (the body is z < 0)");
    if (t) check_tangential(a, *t);
    const numeric w = x + i_unit * z, wbar = conj(w);
    const std::vector<numeric> v = b_.converged_all([&] {
        // the total potential (1 + i f) phi(a) - i f phi(a*) and its derivative (J22)
        auto total = [&](bool derivative, const numeric& at) {
            auto one = [&](const numeric& len) {
                return derivative ? b_.dpotential_once(len, at) : b_.potential_once(len, at);
            };
            if (!t || t->f.is_zero()) return one(a);
            const bool stick = b_.has_contact(t->astar);
            return punchline_runtime::total_potential(one(a), stick ? one(t->astar) : numeric(0), t->f, stick, i_unit);
        };
        const StressState s =
            stresses_from_potential(w, total(false, w), total(true, w), conj(total(false, wbar)), nu, plane);
        return std::vector<numeric>{s.sigma_x, s.sigma_z, s.tau_xz, s.von_mises};
    });
    return {v[0], v[1], v[2], v[3]};
}

}  // namespace punchline
