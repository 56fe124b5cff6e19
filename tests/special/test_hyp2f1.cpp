// hyp2f1 (Arb) against elementary closed forms, on both sides of its cut and at high precision.
#include <doctest/doctest.h>

#include <cmath>

#include "punchline/special.hpp"

using namespace GiNaC;
using punchline::hyp2f1;

namespace {

numeric value(const ex& e) { return ex_to<numeric>(e.evalf()); }

double rel(const ex& got, const ex& want) {
    const numeric g = value(got), w = value(want);
    return ex_to<numeric>(abs(g - w) / abs(w)).to_double();
}

const numeric i_unit = ex_to<numeric>(I);

}  // namespace

TEST_CASE("2F1(1,1;2;z) = -log(1-z)/z, principal branch on both sides of the cut [1, inf)") {
    punchline::register_special_functions();
    Digits = 40;
    for (const numeric& z : {numeric(1, 2), numeric(-3), numeric(2) + i_unit / 1000, numeric(2) - i_unit / 1000,
                             numeric(5) + 3 * i_unit, numeric(-7, 3) - 2 * i_unit}) {
        CAPTURE(z);
        CHECK(rel(hyp2f1(1, 1, 2, z), -log(1 - z) / z) < 1e-35);
    }
    // the two sides of the cut differ by the jump of the logarithm
    const numeric up = value(hyp2f1(1, 1, 2, numeric(2) + i_unit * numeric(1, 1000000)));
    const numeric dn = value(hyp2f1(1, 1, 2, numeric(2) - i_unit * numeric(1, 1000000)));
    CHECK(up.imag().to_double() == doctest::Approx(M_PI / 2).epsilon(1e-5));
    CHECK(dn.imag().to_double() == doctest::Approx(-M_PI / 2).epsilon(1e-5));
}

TEST_CASE("2F1(1/2,1/2;3/2;z^2) = asin(z)/z, at 100 digits") {
    punchline::register_special_functions();
    Digits = 100;
    for (const numeric& z : {numeric(3, 10), numeric(1, 3) + i_unit / 2, numeric(2) - i_unit}) {
        CAPTURE(z);
        CHECK(rel(hyp2f1(numeric(1, 2), numeric(1, 2), numeric(3, 2), z * z), asin(z) / z) < 1e-95);
    }
}

TEST_CASE("hyp2f1 stays symbolic, reduces at z = 0, and differentiates in z") {
    punchline::register_special_functions();
    Digits = 40;
    const symbol z("z");
    CHECK(is_a<function>(hyp2f1(numeric(3, 2), numeric(1, 2), numeric(5, 2), z)));
    CHECK(hyp2f1(2, 3, 4, 0) == 1);
    const ex f = hyp2f1(numeric(3, 2), numeric(1, 2), numeric(5, 2), z);
    const numeric z0 = numeric(3, 10) + i_unit / 5, h = numeric(1, 1000000000);
    const numeric fd = (value(f.subs(z == z0 + h)) - value(f.subs(z == z0 - h))) / (2 * h);
    CHECK(rel(f.diff(z).subs(z == z0), fd) < 1e-15);
}

TEST_CASE("hyp2f1 has a LaTeX printer") {
    std::ostringstream os;
    os << latex << hyp2f1(1, numeric(1, 2), numeric(3, 2), symbol("u"));
    CHECK(os.str().find("{}_2F_1") != std::string::npos);
}
