// Compiled kernels of formula terms without a closed form (their slope integrals in double,
// runtime/slope_double.hpp) against the exact backend's quadrature at 20 digits: the same bound
// as for closed forms, 1e-12 of each field's scale, at ordinary points and at the extremes.
#include <doctest/doctest.h>

#include <random>

#include "punchline/compiled_backend.hpp"
#include "support/compiled.hpp"
#include "support/engine.hpp"

using namespace GiNaC;
using punchline::CompiledBackend;
using punchline::FieldKind;
using cd = std::complex<double>;

namespace {

const auto& all = test::all_fields;
using Cache = test::KernelCache;

struct Case {
    std::string profile;
    double a;
};

// Profiles whose formula terms are integrated: edge-aligned (the slope's own p'(s)), centred with
// two smooth edges (a moving frame: dP/da under the integral, and the growth routes near the
// edges), a flat punch with square edges (edge-aligned: in a centred frame a point next to a square
// edge loses digits to the frame's shift, in any program), and a slope whose Taylor series about a
// point near xi = 0 has a small radius ((xi + L)^(5/2) with a small L: a branch point at -L).
const std::vector<Case>& cases() {
    static const std::vector<Case> c = {
        {"param R = 3\nparam C = 0.2\nparam L = 2\nparam A = 0.7\ngap = hertz(R)/2 + C*xi*exp(xi/L)", 2.0},
        {"param k = 0.02\nparam L = 6\nparam R = 200\nparam A = 1\nframe x0 = -a/2\nedges smooth smooth\n"
         "gap = k*(1 - cos(x/L)) + x^2/(2*R)",
         7.9},
        {"param C = 0.05\nparam L = 1.5\nparam A = 1\nedges square square\ngap = C*cosh((xi - 1)/L) + flat(1)", 3.0},
        {"param C = 0.3\nparam L = 0.02\nparam A = 1\ngap = C*(xi + L)^(5/2) + xi^2", 1.5},
    };
    return c;
}

}  // namespace

TEST_CASE("compiled formula terms: pressure, potentials, force, p'(s), edge factors within 1e-12 of their scale") {
    Cache cache;
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> u(0, 1);
    for (const Case& c : cases()) {
        CAPTURE(c.profile);
        test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
        REQUIRE(e.derivation->integrated_term() != nullptr);
        CompiledBackend k(*e.derivation, e.values, all);
        const double x0 = e.exact->frame_x0(numeric(c.a)).to_double();
        std::vector<double> xs = {x0 + 0.5 * c.a};
        for (double d = 1e-2; d > 1e-11; d /= 100) {
            xs.push_back(x0 + d * c.a);
            xs.push_back(x0 + c.a * (1 - d));
        }
        for (int i = 0; i < 6; ++i) xs.push_back(x0 + c.a * u(rng));
        // below the surface (down to 1e-9 a), near both edges, in the far field
        std::vector<cd> ws = {cd(x0 + 0.3 * c.a, -1e-6 * c.a), cd(x0 - 0.2 * c.a, -1e-3), cd(1e4 * c.a, -3e3 * c.a)};
        for (double d = 1e-3; d > 1e-10; d /= 100)
            for (const double edge : {x0, x0 + c.a})
                for (const cd off : {cd(d, -d), cd(-d, -d), cd(0, -d)}) ws.push_back(edge + c.a * off);
        for (int i = 0; i < 4; ++i) ws.push_back(cd(x0 + c.a * (3 * u(rng) - 1), -c.a * 2 * u(rng) - 1e-3));
        for (int i = 0; i < 4; ++i)
            ws.push_back(cd(x0 + c.a * (1.4 * u(rng) - 0.2), -c.a * std::pow(10.0, -9 * u(rng))));
        test::check_fields(e, k, c.a, xs, ws);
    }
}

TEST_CASE("compiled stresses of a formula profile equal the exact ones after a tangential load") {
    Cache cache;
    const Case& c = cases()[1];  // the crowned roller
    test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
    const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::dpotential});
    const double h = c.a / 2;
    // (the stick zone's potentials at a* = 0.6 a as well as the contact's: each exact stress of a
    // formula profile takes seconds, so four points)
    const std::vector<cd> points = {{0, -1}, {h - 1e-6, -1e-6}, {-h + 1e-3, -1e-3}, {0, -300}};
    test::check_stresses(e, k, c.a, 0.6 * c.a, 0.3, true, points);
}
