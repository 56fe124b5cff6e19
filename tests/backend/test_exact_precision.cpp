// The exact back end keeps its promise of N correct digits at the extremes: b -> 0, b -> a,
// x -> 0, x -> a, x -> b, the far field, nu -> 1/2. Each value at 20 digits is compared with the
// same value at 80 digits; the bound enforced is a relative error below 1e-19 (all 20 digits right).
#include <doctest/doctest.h>

#include "support/engine.hpp"

using namespace GiNaC;

namespace {

const numeric I1 = ex_to<numeric>(I);

template <class F>
void same_digits(const std::string& profile, const punchline::ValueMap& values, F&& f) {
    test::Engine lo(profile, values, 20), hi(profile, values, 80);
    Digits = 35;
    const numeric v20 = f(*lo.exact);
    Digits = 95;
    const numeric v80 = f(*hi.exact);
    const double err = abs(v20 - v80).to_double() / std::max(abs(v80).to_double(), 1e-300);
    CAPTURE(err);
    CHECK(err < 1e-19);
}

std::string rounded(const std::string& b) {
    return "param A = 0.7\nparam R = 3\nparam b = " + b + "\ngap = rounded(b, R)\n";
}

}  // namespace

TEST_CASE("rounded punch with b -> 0 and b -> a") {
    for (const char* b : {"1e-12", "1e-6", "1.999999", "1.999999999999"}) {
        CAPTURE(b);
        const punchline::ValueMap v = {{"a", numeric(2)}};
        same_digits(rounded(b), v, [](punchline::ExactBackend& e) { return e.force(2); });
        same_digits(rounded(b), v, [](punchline::ExactBackend& e) { return e.edge_factors(2).first; });
        for (const numeric& x : {numeric(1, 1000000000), numeric(1), numeric(2) - numeric(1, 1000000000)})
            same_digits(rounded(b), v, [&](punchline::ExactBackend& e) { return e.pressure(x); });
        for (const numeric& w : {numeric(1) - I1 / 1000000, numeric(3) - I1})
            same_digits(rounded(b), v, [&](punchline::ExactBackend& e) { return e.potential(w.real(), w.imag()); });
    }
}

TEST_CASE("pressure at and near the start of a rounding (x -> b), and at the edges") {
    const punchline::ValueMap v = {{"a", numeric(2)}};
    const std::string p = rounded("1.2");
    for (const numeric& x :
         {numeric(6, 5), numeric(6, 5) + numeric(1, 1000000000000), numeric(6, 5) - numeric(1, 10000000000000),
          numeric(1, 1000000000000), numeric(2) - numeric(1, 1000000000000)})
        same_digits(p, v, [&](punchline::ExactBackend& e) { return e.pressure(x); });
}

TEST_CASE("potential and its derivative in the far field") {
    const punchline::ValueMap v = {{"a", numeric(2)}};
    for (const std::string& p : {rounded("1.2"), std::string("param A = 0.7\nparam C = 1\ngap = power(1.5, C)\n"),
                                 std::string("param A = 0.7\nparam C = 1\ngap = sympower(3, C) + power(4, C)\n")}) {
        for (const numeric& r : {numeric(1000), numeric(10000000000LL)}) {
            same_digits(p, v, [&](punchline::ExactBackend& e) { return e.potential(r, -r / 3); });
            same_digits(p, v, [&](punchline::ExactBackend& e) { return e.dpotential(-r, -r); });
        }
    }
}

TEST_CASE("the paper's punch at nu -> 1/2 and near first contact (a -> c)") {
    const std::string text = test::shipped_profile("flat_rounded.prof");
    for (const numeric& nu : {numeric(1, 2), numeric(4999, 10000)}) {
        const punchline::ValueMap v = {{"a", numeric(124, 10)}, {"nu", nu}};
        same_digits(text, v, [](punchline::ExactBackend& e) { return e.pressure(numeric(5)); });
        same_digits(text, v, [](punchline::ExactBackend& e) { return e.pressure(numeric(0)); });
        same_digits(text, v, [](punchline::ExactBackend& e) { return e.force(numeric(10) + numeric(1, 1000000)); });
    }
}
