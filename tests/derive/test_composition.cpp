// Composition (theory.md §4, §5): mirror rules, the regularising flat punch, symmetric power
// laws (A.10-A.16), the paper's symmetric flat rounded punch, and the non-symmetric punch solved for
// its unknown. Checked against independent forms and quadrature.
#include <doctest/doctest.h>

#include <set>
#include <tuple>

#include <cmath>
#include <sstream>

#include "punchline/errors.hpp"
#include "support/engine.hpp"
#include "support/quadrature.hpp"

using cd = std::complex<double>;
using GiNaC::numeric;
using test::rel_diff;

namespace {

// phi(w) = (1/(2 pi i)) int p(t)/(t - w) dt over the contact (x0, x0 + a), from the engine's pressure
// (in 16 pieces: the pressure has points of infinite slope where roundings start)
cd cauchy_of_pressure(test::Engine& e, double x0, double a, cd w) {
    auto f = [&](double t) { return e.pressure(t) / (t - w) / cd(0, 2 * M_PI); };
    cd total = 0;
    const int n = 16;
    for (int i = 0; i < n; ++i) {
        const double lo = x0 + a * i / n, hi = x0 + a * (i + 1) / n;
        total += cd(test::integrate([&](double t) { return f(t).real(); }, lo, hi, 1e-12),
                    test::integrate([&](double t) { return f(t).imag(); }, lo, hi, 1e-12));
    }
    return total;
}

}  // namespace

TEST_CASE("mirror rules: p2(a,x) = p1(a,a-x), phi2(a,w) = -phi1(a,a-w), edge factors swapped") {
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\n";
    const punchline::ValueMap at = {{"a", numeric(2)}};
    test::Engine e1(head + "gap = rounded(b, R)", at);
    test::Engine e2(head + "edges smooth square\ngap = mirror(rounded(b, R))", at);
    for (const double& x : {0.1, 0.5, 0.79, 1.3, 1.9}) CHECK(rel_diff(e2.pressure(x), e1.pressure(2 - x)) < 1e-15);
    for (const cd& w : {cd(3, -1), cd(1, -0.5), cd(0.3, -1e-3), cd(-4, -2)}) {
        CAPTURE(w);
        // phi1 at 2 - w lies in the upper half plane: the closed form's continuation off [0, a]
        const cd phi1 = e1.raw(punchline::FieldKind::potential, e1.derivation->w, test::Engine::num(cd(2, 0) - w));
        CHECK(rel_diff(e2.phi(w), -phi1) < 1e-15);
        // independent: the mirrored potential is the Cauchy integral of the mirrored pressure
        CHECK(rel_diff(e2.phi(w), cauchy_of_pressure(e2, 0, 2, w)) < 1e-9);
    }
    CHECK(e2.edges(2).first == 0);
    CHECK(e2.edges(2).second == doctest::Approx(e1.edges(2).first).epsilon(1e-15));
    CHECK(rel_diff(e2.force(2), e1.force(2)) < 1e-15);
}

TEST_CASE("a mirrored primitive under 'square smooth': regularised by a flat punch, checked by the direct form") {
    // z = (a - x)^2/(2R) on (0, a): the gap moves with a, so p'(s) is dP/da
    const double a = 2, A = 0.7, R = 3;
    test::Engine e("param A = 0.7\nparam R = 3\ngap = mirror(hertz(R))", {{"a", numeric(a)}});
    CHECK_FALSE(e.derivation->abel_dforce());
    const auto slope = [&](double t) { return -(a - t) / R; };
    for (const double& x : {0.05, 0.5, 1.0, 1.7, 1.99}) {
        CAPTURE(x);
        const double uc = std::sqrt(a - x), U = std::sqrt(a), m = 0.5 * (uc + U);
        const auto g = [&](double u) { return -2 * std::sqrt(a - u * u) * slope(a - u * u) / (uc + u); };
        const double pv = test::principal_value(g, 0, m, uc, 1e-11) +
                          test::integrate([&](double u) { return g(u) / (u - uc); }, m, U, 1e-12);
        CHECK(rel_diff(e.pressure(x), std::sqrt((a - x) / x) / (M_PI * A) * pv, 1e-2) < 1e-9);  // p = 0 at x = a/2
    }
    CHECK(e.edges(a).second == 0);
    // P = (1/A) int sqrt(x) z'/sqrt(a-x) dx, here negative: the punch touches at its far edge only
    const double P = test::integrate([&](double x) { return std::sqrt(x / (a - x)) * slope(x); }, 0, a, 1e-12) / A;
    CHECK(rel_diff(e.force(a), P) < 1e-10);
    // p'(s) = dP/da by central differences of the engine's own force
    const double h = 1e-4;
    CHECK(rel_diff(e.dforce(1.5), (e.force(1.5 + h) - e.force(1.5 - h)) / (2 * h)) < 1e-7);
}

TEST_CASE("flat_rounded.prof: the paper's forces (theory.md §5) and Ciavarella's closed form, 35 digits") {
    const std::string text = test::shipped_profile("flat_rounded.prof");
    test::Engine e(text);
    CHECK(rel_diff(e.force(10.8), 9.13305783679221) < 1e-13);
    CHECK(rel_diff(e.force(11.6), 26.5074382580304) < 1e-13);
    CHECK(rel_diff(e.force(12.4), 49.9061136779996) < 1e-13);
    // P = 2 P1 - P3 in Ciavarella's form: (l^2/(2AR)) (pi - 2 phi0 - sin 2 phi0)
    using namespace GiNaC;
    Digits = 50;
    const numeric c = 10, R = 80, nu = numeric(4999, 10000), E = 1000, A = 2 * (1 - nu * nu) / E;
    for (const numeric& a : {numeric(108, 10), numeric(124, 10), numeric(30)}) {
        test::Engine ea(text, {{"a", a}}, 40);
        const numeric l = a / 2, h = c / 2;
        const ex phi0 = asin(h / l);
        const ex P = l * l / (2 * A * R) * (Pi - 2 * phi0 - sin(2 * phi0));
        const numeric got = ea.exact->force(a);
        CHECK(abs(got - ex_to<numeric>(P.evalf())).to_double() < 1e-35 * got.to_double());
        auto ciavarella = [&](const numeric& x) -> numeric {
            const ex ph = asin(x / l);
            ex br = (Pi - 2 * phi0) * cos(ph);
            if (abs(x) == h)  // the two logarithms diverge with opposite signs: their limit
                br += sin(phi0) * (log(abs(sin(2 * phi0))) + log(abs(tan(phi0))) - log(numeric(2)));
            else
                br += sin(ph) * log(abs(sin(ph + phi0) / sin(ph - phi0))) +
                      sin(phi0) * log(abs(tan((ph + phi0) / 2) * tan((ph - phi0) / 2)));
            return ex_to<numeric>((l / (Pi * A * R) * br).evalf());
        };
        for (const numeric& x : {numeric(0), numeric(1, 2), numeric(3), numeric(-49, 10), h, -h,
                                 h + numeric(1, 1000000), l - numeric(1, 1000), -l + numeric(1, 100000)}) {
            CAPTURE(x);
            const numeric p = ea.exact->pressure(x);
            const numeric want = ciavarella(x);
            CHECK(abs(p - want).to_double() < 1e-33 * (1 + abs(want).to_double()));
        }
        CHECK(ea.exact->pressure(l).is_zero());
        CHECK(ea.exact->pressure(-l).is_zero());
        const auto k = ea.exact->edge_factors(a);
        CHECK(k.first.is_zero());
        CHECK(k.second.is_zero());
    }
    Digits = 25;
    CHECK(e.derivation->residual_vanishes_symbolically());
}

TEST_CASE("flat_rounded.prof: growth superposition of centred flat punches and the potential") {
    // p(a,x) = int_{2|x|}^{a} p'(s) ds / (pi sqrt(s^2/4 - x^2)): centred flat punches of width s
    const double a = 12.4;
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", test::Engine::q(a)}});
    CHECK_FALSE(e.derivation->abel_dforce());
    for (const double& x : {0.0, 2.0, 5.0, 5.9, -6.0}) {
        CAPTURE(x);
        const double s0 = std::max(2 * std::abs(x), 10.0);  // no growth below the flat length c = 10
        const auto f = [&](double s) { return e.dforce(s) / (M_PI * std::sqrt(s / 2 + std::abs(x))) * std::sqrt(2.0); };
        const double p =
            s0 > 2 * std::abs(x)
                ? test::integrate([&](double s) { return f(s) / std::sqrt(s - 2 * std::abs(x)); }, s0, a, 1e-12)
                : test::integrate_weighted(f, s0, a, -0.5, 0, 1e-12);
        CHECK(rel_diff(e.pressure(x), p) < 1e-9);
    }
    for (const cd& w : {cd(0, -1), cd(5, -0.01), cd(-7, -0.5), cd(100, -50)}) {
        CAPTURE(w);
        CHECK(rel_diff(e.phi(w), cauchy_of_pressure(e, -a / 2, a, w)) < 1e-9);
    }
}

TEST_CASE("flat_rounded.prof: the growth density p'(s) = dP/da, also just past the flat (b -> a)") {
    // p'(s) comes from the master integrals' own derivatives (closed_forms.cpp); central
    // differences of the engine's force are an independent route (truncation ~ (h/(s - c))^2)
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {}, 30);
    for (const auto& [s, h, bound] : {std::tuple{12.4, 1e-4, 1e-8}, std::tuple{10.5, 1e-4, 1e-7},
                                      std::tuple{10.01, 1e-6, 1e-7}, std::tuple{10.0001, 1e-8, 1e-7}}) {
        CAPTURE(s);
        const double up = s + h, down = s - h;  // their difference is exact, 2 h only to rounding
        CHECK(rel_diff(e.dforce(s), (e.force(up) - e.force(down)) / (up - down)) < bound);
    }
}

TEST_CASE("p'(start + sigma): the growth density in the offset from each width where a term starts") {
    // dforce_from_start substitutes s = start + sigma term by term, one density per distinct
    // width: each must equal p'(s) there, on both sides of it (0 below the first), to 30 digits
    const std::string head = "param A = 0.7\nparam R = 3\nparam R2 = 5\nparam b = 1.2\nparam b2 = 1.5\n";
    struct Case {
        std::string text;
        std::set<double> starts;  // the distinct widths (GiNaC's term order varies from run to run)
    };
    const std::vector<Case> cases = {
        {test::shipped_profile("flat_rounded.prof"), {10}},
        {head + "gap = rounded(b, R)", {1.2}},
        {head + "gap = rounded(b, R) + rounded(b, R2)/2", {1.2}},
        {head + "gap = rounded(b, R) + rounded(b2, R2)/2", {1.2, 1.5}},
        // a Hertzian term on from s = 0 and a rounding from b
        {test::shipped_profile("rounded_wedge.prof"), {1.2}},
    };
    for (const Case& c : cases) {
        CAPTURE(c.text);
        test::Engine e(c.text, {}, 30);
        const auto from_start = e.derivation->dforce_from_start();
        REQUIRE(from_start.has_value());
        GiNaC::exmap at;
        for (const auto& p : e.profile.params) at[p.symbol] = p.value;
        auto value = [&](const GiNaC::ex& v) { return GiNaC::ex_to<numeric>(v.subs(at)); };
        std::set<double> starts;
        for (const GiNaC::ex& w : from_start->starts) starts.insert(value(w).to_double());
        CHECK(starts == c.starts);
        CHECK(starts.size() == from_start->starts.size());
        // each term points at the density of its own width (none for a width 0)
        const auto lines = e.derivation->dforce_switch_on();
        REQUIRE(from_start->start_of_term.size() == lines.size());
        for (size_t k = 0; k < lines.size(); ++k) {
            const int j = from_start->start_of_term[k];
            if (value(lines[k]->root).is_zero()) CHECK(j == -1);
            else CHECK((j >= 0 && value(from_start->starts[j]) == value(lines[k]->root)));
        }
        auto sum = [&](const punchline::GatedSum& terms, const GiNaC::symbol& v, const numeric& value) {
            at[v] = value;
            numeric total = 0;
            for (const auto& t : terms)
                if (GiNaC::ex_to<numeric>(t.gate.subs(at).evalf()).is_positive())
                    total += GiNaC::ex_to<numeric>(t.value.subs(at).evalf());
            return total;
        };
        const long digits = GiNaC::Digits;
        GiNaC::Digits = 40;
        const double first = *starts.begin();  // the smallest width
        for (size_t j = 0; j < from_start->starts.size(); ++j) {
            const numeric start = value(from_start->starts[j]);
            for (const numeric& sigma : {numeric(1, 1000000000), numeric(1, 1000), numeric(3, 2), numeric(-1, 1000),
                                         numeric(-1, 1000000000)}) {
                CAPTURE(j);
                CAPTURE(sigma.to_double());
                const numeric want =
                    sum(e.derivation->field(punchline::FieldKind::dforce), e.derivation->s, start + sigma);
                const numeric got = sum(from_start->densities[j], e.derivation->sigma, sigma);
                CHECK(abs(got - want).to_double() <= 1e-30 * abs(want).to_double());
                // below the first width nothing is on, unless a term is on from 0
                const bool from_zero = std::find(from_start->start_of_term.begin(), from_start->start_of_term.end(),
                                                 -1) != from_start->start_of_term.end();
                if (start.to_double() == first && sigma.is_negative() && !from_zero) CHECK(got.is_zero());
            }
        }
        GiNaC::Digits = digits;
    }
    // hertz: from 0 only; a 'solve' profile has no growth route
    for (const char* name : {"hertz_edge.prof", "flat_rounded_asym.prof"}) {
        CAPTURE(name);
        test::Engine e(test::shipped_profile(name));
        CHECK_FALSE(e.derivation->dforce_from_start().has_value());
    }
}

TEST_CASE("symmetric power law (A.10-A.16) against the direct symmetric forms") {
    const double A = 0.7, C = 0.2, l = 1.0, a = 2 * l;
    for (const double& alpha : {1.0, 2.0, 3.0, 2.5, 0.6}) {
        CAPTURE(alpha);
        std::ostringstream prof;
        prof << "param A = 0.7\nparam C = 0.2\nparam alpha = " << alpha << "\nframe x0 = -a/2\nedges smooth smooth\n"
             << "gap = sympower(alpha, C)\n";
        test::Engine e(prof.str(), {{"a", numeric(a)}});
        const auto slope = [&](double t) { return alpha * C * std::pow(std::abs(t), alpha - 1) * (t < 0 ? -1 : 1); };
        // P = (1/A) int_{-l}^{l} t z'(t) / sqrt(l^2 - t^2) dt
        const double P =
            2 / A * test::integrate_weighted([&](double t) { return t * slope(t) / std::sqrt(l + t); }, 0, l, 0, -0.5);
        CHECK(rel_diff(e.force(a), P) < 1e-10);
        const auto k = e.edges(a);
        CHECK(std::abs(k.first) < 1e-20);
        CHECK(std::abs(k.second) < 1e-20);
        for (const double& x : {0.1, 0.45, 0.8, -0.3, 0.99}) {
            // (for alpha < 1, z' is infinite at t = 0, which QAWC cannot integrate; there the
            // pressure is checked through the potential below, against A.14)
            if (alpha < 1) break;
            CAPTURE(x);
            // p = (1/(pi A)) sqrt(l^2 - x^2) PV int z'(t)/(sqrt(l^2-t^2)(t - x)) dt, t = l sin(theta);
            // z' jumps at t = 0 for odd alpha: PV on the half containing the pole, plain on the other
            const double thc = std::asin(x / l);
            const auto gs = [&](double th) { return slope(l * std::sin(th)) * (th - thc) / (l * std::sin(th) - x); };
            const auto plain = [&](double th) { return slope(l * std::sin(th)) / (l * std::sin(th) - x); };
            const double pv =
                x > 0
                    ? test::principal_value(gs, 0, M_PI / 2, thc, 1e-10) + test::integrate(plain, -M_PI / 2, 0, 1e-12)
                    : test::principal_value(gs, -M_PI / 2, 0, thc, 1e-10) + test::integrate(plain, 0, M_PI / 2, 1e-12);
            CHECK(rel_diff(e.pressure(x), std::sqrt(l * l - x * x) / (M_PI * A) * pv) < 1e-9);
        }
        if (alpha == 1.0) {  // wedge: phi = i P/(2 pi l) arcsin(l/w) in the centred frame
            for (const cd& w : {cd(0.3, -0.2), cd(2, -1), cd(-0.7, -0.01)}) {
                const cd want = cd(0, 1) * P / (2 * M_PI * l) * std::asin(l / w);
                CHECK(rel_diff(e.phi(w), want) < 1e-10);
                CHECK(rel_diff(e.dphi(w), -cd(0, 1) * P / (2 * M_PI * w * std::sqrt(w - l) * std::sqrt(w + l))) <
                      1e-10);
            }
        }
        for (const cd& w : {cd(0.2, -0.3), cd(-0.9, -0.01), cd(4, -2)}) {
            CAPTURE(w);
            CHECK(rel_diff(e.phi(w), cauchy_of_pressure(e, -l, a, w)) < 1e-9);
        }
    }
}

TEST_CASE("flat_rounded_asym.prof: the solved unknown cancels both edge singularities") {
    const std::string text = test::shipped_profile("flat_rounded_asym.prof");
    test::Engine e(text);
    double last = 0;
    for (const double& a : {10.5, 11.0, 12.4, 14.0}) {
        CAPTURE(a);
        const auto k = e.edges(a);
        CHECK(k.first == 0);
        CHECK(k.second == 0);
        const double P = e.force(a);
        CHECK(P > last);
        last = P;
        const double b1 = e.exact->unknown(test::Engine::q(a)).to_double();
        CHECK(b1 > 10);
        CHECK(b1 < a);
    }
    // equal radii: the unknown reproduces the symmetric punch
    test::Engine sym(text, {{"R2", numeric(80)}});
    CHECK(rel_diff(sym.force(12.4), 49.9061136779996) < 1e-12);
    CHECK(std::abs(sym.exact->unknown(numeric(62, 5)).to_double() - 11.2) < 1e-14);
    // p'(s) (implicit derivative through the unknown) equals dP/da
    const double h = 1e-5;
    CHECK(rel_diff(e.dforce(12.0), (e.force(12.0 + h) - e.force(12.0 - h)) / (2 * h)) < 1e-8);
    // the pressure vanishes like sqrt at both contact edges, and equals the growth superposition
    const double a = 12.4;
    test::Engine ea(text, {{"a", test::Engine::q(a)}});
    const double x0 = ea.exact->frame_x0(test::Engine::q(a)).to_double();
    for (const double& d : {1e-4, 1e-6}) {
        CHECK(ea.pressure(x0 + d) / std::sqrt(d) ==
              doctest::Approx(ea.pressure(x0 + 100 * d) / std::sqrt(100 * d)).epsilon(1e-2));
        CHECK(ea.pressure(x0 + a - d) / std::sqrt(d) ==
              doctest::Approx(ea.pressure(x0 + a - 100 * d) / std::sqrt(100 * d)).epsilon(1e-2));
    }
    for (const cd& w : {cd(0, -1), cd(6, -0.05), cd(-30, -20)}) {
        CAPTURE(w);
        CHECK(rel_diff(ea.phi(w), cauchy_of_pressure(ea, x0, a, w)) < 1e-9);
    }
    // growth: p(a,x) = int p'(s) flat_{contact(s)}(x) ds over the s whose contact covers x
    for (const double& x : {0.0, 4.0, -5.5}) {
        CAPTURE(x);
        auto edges_at = [&](double s) {
            const double xs = e.exact->frame_x0(test::Engine::q(s)).to_double();
            return std::pair{xs, xs + s};
        };
        // first s whose contact contains x (bisection; contacts are nested)
        double lo = 10 + 1e-12, hi = a;
        auto covers = [&](double s) {
            auto [l, r] = edges_at(s);
            return l < x && x < r;
        };
        if (!covers(lo)) {
            for (int i = 0; i < 200; ++i) {
                const double mid = 0.5 * (lo + hi);
                (covers(mid) ? hi : lo) = mid;
            }
        }
        const double s0 = covers(lo) ? lo : hi;
        const double p = test::integrate(
            [&](double s) {
                auto [l, r] = edges_at(s);
                return e.dforce(s) / (M_PI * std::sqrt((x - l) * (r - x)));
            },
            s0, a, 1e-11);
        CHECK(rel_diff(ea.pressure(x), p) < 1e-8);
    }
}

TEST_CASE("'square square' adds the written flat punch; impossible 'smooth smooth' is refused") {
    const std::string head = "param A = 0.7\nparam R = 3\nparam P0 = 2\n";
    const punchline::ValueMap at = {{"a", numeric(2)}};
    test::Engine plain(head + "gap = hertz(R)", at);
    test::Engine both(head + "edges square square\ngap = hertz(R) + flat(P0)", at);
    for (const double& x : {0.2, 1.0, 1.8})
        CHECK(rel_diff(both.pressure(x), plain.pressure(x) + 2 / (M_PI * std::sqrt(x * (2 - x)))) < 1e-15);
    CHECK(rel_diff(both.force(2), plain.force(2) + 2) < 1e-15);
    CHECK(both.edges(2).second == doctest::Approx(2 / (M_PI * std::sqrt(2.0))).epsilon(1e-15));
    // flat() under 'square smooth' carries no force (a flat punch cannot have a smooth edge)
    test::Engine gone(head + "gap = hertz(R) + flat(P0)", at);
    CHECK(rel_diff(gone.force(2), plain.force(2)) < 1e-15);

    test::Engine bad(head + "edges smooth smooth\ngap = hertz(R)", at);
    CHECK_FALSE(bad.derivation->residual_vanishes_symbolically());
    CHECK_THROWS_AS(bad.force(2), punchline::AdmissibilityError);
    CHECK_THROWS_WITH_AS(bad.pressure(1), doctest::Contains("'edges smooth smooth' cannot hold at a = 2"),
                         punchline::AdmissibilityError);
}

TEST_CASE("a punch that keeps its shape as the contact grows, and ones that do not") {
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\nparam c = 1\n";
    auto fixed = [&](const std::string& body) {
        test::Engine e(head + body, {{"a", numeric(2)}});
        return e.derivation->punch_fixed_in_frame();
    };
    CHECK(fixed("gap = hertz(R)"));
    CHECK(fixed("gap = rounded(b, R)"));
    CHECK(fixed("frame x0 = -a/2\nedges smooth smooth\ngap = sympower(2.5, C)"));
    CHECK(fixed("frame x0 = -a/2\nedges smooth smooth\ngap = sympower(3, C)"));  // pieces from b = 0 and a/2
    CHECK(
        fixed("let h = (a + c)/2\nframe x0 = -a/2\nedges smooth smooth\ngap = rounded(h, R) + mirror(rounded(h, R))"));
    // a rounding attached to the moving right edge, a flat length that grows with a, a rounding
    // whose start is fixed in the local frame while the frame moves
    CHECK_FALSE(fixed("gap = power(3, C) + mirror(rounded(b, R))/4"));
    CHECK_FALSE(fixed("gap = rounded(a/2, R)"));
    CHECK_FALSE(fixed("frame x0 = -a/2\nedges smooth smooth\ngap = rounded(b, R) + mirror(rounded(b, R))"));
    // the unknown of a 'solve' profile moves with a and is not symbolic in it
    CHECK_FALSE(
        fixed("solve u in (c, a)\nframe x0 = c/2 - u\nedges smooth smooth\n"
              "gap = rounded(u, R) + mirror(rounded(c + a - u, R))"));
}
