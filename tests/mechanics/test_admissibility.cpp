// The contact checks (src/mechanics/admissibility.cpp): p'(s) >= 0, p >= 0 and the separation
// condition, including a 'solve' profile whose contacts begin at a finite length.
#include <doctest/doctest.h>

#include "punchline/admissibility.hpp"
#include "punchline/errors.hpp"
#include "support/engine.hpp"

using GiNaC::numeric;

TEST_CASE("a 'solve' profile: the separation quadrature over s starts where its solve interval opens") {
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
    test::Engine e("param A = 0.7\nparam C = 0.2\nparam b = 2.05\nparam R = 0.01\ngap = power(1.5, C) - rounded(b, R)\n",
                   {}, 20);
    CHECK_THROWS_WITH_AS(punchline::check_contact(*e.exact, numeric(2), 16),
                         doctest::Contains("the separation condition fails"), punchline::AdmissibilityError);
    // without the rounding it holds
    test::Engine plain("param A = 0.7\nparam C = 0.2\ngap = power(1.5, C)\n", {}, 20);
    CHECK(punchline::check_contact(*plain.exact, numeric(2), 16).separation_points == 4);
}
