// The quadrature backend (every term integrated from its slope in double precision, no closed
// form: QuadratureRoutes) against the exact backend's closed forms at 20 digits, for every shipped
// profile: the bound of the compiled backend, 1e-12 of each field's scale, at ordinary points and at
// the extremes. It is the closed forms' independent cross-check, and they are its. Its tolerance
// trades accuracy for time: looser tolerances keep their error within the tolerance.
#include <doctest/doctest.h>

#include <random>

#include "punchline/compiled_backend.hpp"
#include "support/compiled.hpp"
#include "support/engine.hpp"

using namespace GiNaC;
using punchline::CompiledBackend;
using punchline::FieldKind;
using punchline::QuadratureRoutes;
using cd = std::complex<double>;

namespace {

struct Case {
    std::string profile;
    double a;
};

// Every shipped profile: roundings (a breakpoint inside the contact), a wedge, non-integer power
// laws (a slope singular at an edge, or at the centre), a 'solve' unknown, both frames.
const std::vector<Case>& cases() {
    static const std::vector<Case> c = {
        {"flat_rounded.prof", 12.4}, {"flat_rounded_asym.prof", 21.0}, {"hertz_edge.prof", 2.0}, {"power.prof", 2.0},
        {"rounded.prof", 2.0},       {"rounded_wedge.prof", 2.0},      {"sympower.prof", 2.0},
    };
    return c;
}

// The punch-frame points of check_fields: down to 1e-11 a from both edges, the middle, random ones
std::vector<double> pressure_points(double x0, double a, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> xs = {x0 + 0.5 * a};
    for (double d = 1e-2; d > 1e-11; d /= 100) {
        xs.push_back(x0 + d * a);
        xs.push_back(x0 + a * (1 - d));
    }
    for (int i = 0; i < 6; ++i) xs.push_back(x0 + a * u(rng));
    return xs;
}

// below the surface (down to 1e-9 a), around both edges, in the far field
std::vector<cd> potential_points(double x0, double a, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<cd> ws = {cd(x0 + 0.3 * a, -1e-6 * a), cd(x0 - 0.2 * a, -1e-3), cd(1e4 * a, -3e3 * a)};
    for (double d = 1e-3; d > 1e-10; d /= 100)
        for (const double edge : {x0, x0 + a})
            for (const cd off : {cd(d, -d), cd(-d, -d), cd(0, -d)}) ws.push_back(edge + a * off);
    for (int i = 0; i < 4; ++i) ws.push_back(cd(x0 + a * (3 * u(rng) - 1), -a * 2 * u(rng) - 1e-3));
    for (int i = 0; i < 4; ++i) ws.push_back(cd(x0 + a * (1.4 * u(rng) - 0.2), -a * std::pow(10.0, -9 * u(rng))));
    return ws;
}

}  // namespace

TEST_CASE("quadrature backend: every shipped profile's fields within 1e-12 of their scale of the closed forms") {
    test::KernelCache cache;
    std::mt19937 rng(2026);
    for (const Case& c : cases()) {
        CAPTURE(c.profile);
        test::Engine e(test::shipped_profile(c.profile), {{"a", test::Engine::q(c.a)}}, 20);
        QuadratureRoutes q(e.profile, e.values, std::nullopt);
        REQUIRE(q.derivation.integrated_term() != nullptr);
        for (const punchline::Component& part : q.derivation.components())  // no closed form is left
            CHECK((part.kind == punchline::Component::Kind::general || part.kind == punchline::Component::Kind::flat));
        CompiledBackend k(q.derivation, q.values, test::all_fields);
        const double x0 = e.exact->frame_x0(numeric(c.a)).to_double();
        test::check_fields(e, k, c.a, pressure_points(x0, c.a, rng), potential_points(x0, c.a, rng));
    }
}

TEST_CASE("quadrature backend: stresses after a tangential load equal the closed forms' (the paper's punch)") {
    test::KernelCache cache;
    const double a = 12.4, h = a / 2;
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", test::Engine::q(a)}}, 20);
    QuadratureRoutes q(e.profile, e.values, std::nullopt);
    const CompiledBackend k(q.derivation, q.values, {FieldKind::potential, FieldKind::dpotential});
    const std::vector<cd> points = {{0, -1}, {h - 1e-6, -1e-6}, {-h + 1e-3, -1e-3}, {-5, -0.5}, {0, -300}};
    for (const double astar : {0.0, 0.6 * a, 0.98 * a}) test::check_stresses(e, k, a, astar, 0.3, true, points);
}

TEST_CASE("quadrature backend: a looser tolerance costs accuracy within the tolerance, no more") {
    test::KernelCache cache;
    const double a = 12.4;
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", test::Engine::q(a)}}, 20);
    std::vector<double> xs = {-6.1, -5.2, -4.9, -1, 0, 2.5, 5.5, 6.19};
    std::vector<double> want;
    double scale = 0;
    for (const double x : xs) {
        want.push_back(e.pressure(x));
        scale = std::max(scale, std::abs(want.back()));
    }
    double last = 0;
    for (const double tol : {1e-3, 1e-5, 1e-8, 1e-12}) {
        CAPTURE(tol);
        QuadratureRoutes q(e.profile, e.values, tol);
        const CompiledBackend k(q.derivation, q.values, {FieldKind::pressure, FieldKind::dforce, FieldKind::force});
        double error = 0;
        for (size_t i = 0; i < xs.size(); ++i) error = std::max(error, std::abs(k.pressure_at(a, xs[i]) - want[i]));
        CHECK(error <= tol * scale);
        CHECK(std::abs(k.force(a) - e.force(a)) <= tol * std::abs(e.force(a)));
        if (tol == 1e-12) CHECK(error <= 1e-12 * scale);
        last = error;
    }
    CHECK(last > 0);  // the quadrature is an approximation: not the closed forms in disguise
}

TEST_CASE("quadrature routes: the exact backend integrates a rounding's slope across its breakpoint") {
    // the same derivation at 30 digits: unit_step's breakpoint splits the exact quadrature, which
    // then converges to the closed forms' digits (across a kink it would converge slowly)
    const double a = 2.0;
    test::Engine e(test::shipped_profile("rounded.prof"), {{"a", test::Engine::q(a)}}, 30);
    QuadratureRoutes q(e.profile, e.values, std::nullopt);
    punchline::ExactBackend integrated(q.derivation, q.values, 30);
    for (const numeric& x : {numeric(1, 10), numeric(6, 5), numeric(3, 2)}) {
        CAPTURE(x.to_double());
        CHECK(abs(integrated.pressure(x) - e.exact->pressure(x)) < numeric(1, 1000000) * numeric(10).power(-18));
    }
    CHECK(abs(integrated.force(numeric(a)) - e.exact->force(numeric(a))) < numeric(10).power(-24));
    const numeric w = numeric(6, 5) - numeric(1, 100) * ex_to<numeric>(I);
    CHECK(abs(integrated.dpotential_at(numeric(a), w) - e.exact->dpotential_at(numeric(a), w)) <
          numeric(10).power(-24));
}

TEST_CASE("quadrature routes refuse a slope that jumps inside the contact") {
    test::Engine e("param A = 1\nframe x0 = -a/2\nedges smooth smooth\ngap = sympower(1, 0.3)", {{"a", 2}}, 20);
    CHECK_THROWS_AS(QuadratureRoutes(e.profile, e.values, std::nullopt), punchline::UsageError);
}
