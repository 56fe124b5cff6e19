// Edge-aligned profiles (square edge at x = 0, smooth at x = a; theory.md §2): every closed form
// the engine derives against GSL quadrature of its defining integral, by two routes where there are
// two (superposition integrals over p'(s), and the direct forms over the profile slope z').
#include <doctest/doctest.h>

#include <cmath>
#include <functional>

#include "support/engine.hpp"
#include "support/quadrature.hpp"

using cd = std::complex<double>;
using test::rel_diff;

namespace {

struct Case {
    const char* name;
    std::string profile;
    double A;
    std::function<double(double)> slope;  // z'(x), written here from the primitive's definition
    double kink;                          // where z' is not smooth (0: nowhere inside)
    std::vector<double> contact_lengths;
    // whether the superposition integrals over p'(s) check the pressure and the potential too: not
    // for integrated formula terms, whose p'(s) is itself a quadrature (minutes at these
    // tolerances; test_formula.cpp compares those fields with closed forms to 25 digits instead)
    bool superposition = true;
};

const double A = 0.7, R = 3, b = 1.2, C = 0.2;

std::vector<Case> cases() {
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\n";
    return {
        {"hertz", head + "gap = hertz(R)", A, [](double x) { return x / R; }, 0, {1.0, 2.5}},
        {"rounded",
         head + "gap = rounded(b, R)",
         A,
         [](double x) { return x > b ? (x - b) / R : 0; },
         b,
         {1.5, 2.0, 3.7}},
        {"rounded wedge",
         head + "gap = hertz(R) - rounded(b, R)",
         A,
         [](double x) { return x > b ? b / R : x / R; },
         b,
         {2.0, 3.0}},
        {"power 3 (polynomial route)",
         head + "gap = power(3, C)",
         A,
         [](double x) { return 3 * C * x * x; },
         0,
         {1.0, 2.0}},
        {"power 1.5 (2F1 route)",
         head + "gap = power(1.5, C)",
         A,
         [](double x) { return 1.5 * C * std::sqrt(x); },
         0,
         {1.0, 2.0}},
        {"power 0.7 (2F1 route)",
         head + "gap = power(0.7, C)",
         A,
         [](double x) { return 0.7 * C * std::pow(x, -0.3); },
         0,
         {2.0}},
        {"combination",
         head + "gap = 2*rounded(b, R) + power(2.5, C)/2",
         A,
         [](double x) { return (x > b ? 2 * (x - b) / R : 0) + 0.5 * 2.5 * C * std::pow(x, 1.5); },
         b,
         {2.0}},
        {"formulas recognised: a polynomial and C xi^alpha",
         head + "gap = xi^2/(2*R) + C*xi^(5/2)",
         A,
         [](double x) { return x / R + 2.5 * C * std::pow(x, 1.5); },
         0,
         {2.0}},
        {"formula integrated (theory.md §11) with a primitive",
         head + "param L = 2\ngap = hertz(R)/2 + C*xi*exp(xi/L)",
         A,
         [](double x) { return 0.5 * x / R + C * std::exp(x / 2) * (1 + x / 2); },
         0,
         {2.0},
         false},
    };
}

// int_lo^hi f(t) (t - lo)^alpha_lo (hi - t)^beta_hi dt, split at the kink: the weight is handed to
// QAWS on the segment that touches its singular end and multiplied in explicitly elsewhere.
double integrate_split(const test::Real& f, double lo, double hi, double kink, double alpha_lo = 0,
                       double beta_hi = 0) {
    const double rel = 1e-11;
    const double margin = 1e-3 * (hi - lo);  // a kink right at a weighted end: no split (QAWS bisects anyway)
    if (!(kink > lo + margin && kink < hi - margin)) return test::integrate_weighted(f, lo, hi, alpha_lo, beta_hi, rel);
    const auto left = [&](double t) { return f(t) * std::pow(hi - t, beta_hi); };
    const auto right = [&](double t) { return f(t) * std::pow(t - lo, alpha_lo); };
    return test::integrate_weighted(left, lo, kink, alpha_lo, 0, rel) +
           test::integrate_weighted(right, kink, hi, 0, beta_hi, rel);
}

}  // namespace

TEST_CASE("force, edge factor and p'(s) of edge-aligned profiles against quadrature") {
    for (const Case& c : cases()) {
        test::Engine e(c.profile);
        CHECK(e.derivation->abel_dforce());
        for (const double a : c.contact_lengths) {
            CAPTURE(std::string(c.name));
            CAPTURE(a);
            // P(a) = (1/A) int_0^a sqrt(x) z'(x) / sqrt(a - x) dx       (direct, from the slope)
            // (QAGS: it never evaluates the ends, where z' may be infinite)
            const auto split = [&](const test::Real& f) {
                if (c.kink > 0 && c.kink < a)
                    return test::integrate(f, 0, c.kink, 1e-12) + test::integrate(f, c.kink, a, 1e-12);
                return test::integrate(f, 0, a, 1e-12);
            };
            const double P_direct = split([&](double x) { return std::sqrt(x / (a - x)) * c.slope(x); }) / c.A;
            // P(a) = int_0^a p'(s) ds                                    (superposition)
            const double P_super = split([&](double s) { return e.dforce(s); });
            const double P = e.force(a);
            CHECK(rel_diff(P, P_direct) < 1e-10);
            CHECK(rel_diff(P, P_super) < 1e-10);
            // K0 = (sqrt(a)/(pi A)) int_0^a z'(t)/sqrt(t (a - t)) dt = (1/pi) int_0^a p'(s)/sqrt(s) ds
            const double K_direct =
                std::sqrt(a) / (M_PI * c.A) * split([&](double t) { return c.slope(t) / std::sqrt(t * (a - t)); });
            const double K_super = split([&](double s) { return e.dforce(s) / std::sqrt(s); }) / M_PI;
            const auto [kl, kr] = e.edges(a);
            CHECK(rel_diff(kl, K_direct) < 1e-10);
            CHECK(rel_diff(kl, K_super) < 1e-10);
            CHECK(kr == 0);
        }
    }
}

TEST_CASE("pressure of edge-aligned profiles: closed form = superposition integral = direct PV form") {
    for (const Case& c : cases()) {
        for (const double a : c.contact_lengths) {
            test::Engine e(c.profile, {{"a", GiNaC::numeric(a)}});
            std::vector<double> xs = {0.01 * a, 0.3 * a, 0.5 * a, 0.8 * a, 0.99 * a, 0.99999 * a};
            if (c.kink > 0 && c.kink < a) xs.insert(xs.end(), {c.kink, c.kink * (1 - 1e-7), c.kink * (1 + 1e-7)});
            for (const double x : xs) {
                CAPTURE(std::string(c.name));
                CAPTURE(a);
                CAPTURE(x);
                const double p = e.pressure(x);
                if (c.superposition) {
                    // route 1: p(a,x) = int_x^a p'(s) ds / (pi sqrt(x (s - x)))
                    // (at x = b, p'(s) ~ sqrt(s - b) cancels the weight: QAGS instead of QAWS there)
                    const double p1 =
                        x == c.kink
                            ? test::integrate([&](double s) { return e.dforce(s) / (M_PI * std::sqrt(x * (s - x))); },
                                              x, a, 1e-12)
                            : integrate_split([&](double s) { return e.dforce(s) / (M_PI * std::sqrt(x)); }, x, a,
                                              c.kink, -0.5, 0);
                    CHECK(rel_diff(p, p1) < 1e-10);
                }
                // route 2 (skipped within 1e-5 of a kink of z', where QAWC cannot resolve a kink at
                // the PV point; route 1 covers those points):
                if (c.kink > 0 && std::abs(x - c.kink) < 1e-5 * a) continue;
                // (1/(pi A)) sqrt((a-x)/x) PV int_0^a sqrt(t/(a-t)) z'(t)/(t - x) dt, with
                // t = a - u^2 (removes the root at t = a); PV at u_c = sqrt(a - x)
                const double uc = std::sqrt(a - x), U = std::sqrt(a);
                const auto g = [&](double u) { return -2 * std::sqrt(a - u * u) * c.slope(a - u * u) / (uc + u); };
                const double m = 0.5 * (uc + U);
                double pv = test::principal_value(g, 0, m, uc, 1e-11);
                const auto plain = [&](double u) { return g(u) / (u - uc); };
                const double ub = std::sqrt(a - c.kink);  // the kink of z' in u
                if (c.kink > 0 && ub > m && ub < U)
                    pv += test::integrate(plain, m, ub, 1e-12) + test::integrate(plain, ub, U, 1e-12);
                else pv += test::integrate(plain, m, U, 1e-12);
                const double p2 = std::sqrt((a - x) / x) / (M_PI * c.A) * pv;
                CHECK(rel_diff(p, p2) < 1e-9);
            }
            CHECK(e.pressure(-0.1) == 0);
            CHECK(e.pressure(a + 0.1) == 0);
            CHECK(e.pressure(a) == 0);  // smooth edge
        }
    }
}

TEST_CASE("potential of edge-aligned profiles against its direct form") {
    // phi(a,w) = (-i/(2 pi A)) (sqrt(w - a)/sqrt(w)) int_0^a sqrt(t/(a - t)) z'(t)/(t - w) dt (theory.md §2)
    for (const Case& c : cases()) {
        if (!std::isfinite(c.slope(0))) continue;  // QAWS takes no singular factor beside its weight
        const double a = c.contact_lengths.back();
        test::Engine e(c.profile, {{"a", GiNaC::numeric(a)}});
        for (const cd& w : {cd(3 * a, -a), cd(0.5 * a, -0.5 * a), cd(0.4 * a, -0.05 * a), cd(-0.5 * a, -0.02 * a),
                            cd(1.3 * a, -0.02 * a), cd(50 * a, -30 * a)}) {
            CAPTURE(std::string(c.name));
            CAPTURE(w);
            for (const cd& at : {w, std::conj(w)}) {
                const auto part = [&](bool imag) {
                    return integrate_split(
                        [&](double t) {
                            const cd v = c.slope(t) / (t - at);
                            return imag ? v.imag() : v.real();
                        },
                        0, a, c.kink, 0.5, -0.5);
                };
                const cd integral(part(false), part(true));
                const cd want = cd(0, -1) / (2 * M_PI * c.A) * std::sqrt(at - a) / std::sqrt(at) * integral;
                CHECK(rel_diff(e.raw(punchline::FieldKind::potential, e.derivation->w, test::Engine::num(at)), want) <
                      1e-9);
            }
        }
    }
}

TEST_CASE("potential and its derivative of edge-aligned profiles against the superposition integral") {
    for (const Case& c : cases()) {
        if (!c.superposition) continue;
        const double a = c.contact_lengths.back();
        test::Engine e(c.profile, {{"a", GiNaC::numeric(a)}});
        // phi(a,w) = (i/(2 pi)) int_0^a p'(s) ds / (sqrt(w) sqrt(w - s)),  principal roots
        auto phi_q = [&](cd w, int derivative) {
            auto f = [&](double s) {
                const cd r = std::sqrt(w) * std::sqrt(w - s);
                const cd k = derivative ? -0.5 * (1.0 / (w * r) + 1.0 / ((w - s) * r)) : 1.0 / r;
                return cd(0, 1) / (2 * M_PI) * e.dforce(s) * k;
            };
            const double split = std::clamp(w.real(), 0.0, a);
            cd total = 0;
            for (auto [lo, hi] : {std::pair{0.0, split}, std::pair{split, a}}) {
                if (hi <= lo) continue;
                total += cd(test::integrate([&](double s) { return f(s).real(); }, lo, hi, 1e-12),
                            test::integrate([&](double s) { return f(s).imag(); }, lo, hi, 1e-12));
            }
            return total;
        };
        for (const cd& w : {cd(3 * a, -a), cd(0.5 * a, -0.5 * a), cd(0.4 * a, -1e-3 * a), cd(0.9 * a, -1e-3 * a),
                            cd(-0.5 * a, -1e-3 * a), cd(1.3 * a, -1e-3 * a), cd(-2 * a, -0.1 * a), cd(50 * a, -30 * a),
                            cd(-3e3 * a, -2e3 * a)}) {
            CAPTURE(std::string(c.name));
            CAPTURE(w);
            CHECK(rel_diff(e.phi(w), phi_q(w, 0)) < 1e-10);
            CHECK(rel_diff(e.dphi(w), phi_q(w, 1)) < 1e-9);
            // the other side of the cut [0, a] (and of each root's cut): the closed form is the one
            // analytic function of C \ [0, a] there too (mirrored profiles evaluate it there)
            const cd up = std::conj(w);
            CHECK(rel_diff(e.raw(punchline::FieldKind::potential, e.derivation->w, test::Engine::num(up)),
                           phi_q(up, 0)) < 1e-10);
            CHECK(rel_diff(e.raw(punchline::FieldKind::dpotential, e.derivation->w, test::Engine::num(up)),
                           phi_q(up, 1)) < 1e-9);
        }
    }
}
