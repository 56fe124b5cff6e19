#include <algorithm>

#include "punchline/errors.hpp"
#include "punchline/mechanics.hpp"

namespace punchline {

using namespace GiNaC;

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
    const bool at_edge = singular_pressure(b_, a, x), at_stick_edge = b_.has_contact(t.astar) && singular_pressure(b_, t.astar, x);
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
    std::vector<size_t> order(xs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return xs[i] < xs[j]; });
    std::vector<numeric> out(xs.size());
    // right of the contact: march outwards from the right edge
    numeric at = xr, value = -(b_.gap_once(a, xr) - zl);
    for (size_t k : order) {
        if (xs[k] <= xr) continue;
        value += tanh_sinh(slope, at, xs[k]);
        at = xs[k];
        out[k] = value;
    }
    // left of the contact: march outwards from the left edge
    at = xl;
    value = 0;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const size_t k = *it;
        if (xs[k] >= xl) continue;
        value -= tanh_sinh(slope, xs[k], at);
        at = xs[k];
        out[k] = value;
    }
    for (size_t k = 0; k < xs.size(); ++k)
        if (xs[k] >= xl && xs[k] <= xr) out[k] = -(b_.gap_once(a, xs[k]) - zl);  // the gap relation (J7)
    return out;
}

// f [(u(a,x) - u(a,xref)) - (u(a*,x) - u(a*,xref))]; uz is the case f = 1, a* = 0
std::vector<numeric> ExactMechanics::relative_line(const numeric& a, const Tangential& t, const std::vector<numeric>& xs,
                                                   const numeric& xref) {
    std::vector<numeric> pts = xs;
    pts.push_back(xref);
    std::vector<numeric> scale(xs.size());
    return b_.converged_all(
        [&] {
            const std::vector<numeric> u = displacement_line_once(a, pts);
            std::vector<numeric> us(pts.size(), numeric(0));
            if (b_.has_contact(t.astar)) us = displacement_line_once(t.astar, pts);
            std::vector<numeric> r(xs.size());
            for (size_t k = 0; k < xs.size(); ++k) {
                r[k] = t.f * ((u[k] - u.back()) - (us[k] - us.back()));
                scale[k] = t.f * (abs(u[k]) + abs(u.back()) + abs(us[k]) + abs(us.back()));
            }
            return r;
        },
        &scale);
}

std::vector<numeric> ExactMechanics::uz_line(const numeric& a, const std::vector<numeric>& xs, const numeric& xref) {
    return relative_line(a, {0, 1}, xs, xref);
}

std::vector<numeric> ExactMechanics::ux_line(const numeric& a, const Tangential& t, const std::vector<numeric>& xs,
                                             const numeric& xref) {
    check_tangential(a, t);
    return relative_line(a, t, xs, xref);
}

numeric ExactMechanics::uz(const numeric& a, const numeric& x, const numeric& xref) { return uz_line(a, {x}, xref)[0]; }

numeric ExactMechanics::ux(const numeric& a, const Tangential& t, const numeric& x, const numeric& xref) {
    return ux_line(a, t, {x}, xref)[0];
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
            numeric r = one(a);
            if (t && !t->f.is_zero()) {
                r = (1 + i_unit * t->f) * r;
                if (b_.has_contact(t->astar)) r -= i_unit * t->f * one(t->astar);
            }
            return r;
        };
        const StressState s = stresses_from_potential(w, total(false, w), total(true, w), conj(total(false, wbar)), nu, plane);
        return std::vector<numeric>{s.sigma_x, s.sigma_z, s.tau_xz, s.von_mises};
    });
    return {v[0], v[1], v[2], v[3]};
}

}  // namespace punchline
