// The contact checks (src/mechanics/admissibility.cpp): p'(s) >= 0, p >= 0 and the separation
// condition (every primitive, edge-aligned and centred, against an independent quadrature),
// including a 'solve' profile whose contacts begin at a finite length.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>

#include "punchline/admissibility.hpp"
#include "punchline/errors.hpp"
#include "punchline/compiled_backend.hpp"
#include "support/compiled.hpp"
#include "support/engine.hpp"
#include "support/quadrature.hpp"

using GiNaC::numeric;

TEST_CASE("a 'solve' profile: admissible from just past where its solve interval opens") {
    // flat_rounded_asym has contacts from a = c = 10 on (its interval for b1 opens there, linear
    // in a): the width where p'(s) switches on is a cut of the quadrature over s, exactly
    test::Engine e(test::shipped_profile("flat_rounded_asym.prof"), {}, 20);
    for (const numeric& a : {numeric(21, 2), numeric(20), numeric(30)}) {
        const auto cuts = e.exact->dforce_breakpoints(a);
        REQUIRE_FALSE(cuts.empty());
        CHECK(cuts.front() == numeric(10));
    }
    // admissible from just past the opening on (within 1e-12 of it the unknown is not resolved
    // at 20 digits, which once divided by zero in the implicit p'(s)), and far beyond it
    for (const numeric& a : {numeric(10) + numeric(1, 100000000000), numeric(21, 2), numeric(124, 10), numeric(30)}) {
        CAPTURE(a.to_double());
        const punchline::AdmissibilityReport r = punchline::check_contact(*e.exact, a, 16);
        CHECK(r.separation_points == 8);  // both edges smooth: 4 points beyond each
    }
    // no contact shorter than the flat
    CHECK_THROWS_AS(punchline::check_contact(*e.exact, numeric(9), 16), punchline::AdmissibilityError);
}

TEST_CASE("the separation condition fails where the surface would cross the punch beyond its edge") {
    // a sharp rounding (R = 0.01) just beyond the smooth edge at a = 2 turns the punch face down
    test::Engine e(
        "param A = 0.7\nparam C = 0.2\nparam b = 2.05\nparam R = 0.01\ngap = power(1.5, C) - rounded(b, R)\n", {}, 20);
    CHECK_THROWS_WITH_AS(punchline::check_contact(*e.exact, numeric(2), 16),
                         doctest::Contains("the separation condition fails"), punchline::AdmissibilityError);
    // without the rounding it holds
    test::Engine plain("param A = 0.7\nparam C = 0.2\ngap = power(1.5, C)\n", {}, 20);
    CHECK(punchline::check_contact(*plain.exact, numeric(2), 16).separation_points == 4);
}

namespace {

// The profile in the punch frame, continued beyond the contact edges, written out independently
// of the engine's decomposition.
struct SeparationCase {
    const char* name;
    std::string text;
    double a;
    std::function<double(double)> z;
};

double pos(double v) { return v > 0 ? v : 0; }

std::vector<SeparationCase> separation_cases() {
    const double R = 3, C = 0.2, b = 1.2;
    auto centred = [](const std::string& gap) {
        return "param A = 0.3\nparam C = 0.7\nframe x0 = -a/2\nedges smooth smooth\ngap = " + gap + "\n";
    };
    auto sym = [](double alpha) { return [alpha](double x) { return 0.7 * std::pow(std::abs(x), alpha); }; };
    const double c = 10, R1 = 80, R2 = 40, Rs = 80;
    return {
        {"hertz, square smooth", "param A = 0.7\nparam R = 3\ngap = hertz(R)\n", 2,
         [=](double x) { return x * x / (2 * R); }},
        {"rounded", "param A = 0.7\nparam R = 3\nparam b = 1.2\ngap = rounded(b, R)\n", 2,
         [=](double x) { return pos(x - b) * pos(x - b) / (2 * R); }},
        {"power 1.5", "param A = 0.7\nparam C = 0.2\ngap = power(1.5, C)\n", 2,
         [=](double x) { return C * std::pow(x, 1.5); }},
        {"power 2", "param A = 0.7\nparam C = 0.2\ngap = power(2, C)\n", 2, [=](double x) { return C * x * x; }},
        {"power 3", "param A = 0.7\nparam C = 0.2\ngap = power(3, C)\n", 2, [=](double x) { return C * x * x * x; }},
        {"mirrored hertz, smooth square", "param A = 0.7\nparam R = 3\nedges smooth square\ngap = mirror(hertz(R))\n",
         2, [=](double x) { return (2 - x) * (2 - x) / (2 * R); }},
        {"mirrored power 2.5, smooth square",
         "param A = 0.7\nparam C = 0.2\nedges smooth square\ngap = mirror(power(2.5, C))\n", 2,
         [=](double x) { return C * std::pow(2 - x, 2.5); }},
        // power laws from both edges, smooth smooth: C xi^alpha is continued as C |xi|^alpha for xi < 0
        {"power 2.5 from both edges",
         "param A = 0.7\nparam C = 0.2\nedges smooth smooth\n"
         "gap = power(2.5, C) + mirror(power(2.5, C))\n",
         2, [=](double x) { return C * (std::pow(std::abs(x), 2.5) + std::pow(std::abs(2 - x), 2.5)); }},
        {"centred hertz by a tilt",
         "param A = 0.3\nparam R = 2\nedges smooth smooth\ngap = hertz(R) + power(1, -a/(2*R))\n", 3,
         [](double x) { return (x * x - 3 * x) / 4; }},
        {"centred sympower 1", centred("sympower(1, C)"), 2, sym(1)},
        {"centred sympower 2", centred("sympower(2, C)"), 2, sym(2)},
        {"centred sympower 2.5", centred("sympower(2.5, C)"), 2, sym(2.5)},
        {"centred sympower 3", centred("sympower(3, C)"), 2, sym(3)},
        {"centred sympower 4", centred("sympower(4, C)"), 2, sym(4)},
        {"edge-aligned sympower 2", "param A = 0.3\nparam C = 0.7\nedges smooth smooth\ngap = sympower(2, C)\n", 2,
         [](double x) { return 0.7 * (x - 1) * (x - 1); }},
        {"flat_rounded", test::shipped_profile("flat_rounded.prof"), 12.4,
         [=](double x) { return pos(std::abs(x) - c / 2) * pos(std::abs(x) - c / 2) / (2 * Rs); }},
        {"flat_rounded_asym (solve)", test::shipped_profile("flat_rounded_asym.prof"), 12.4,
         [=](double x) {
             return pos(x - c / 2) * pos(x - c / 2) / (2 * R2) + pos(-c / 2 - x) * pos(-c / 2 - x) / (2 * R1);
         }},
    };
}

}  // namespace

TEST_CASE("the separation beyond each smooth edge equals an independent quadrature of Flamant's kernel") {
    // h(x) = (uz(a,x) - uz(a,xL)) + (z(x) - z(xL)) with uz(a,x) = -(A/pi) int p(a,t) ln|x - t| dt
    // (GSL's QAWS with the edges' algebraic weights; the log weight for the datum at xL), and z the
    // profile written out above, continued beyond the edges
    for (const SeparationCase& sc : separation_cases()) {
        const std::string name = sc.name;
        CAPTURE(name);
        test::Engine e(sc.text, {}, 17);
        const numeric a = test::Engine::q(sc.a);
        REQUIRE_NOTHROW(punchline::check_contact(*e.exact, a, 16));  // admissible (was refused: centred profiles)
        const double xl = e.exact->frame_x0(a).to_double(), xr = xl + sc.a;
        const double A = e.exact->compliance().to_double();
        const double al = e.profile.left == punchline::Edge::square ? -0.5 : 0.5;
        const double be = e.profile.right == punchline::Edge::square ? -0.5 : 0.5;
        // QAWS's Clenshaw-Curtis rules sample the ends themselves: p/weight is finite there, taken
        // 1e-12 a inside (the edge factor, or the smooth edge's slope of p/sqrt); the same shift off
        // a point where p is singular (a wedge's apex, which a Gauss-Kronrod node can hit)
        auto p_over_weight = [&](double t) {
            t = std::min(std::max(t, xl + 1e-12 * sc.a), xr - 1e-12 * sc.a);
            double p;
            try {
                p = e.exact->pressure_at(a, test::Engine::q(t)).to_double();
            } catch (const GiNaC::pole_error&) {
                p = e.exact->pressure_at(a, test::Engine::q(t + 1e-12 * sc.a)).to_double();
            }
            return p / (std::pow(t - xl, al) * std::pow(xr - t, be));
        };
        const double datum = test::integrate_log_weighted(p_over_weight, xl, xr, al, be, 1, 0, 1e-10);
        std::vector<numeric> xs;
        std::vector<double> want;
        double scale = 0;
        for (const double d : {0.05, 0.3, 1.0}) {
            std::vector<double> here;
            if (e.profile.left == punchline::Edge::smooth) here.push_back(xl - d * sc.a);
            if (e.profile.right == punchline::Edge::smooth) here.push_back(xr + d * sc.a);
            for (const double x : here) {
                const double I = test::integrate_weighted(
                    [&](double t) { return p_over_weight(t) * std::log(std::abs(x - t)); }, xl, xr, al, be, 1e-10);
                xs.push_back(test::Engine::q(x));
                want.push_back(-A / M_PI * (I - datum) + sc.z(x) - sc.z(xl));
                scale = std::max(scale, std::abs(sc.z(x) - sc.z(xl)));
            }
        }
        const std::vector<numeric> got = punchline::separation(*e.exact, a, xs);
        for (size_t i = 0; i < xs.size(); ++i) {
            CAPTURE(xs[i].to_double());
            CHECK(want[i] > 0);
            CHECK(std::abs(got[i].to_double() - want[i]) <= 1e-9 * scale);  // 10 digits, as the check resolves
        }
    }
}

namespace {
// what the checks read: every field, and the gap (the separation's z)
std::vector<punchline::FieldKind> checked_fields() {
    std::vector<punchline::FieldKind> f = test::all_fields;
    f.push_back(punchline::FieldKind::gap);
    return f;
}
}  // namespace

TEST_CASE("the compiled checks (a sweep's) agree with the exact ones, separation to 10 digits") {
    // the shipped profiles' built-in kernels; each separation against the exact backend's at points
    // beyond every smooth edge, and compiled_contact_problem admits what check_contact admits
    const std::vector<std::pair<std::string, double>> shipped = {
        {"hertz_edge.prof", 2}, {"rounded.prof", 2},         {"rounded_wedge.prof", 2},       {"power.prof", 2},
        {"sympower.prof", 2},   {"flat_rounded.prof", 12.4}, {"flat_rounded_asym.prof", 12.4}};
    for (const auto& [name, length] : shipped) {
        CAPTURE(name);
        test::Engine e(test::shipped_profile(name), {}, 17);
        const punchline::CompiledBackend b(*e.derivation, e.values, checked_fields());
        const numeric a = test::Engine::q(length);
        REQUIRE_NOTHROW(punchline::check_contact(*e.exact, a, 16));
        CHECK_FALSE(punchline::compiled_contact_problem(b, length, 16, true).has_value());
        const double xl = b.frame_x0(length), xr = xl + length;
        std::vector<double> xs;
        for (const double d : {0.01, 0.25, 1.0, 3.0}) {
            if (e.profile.left == punchline::Edge::smooth) xs.push_back(xl - d * length);
            if (e.profile.right == punchline::Edge::smooth) xs.push_back(xr + d * length);
        }
        std::vector<numeric> exact_x;
        for (const double x : xs) exact_x.push_back(test::Engine::q(x));
        const std::vector<numeric> want = punchline::separation(*e.exact, a, exact_x);
        std::vector<double> got(xs.size());
        b.separation_line(length, xs.data(), xs.size(), got.data());
        double scale = 0;
        for (const numeric& w : want) scale = std::max(scale, std::abs(w.to_double()));
        for (size_t i = 0; i < xs.size(); ++i) {
            CAPTURE(xs[i]);
            CHECK(std::abs(got[i] - want[i].to_double()) <= 1e-10 * scale);
        }
    }
}

TEST_CASE("the compiled checks refuse what the exact ones refuse, saying what fails") {
    test::KernelCache cache;
    // the sharp rounding beyond the smooth edge: the separation fails
    test::Engine e(
        "param A = 0.7\nparam C = 0.2\nparam b = 2.05\nparam R = 0.01\ngap = power(1.5, C) - rounded(b, R)\n", {}, 17);
    const punchline::CompiledBackend b(*e.derivation, e.values, checked_fields());
    const auto p = punchline::compiled_contact_problem(b, 2, 16, true);
    REQUIRE(p.has_value());
    CHECK(p->find("the separation condition fails") != std::string::npos);
    // a contact past where the rounding starts: the same check fails first, at the same point
    std::string exact;
    try {
        punchline::check_contact(*e.exact, numeric(21, 10), 16);
    } catch (const punchline::AdmissibilityError& x) {
        exact = x.what();
    }
    const auto q = punchline::compiled_contact_problem(b, 2.1, 16, true);
    REQUIRE(q.has_value());
    CHECK(*q == exact);
    // a 'solve' profile below its first contact: no load
    test::Engine s(test::shipped_profile("flat_rounded_asym.prof"), {}, 17);
    const punchline::CompiledBackend bs(*s.derivation, s.values, checked_fields());
    const auto none = punchline::compiled_contact_problem(bs, 9, 16, true);
    REQUIRE(none.has_value());
    CHECK(none->find("no load") != std::string::npos);
}
