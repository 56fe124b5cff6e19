// The quadrature backend (every term integrated from its slope in double precision, no closed
// form: QuadratureRoutes) against the exact backend's closed forms at 20 digits, for every shipped
// profile: the bound of the compiled backend, 1e-12 of each field's scale, at ordinary points and at
// the extremes. It is the closed forms' independent cross-check, and they are its. Its tolerance
// trades accuracy for time: looser tolerances keep their error within the tolerance.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "punchline/compiled_backend.hpp"
#include "punchline/mechanics.hpp"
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

TEST_CASE("quadrature backend at the closed forms' extremes: growth starts, a* -> a, 1e-12 of the scale") {
    // the cases of test_compiled.cpp where the closed forms need their growth routes: the contact
    // just past where a rounding starts (the breakpoint then next to the contact's edge, fixed or
    // moving with a), a rounding from almost the square edge, and the stick zone closing; points
    // also just below where the rounding starts
    test::KernelCache cache;
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\n";
    struct Extreme {
        std::string profile;
        double a;
        std::vector<double> starts;  // punch-frame points where a rounding starts
    };
    const std::string paper = test::shipped_profile("flat_rounded.prof");
    const std::vector<Extreme> extremes = {
        {head + "gap = rounded(1e-8, R)", 2.0, {}},
        {head + "gap = rounded(b, R)", 1.2 * (1 + 1e-3), {1.2}},
        {head + "param b2 = 1.25\ngap = rounded(b2, R)", 1.25 * (1 + 1e-6), {1.25}},
        {head + "param b2 = 1.25\ngap = rounded(b2, R)", 1.25 * (1 + 1e-9), {1.25}},
        {head + "param b2 = 1.25\nparam b3 = 1.5\ngap = rounded(b2, R) + rounded(b3, 5)/2", 1.25 * (1 + 1e-6), {1.25}},
        {paper, 10 * (1 + 1e-4), {-5, 5}},
        {paper, 10 * (1 + 1e-6), {-5, 5}},
        {paper, 10 * (1 + 1e-9), {-5, 5}},
    };
    std::mt19937 rng(7);
    for (const Extreme& c : extremes) {
        CAPTURE(c.profile);
        CAPTURE(c.a);
        test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
        QuadratureRoutes q(e.profile, e.values, std::nullopt);
        const CompiledBackend k(q.derivation, q.values, test::all_fields);
        const double x0 = e.exact->frame_x0(numeric(c.a)).to_double();
        std::vector<double> xs = pressure_points(x0, c.a, rng);
        for (const double b : c.starts)
            for (const double d : {0.0, -1e-12, 1e-12, -1e-9, 1e-9, -1e-6, 1e-6})
                if (b + d * c.a > x0 && b + d * c.a < x0 + c.a) xs.push_back(b + d * c.a);
        std::vector<cd> ws = potential_points(x0, c.a, rng);
        for (const double b : c.starts)  // below where the rounding starts, and between it and the edge
            for (const double d : {1e-2, 1e-4, 1e-8})
                for (const double off : {0.0, 0.5 * (x0 + c.a - b), -0.5 * (b - x0)}) ws.push_back(cd(b + off, -d));
        test::check_fields(e, k, c.a, xs, ws);
    }
    // the stick zone closing on the paper's punch, also with the contact right at the growth start
    for (const double a : {12.4, 10 * (1 + 1e-6)}) {
        CAPTURE(a);
        test::Engine e(paper, {{"a", test::Engine::q(a)}}, 20);
        punchline::ExactMechanics m(*e.exact);
        QuadratureRoutes q(e.profile, e.values, std::nullopt);
        const CompiledBackend k(q.derivation, q.values, {FieldKind::pressure, FieldKind::force});
        for (const double gap : {1e-3, 1e-7, 1e-11}) {
            CAPTURE(gap);
            const double astar = a * (1 - gap), f = 0.4, h = astar / 2;
            const punchline::Tangential t{test::Engine::q(astar), test::Engine::q(f)};
            double scale = 0, error = 0;
            for (const double x : {0.0, h * (1 - 1e-3), h * (1 - 0.6 * gap), a / 2 * (1 - 0.5 * gap)}) {
                const double want = m.traction(test::Engine::q(a), t, test::Engine::q(x)).to_double();
                scale = std::max(scale, std::abs(want));
                error = std::max(error, std::abs(k.traction_at(a, astar, f, x) - want));
            }
            CHECK(error <= 1e-12 * scale);
            const double Q = m.tforce(test::Engine::q(a), t).to_double();
            CHECK(std::abs(k.tforce(a, astar, f) - Q) <= 1e-12 * std::abs(Q));
        }
    }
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
