// cauchy / dcauchy / cauchy_pv against GSL quadrature of their defining integrals,
// near the contact, on both sides of the cut, on the real axis off the contact, and far away.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>

#include "punchline/special.hpp"
#include "support/ginac_eval.hpp"
#include "support/quadrature.hpp"

using namespace GiNaC;
using punchline::cauchy;
using punchline::cauchy_pv;
using punchline::dcauchy;
using cd = std::complex<double>;

namespace {

struct Case {
    double b, a;
    std::vector<double> q;
};

double qpoly(const Case& c, double t) {
    double r = 0;
    for (size_t k = c.q.size(); k-- > 0;) r = r * t + c.q[k];
    return r;
}

lst coeffs(const Case& c) {
    lst l;
    for (double v : c.q) l.append(numeric(v));
    return l;
}

// int_b^a sqrt(t/(a-t)) q(t) / (t - zeta)^n dt, weight (a - t)^(-1/2) handled by QAWS
cd defining(const Case& c, cd zeta, int n) {
    return test::integrate_weighted_complex(
        [&](double t) { return std::sqrt(t) * qpoly(c, t) / std::pow(cd(t) - zeta, n); }, c.b, c.a, 0, -0.5, 1e-13);
}

const std::vector<Case> cases = {
    {0.0, 2.0, {0.0, 1.0 / 3.0}},        // Hertz slope x/R
    {1.2, 2.0, {-0.4, 1.0 / 3.0}},       // rounded edge (x - b)/R
    {0.5, 3.0, {1.0, -2.0, 0.5, 0.25}},  // general cubic, jump at b
    {1.999, 2.0, {-1.999, 1.0}},         // b -> a
    {1e-6, 2.0, {-1e-6, 1.0}},           // b -> 0
};

}  // namespace

TEST_CASE("cauchy equals its defining integral off the segment, both sides of the cut") {
    punchline::register_special_functions();
    Digits = 30;
    for (const Case& c : cases) {
        for (const cd& zeta : {cd(3, -1), cd(1, -0.5), cd(1, 0.5), cd(0.7 * c.a, -1e-3), cd(0.7 * c.a, 1e-3),
                               cd(-0.8, 0), cd(c.a + 0.4, 0), cd(0.2 * c.b, 0.0001), cd(-2, -5)}) {
            if (zeta.imag() == 0 && zeta.real() > 0 && zeta.real() < c.a) continue;
            CAPTURE(c.b);
            CAPTURE(zeta);
            const cd got = test::to_complex(cauchy(coeffs(c), c.b, c.a, test::num(zeta)));
            CHECK(test::rel_diff(got, defining(c, zeta, 1)) < 1e-10);
            const cd dgot = test::to_complex(dcauchy(coeffs(c), c.b, c.a, test::num(zeta)));
            if (std::abs(zeta.imag()) > 1e-2 || zeta.imag() == 0)  // quadrature of 1/(t-zeta)^2 needs distance
                CHECK(test::rel_diff(dgot, defining(c, zeta, 2)) < 1e-10);
        }
    }
}

TEST_CASE("cauchy far from the contact: asymptotic series, no cancellation") {
    punchline::register_special_functions();
    Digits = 30;
    for (const Case& c : cases) {
        for (const double& r : {3.5, 10.0, 1e3, 1e6}) {
            for (const double& ang : {-2.5, -1.0, 0.3, 3.14159}) {
                const cd zeta = std::polar(r * c.a, ang);
                CAPTURE(zeta);
                CHECK(test::rel_diff(test::to_complex(cauchy(coeffs(c), c.b, c.a, test::num(zeta))),
                                     defining(c, zeta, 1)) < 1e-10);
                CHECK(test::rel_diff(test::to_complex(dcauchy(coeffs(c), c.b, c.a, test::num(zeta))),
                                     defining(c, zeta, 2)) < 1e-10);
            }
        }
    }
}

TEST_CASE("near and far forms agree where they meet (|zeta| = 3a)") {
    punchline::register_special_functions();
    Digits = 40;
    const Case c = cases[2];
    for (const double& ang : {-2.0, -0.5, 1.0}) {
        const numeric in = test::num(std::polar(3 * c.a * (1 - 1e-9), ang));
        const numeric out = test::num(std::polar(3 * c.a * (1 + 1e-9), ang));
        const numeric d =
            ex_to<numeric>(cauchy(coeffs(c), c.b, c.a, in).evalf() - cauchy(coeffs(c), c.b, c.a, out).evalf());
        CHECK(abs(d).to_double() < 1e-7);  // the function moves ~1e-9 between the two points
    }
}

TEST_CASE("cauchy_pv equals the principal value on the segment, and the mean of both sides") {
    punchline::register_special_functions();
    Digits = 30;
    for (const Case& c : cases) {
        for (const double& f : {0.05, 0.3, 0.55, 0.8, 0.97, 0.9995}) {
            const double x = f * c.a;
            if (std::abs(x - c.b) < 1e-9) continue;
            CAPTURE(c.b);
            CAPTURE(x);
            // t = a - u^2 removes the root at t = a: PV int_0^sqrt(a-b) 2 sqrt(a-u^2) q(a-u^2)/(a-u^2-x) du
            const double uc = std::sqrt(c.a - x);
            const auto g = [&](double u) { return -2 * std::sqrt(c.a - u * u) * qpoly(c, c.a - u * u) / (uc + u); };
            const double U = std::sqrt(c.a - c.b), m = (uc + U) / 2;  // sqrt(t) end singularity at u = U
            const auto plain = [&](double u) { return g(u) / (u - uc); };
            const double want = (x > c.b) ? test::principal_value(g, 0, m, uc, 1e-12) + test::integrate(plain, m, U)
                                          : test::integrate(plain, 0, U);
            const double got = test::to_complex(cauchy_pv(coeffs(c), c.b, c.a, x)).real();
            CHECK(test::rel_diff(got, want, 1e-3) < 1e-10);
            if (x > c.b) {  // Re of the boundary values from either side
                const numeric eps = numeric(1, 1000000000) * numeric(1, 1000000000);
                const numeric I1 = ex_to<numeric>(I);
                const cd below = test::to_complex(cauchy(coeffs(c), c.b, c.a, numeric(x) - I1 * eps));
                const cd above = test::to_complex(cauchy(coeffs(c), c.b, c.a, numeric(x) + I1 * eps));
                CHECK(test::rel_diff(below.real(), got, 1e-3) < 1e-9);
                CHECK(test::rel_diff(above.real(), got, 1e-3) < 1e-9);
                CHECK(below.imag() == doctest::Approx(-above.imag()).epsilon(1e-8));
            }
        }
    }
}

TEST_CASE("at 50 digits cauchy, dcauchy and cauchy_pv equal their defining integrals by tanh-sinh") {
    punchline::register_special_functions();
    Digits = 50;
    struct Exact {
        numeric b, a;
        std::vector<numeric> q;
    };
    const numeric i = ex_to<numeric>(I);
    // the quadrature to 1e-48, and the functions held to 1e-45 of it
    const auto integral = [](const std::function<numeric(const numeric&)>& g, const numeric& lo, const numeric& hi) {
        return punchline::tanh_sinh(g, lo, hi, numeric(10).power(-48));
    };
    const std::vector<Exact> pieces = {{0, 2, {0, numeric(1, 3)}},
                                       {numeric(6, 5), 2, {numeric(-2, 5), numeric(1, 3)}},
                                       {numeric(1, 2), 3, {1, -2, numeric(1, 2), numeric(1, 4)}}};
    for (const Exact& c : pieces) {
        CAPTURE(c.b.to_double());
        lst ql;
        for (const numeric& v : c.q) ql.append(v);
        const auto weighted = [&](const numeric& t) {
            numeric r = 0;
            for (size_t k = c.q.size(); k-- > 0;) r = r * t + c.q[k];
            return sqrt(t / (c.a - t)) * r;
        };
        // off the segment: near it, on the real axis either side, beyond 3a (the far series)
        for (const numeric& z : {1 + i / 2, 3 - i, numeric(-4, 5), c.a + numeric(2, 5), 25 + 7 * i}) {
            CAPTURE(z.to_double());
            const numeric want = integral([&](const numeric& t) { return weighted(t) / (t - z); }, c.b, c.a);
            const numeric got = ex_to<numeric>(cauchy(ql, c.b, c.a, z).evalf());
            CHECK(abs(got - want).to_double() <= 1e-45 * abs(want).to_double());
            const numeric dwant =
                integral([&](const numeric& t) { return weighted(t) / ((t - z) * (t - z)); }, c.b, c.a);
            const numeric dgot = ex_to<numeric>(dcauchy(ql, c.b, c.a, z).evalf());
            CHECK(abs(dgot - dwant).to_double() <= 1e-45 * abs(dwant).to_double());
        }
        // on it: the principal value as the two sides outside (x - d, x + d) and the symmetric
        // difference inside, which is regular
        for (const numeric& f : {numeric(3, 10), numeric(17, 20)}) {
            const numeric x = c.b + (c.a - c.b) * f, d = std::min(x - c.b, c.a - x);
            CAPTURE(x.to_double());
            numeric want = integral([&](const numeric& u) { return (weighted(x + u) - weighted(x - u)) / u; }, 0, d);
            if (x - d > c.b) want += integral([&](const numeric& t) { return weighted(t) / (t - x); }, c.b, x - d);
            if (x + d < c.a) want += integral([&](const numeric& t) { return weighted(t) / (t - x); }, x + d, c.a);
            const numeric got = ex_to<numeric>(cauchy_pv(ql, c.b, c.a, x).evalf());
            CHECK(abs(got - want).to_double() <= 1e-45 * abs(want).to_double());
        }
        // at x = b > 0: finite where q(b) = 0 (a smooth profile), a logarithmic singularity where not
        numeric qb = 0;
        for (size_t k = c.q.size(); k-- > 0;) qb = qb * c.b + c.q[k];
        if (c.b.is_zero()) continue;
        if (qb.is_zero()) CHECK(is_a<numeric>(cauchy_pv(ql, c.b, c.a, c.b).evalf()));
        else CHECK_THROWS_AS(cauchy_pv(ql, c.b, c.a, c.b).evalf(), pole_error);
    }
}
