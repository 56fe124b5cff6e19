// Formula terms of the gap (theory.md §11): which are recognised as primitives, and the integrated
// ones against closed forms at 25 digits (a Taylor polynomial of the formula, recognised as a
// polynomial piece, agrees to far below that) and against their profile errors. Their fields
// against GSL quadrature of §2's integrals are among the cases of test_edge_aligned.cpp.
#include <doctest/doctest.h>

#include <sstream>

#include "punchline/errors.hpp"
#include "support/engine.hpp"

using GiNaC::numeric;
using punchline::Component;
using punchline::FieldKind;

namespace {

using Kind = Component::Kind;

std::vector<Kind> kinds(const std::string& text) {
    test::Engine e(text);
    std::vector<Kind> out;
    for (const Component& c : e.derivation->components()) out.push_back(c.kind);
    return out;
}

// 1 - cos(y) to degree 2n as a polynomial in y, in the profile language
std::string one_minus_cos_taylor(const std::string& y, int n) {
    std::ostringstream os;
    os << "(0";
    numeric f = 1;
    for (int k = 1; k <= n; ++k) {
        f *= numeric((2 * k - 1) * (2 * k));
        os << (k % 2 ? " + " : " - ") << "(" << y << ")^" << 2 * k << "/" << f;
    }
    os << ")";
    return os.str();
}

numeric rel(const numeric& x, const numeric& y) { return abs(x - y) / std::max(abs(y), numeric(1, 1000000)); }

const numeric tol = numeric(10).power(-24);

// The fields of two profiles at 25 digits: force, p'(s), pressure, edge factors, potential and its
// derivative on both sides of the contact and far from it.
void same_fields(test::Engine& formula, test::Engine& closed, const numeric& a) {
    for (const numeric& s : {a / 3, a * 9 / 10}) CHECK(rel(formula.exact->dforce(s), closed.exact->dforce(s)) < tol);
    CHECK(rel(formula.exact->force(a), closed.exact->force(a)) < tol);
    const auto kf = formula.exact->edge_factors(a), kc = closed.exact->edge_factors(a);
    CHECK(abs(kf.first - kc.first) < tol * (1 + abs(kc.first)));
    CHECK(abs(kf.second - kc.second) < tol * (1 + abs(kc.second)));
    const numeric x0 = formula.exact->frame_x0(a);
    for (const numeric& t : {numeric(1, 100), numeric(3, 10), numeric(1, 2), numeric(99, 100)}) {
        CAPTURE(t.to_double());
        CHECK(rel(formula.exact->pressure_at(a, x0 + a * t), closed.exact->pressure_at(a, x0 + a * t)) < tol);
    }
    const numeric i = GiNaC::ex_to<numeric>(GiNaC::I);
    for (const numeric& w : {a / 2 - i * a / 1000, a / 5 - i * a / 2, -a / 10 - i * a / 100, 3 * a - i * a,
                             a * 40 - i * a * 30, a / 2 + i * a / 1000}) {
        CAPTURE(w.real().to_double());
        CAPTURE(w.imag().to_double());
        CHECK(rel(formula.exact->potential_at(a, x0 + w), closed.exact->potential_at(a, x0 + w)) < tol);
        CHECK(rel(formula.exact->dpotential_at(a, x0 + w), closed.exact->dpotential_at(a, x0 + w)) < tol);
    }
}

}  // namespace

TEST_CASE("formula terms: polynomials and C xi^alpha take the primitives' closed forms, the rest is integrated") {
    const std::string head = "param A = 0.7\nparam R = 3\nparam C = 0.2\nparam L = 2\nparam k = 1/2\n";
    CHECK(kinds(head + "gap = xi^2/(2*R)") == std::vector<Kind>{Kind::piece});
    CHECK(kinds(head + "gap = C*xi^(5/2)") == std::vector<Kind>{Kind::power_hyp});
    CHECK(kinds(head + "gap = C*xi^k") == std::vector<Kind>{Kind::power_hyp});  // a parameter exponent, fixed
    CHECK(kinds(head + "gap = C*(1 - cos(xi/L))") == std::vector<Kind>{Kind::general});
    CHECK(kinds(head + "gap = C*abs(xi - a/2)^(3/2)") == std::vector<Kind>{Kind::sympower_hyp});
    CHECK(kinds(head + "gap = C*abs(a/2 - xi)^k") == std::vector<Kind>{Kind::sympower_hyp});
    CHECK(kinds(head + "frame x0 = -a/2\ngap = C*abs(x)^3") == std::vector<Kind>{Kind::piece, Kind::piece});
    CHECK(kinds(head + "gap = C*abs(xi - 1)^3") == std::vector<Kind>{Kind::general});  // not centred
    // |t|^2 is t^2 (the symbols are real; GiNaC's complex symbols would give t conjugate(t))
    CHECK(kinds(head + "gap = C*abs(xi - 1)^2 + xi^3") == std::vector<Kind>{Kind::piece});
    test::Engine squared(head + "gap = C*abs(xi - 1)^2");
    test::Engine plain(head + "gap = C*(xi - 1)^2");
    CHECK(squared.exact->force(2) == plain.exact->force(2));
    // |x|^(3/2) centred has the symmetric power law's numbers
    test::Engine sym(head + "frame x0 = -a/2\nedges smooth smooth\ngap = C*abs(x)^(3/2)");
    test::Engine prim(head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(3/2, C)");
    CHECK(sym.exact->force(3) == prim.exact->force(3));
    // one of each, and the constant dropped
    CHECK(kinds(head + "gap = 3 + xi^3 + C*xi^(3/2) + exp(xi/L)") ==
          std::vector<Kind>{Kind::power_hyp, Kind::piece, Kind::general});
    CHECK(kinds(head + "gap = hertz(R) + mirror(C*sin(xi/L))") == std::vector<Kind>{Kind::piece, Kind::general});
    // the punch-frame coordinate: x = x0 + xi
    test::Engine centred(head + "frame x0 = -a/2\nedges smooth smooth\ngap = x^2/(2*R)");
    REQUIRE(centred.derivation->components().size() == 1);
    const Component& c = centred.derivation->components()[0];
    CHECK(c.kind == Kind::piece);
    CHECK(c.q.nops() == 2);  // z' = (xi - a/2)/R
    // the centred cylinder: P = pi a^2 / (8 A R)
    const numeric P = centred.exact->force(3),
                  want = GiNaC::ex_to<numeric>((GiNaC::Pi * 9 / (8 * numeric(7, 10) * 3)).evalf());
    CHECK(rel(P, want) < numeric(10).power(-24));
}

TEST_CASE("formula terms: an integrated edge-aligned 1 - cos punch equals its Taylor polynomial to 25 digits") {
    // y = xi/L <= 1.25: degree 40 leaves 1.25^42/42! ~ 1e-47
    const std::string head = "param A = 0.7\nparam C = 0.2\nparam L = 2\n";
    test::Engine formula(head + "gap = C*(1 - cos(xi/L))");
    test::Engine closed(head + "gap = C*" + one_minus_cos_taylor("xi/L", 20));
    REQUIRE(formula.derivation->integrated_term());
    REQUIRE(!closed.derivation->integrated_term());
    CHECK(formula.derivation->abel_dforce());
    same_fields(formula, closed, numeric(5, 2));
}

TEST_CASE("formula terms: a centred, mirrored and moving 1 - cos punch with two smooth edges") {
    // centred in the punch frame (x = xi - a/2): the frame moves, so p'(s) is dP/da under the integral
    const std::string head = "param A = 0.7\nparam C = 0.2\nparam L = 2\nframe x0 = -a/2\nedges smooth smooth\n";
    test::Engine formula(head + "gap = C*(1 - cos(x/L))");
    test::Engine closed(head + "gap = C*" + one_minus_cos_taylor("x/L", 20));
    CHECK(!formula.derivation->abel_dforce());
    same_fields(formula, closed, numeric(5, 2));
    // the same punch written in the local coordinate, with a let for the centre
    test::Engine local(head + "let h = a/2\ngap = C*(1 - cos((xi - h)/L))");
    CHECK(rel(local.exact->force(2), closed.exact->force(2)) < tol);
}

TEST_CASE("formula terms: profile errors name the gap's line and column") {
    const std::string head = "param A = 0.7\nparam C = 0.2\n";
    auto error = [&](const std::string& gap) -> std::string {
        try {
            test::Engine e(head + gap, {{"a", 2}});
            e.exact->check_admissible(2);
        } catch (const punchline::ProfileError& err) {
            return err.what();
        }
        return "no error";
    };
    CHECK(error("gap = log(xi)") ==
          "test.prof:3:7: the formula term 'log(xi)' is not finite at the contact edge xi = 0");
    CHECK(error("gap = C*exp(1/(a - xi))").find("is not finite at the contact edge xi = a") != std::string::npos);
    CHECK(error("gap = 1/(xi - 1/3)").find("has no finite real value between xi = 0.328125 and 0.359375 (a pole)") !=
          std::string::npos);
    CHECK(error("gap = C*tan(xi)").find("(a pole)") != std::string::npos);
    CHECK(error("gap = sqrt(1 - xi)").find("has no finite real value at xi = 1.01562") != std::string::npos);
    CHECK(error("gap = xi*hertz(C)").find("a primitive's coefficient cannot depend on xi") != std::string::npos);
    CHECK(error("gap = hertz(xi)").find("a primitive's arguments cannot depend on xi") != std::string::npos);
    CHECK(error("gap = 3 + C").find("the gap has no shape") != std::string::npos);
    CHECK(error("gap = C*y").find("unknown name 'y'") != std::string::npos);
    CHECK(error("let q = xi\ngap = C").find("unknown name 'xi'") != std::string::npos);  // the gap's only
}
