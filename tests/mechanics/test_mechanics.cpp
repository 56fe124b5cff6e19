// Mechanics (theory.md §2, §6, §7): stresses (Flamant, Hertz, surface values), tangential traction and
// force (quadrature, equilibrium), displacements (gap relation J7, displacement integral J20).
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <functional>
#include <sstream>

#include "punchline/mechanics.hpp"
#include "support/engine.hpp"
#include "support/quadrature.hpp"

using namespace GiNaC;
using punchline::ExactMechanics;
using punchline::Plane;
using punchline::Tangential;
using test::rel_diff;

namespace {

const numeric i_unit = ex_to<numeric>(I);

double d(const numeric& v) { return v.to_double(); }

}  // namespace

TEST_CASE("stresses from the potential of a point force are Flamant's") {
    Digits = 30;
    const numeric P = 3;
    for (const auto& [x, z] :
         {std::pair{numeric(1, 2), numeric(-1)}, {numeric(-2), numeric(-1, 3)}, {numeric(0), numeric(-5)}}) {
        const numeric w = x + i_unit * z;
        auto phi = [&](const numeric& v) { return i_unit * P / (2 * ex_to<numeric>(Pi.evalf()) * v); };
        const numeric dphi = -i_unit * P / (2 * ex_to<numeric>(Pi.evalf()) * w * w);
        const auto s = punchline::stresses_from_potential(w, phi(w), dphi, punchline::conj(phi(punchline::conj(w))), 0,
                                                          Plane::stress);
        const double r2 = d(x * x + z * z), dep = -d(z), X = d(x);
        const double k = -2 * d(P) / (M_PI * r2 * r2);
        CHECK(d(s.sigma_x) == doctest::Approx(k * X * X * dep).epsilon(1e-14));
        CHECK(d(s.sigma_z) == doctest::Approx(k * dep * dep * dep).epsilon(1e-14));
        CHECK(std::abs(d(s.tau_xz)) == doctest::Approx(std::abs(k * X * dep * dep)).epsilon(1e-14));
    }
}

TEST_CASE("surface values: sigma_z = -p and tau_xz = q in the contact, no traction outside") {
    const numeric a = numeric(124, 10), astar = numeric(116, 10), f = numeric(1, 2), nu = numeric(4999, 10000);
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    const Tangential t{astar, f};
    const numeric z = -numeric(1, 1000000000) / 1000000000;
    for (const numeric& x : {numeric(0), numeric(3), numeric(-11, 2), numeric(6)}) {
        CAPTURE(x);
        const auto s = m.stress(a, t, x, z, nu, Plane::strain);
        CHECK(rel_diff(d(s.sigma_z), -d(e.exact->pressure_at(a, x)), 1) < 1e-8);
        CHECK(rel_diff(d(s.tau_xz), d(m.traction(a, t, x)), 1) < 1e-8);
    }
    for (const numeric& x : {numeric(-7), numeric(65, 10), numeric(20)}) {
        const auto s = m.stress(a, t, x, z, nu, Plane::strain);
        CHECK(std::abs(d(s.sigma_z)) < 1e-8);
        CHECK(std::abs(d(s.tau_xz)) < 1e-8);
    }
}

TEST_CASE("Hertz line contact: maximum principal shear 0.30 p0 at depth 0.786 half-widths") {
    // sympower(2, 1/(2R)) is the full Hertz cylinder; p0 = p(0), half-width l = a/2
    const numeric a = 2, l = 1;
    test::Engine e("param A = 0.7\nparam R = 3\nframe x0 = -a/2\nedges smooth smooth\ngap = sympower(2, 1/(2*R))\n",
                   {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    const double p0 = d(e.exact->pressure_at(a, 0));
    CHECK(p0 == doctest::Approx(4 * d(e.exact->force(a)) / (M_PI * 2 * d(l))).epsilon(1e-14));  // p0 = 2P/(pi l)
    auto tau1 = [&](double depth) {
        const auto s = m.stress(a, std::nullopt, 0, -numeric(depth), 0, Plane::stress);
        return std::hypot(d(s.sigma_z - s.sigma_x) / 2, d(s.tau_xz));
    };
    double lo = 0.5, hi = 1.1;  // golden section for the maximum on the axis
    for (int i = 0; i < 40; ++i) {
        const double m1 = hi - 0.618 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
        (tau1(m1) < tau1(m2) ? lo : hi) = (tau1(m1) < tau1(m2) ? m1 : m2);
    }
    CHECK(lo == doctest::Approx(0.786).epsilon(2e-3));
    CHECK(tau1(lo) / p0 == doctest::Approx(0.3004).epsilon(1e-3));
}

TEST_CASE("far from the contact the stresses approach Flamant's") {
    const numeric a = numeric(124, 10);
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    const double P = d(e.exact->force(a));
    for (const double& r : {1e3, 1e5}) {
        const double x = 0.6 * r, dep = 0.8 * r;
        const auto s = m.stress(a, std::nullopt, numeric(x), -numeric(dep), numeric(4999, 10000), Plane::strain);
        const double k = -2 * P / (M_PI * r * r * r * r);
        CHECK(rel_diff(d(s.sigma_z), k * dep * dep * dep) < 10 * d(a) / r * d(a) / r + 1e-12);
        CHECK(rel_diff(d(s.sigma_x), k * x * x * dep) < 10 * d(a) / r * d(a) / r + 1e-12);
    }
}

TEST_CASE("traction and tangential force: growth superposition, equilibrium, a* -> a") {
    const numeric a = numeric(124, 10), f = numeric(1, 2);
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    for (const numeric& astar : {numeric(0), numeric(108, 10), numeric(116, 10)}) {
        const Tangential t{astar, f};
        CAPTURE(astar);
        // Q = f (P(a) - P(a*)) = int q dx over the contact (equilibrium)
        const double Q = d(m.tforce(a, t));
        const double intq = test::integrate([&](double x) { return d(m.traction(a, t, numeric(x))); }, -6.2, 0, 1e-11) +
                            test::integrate([&](double x) { return d(m.traction(a, t, numeric(x))); }, 0, 6.2, 1e-11);
        CHECK(rel_diff(Q, intq) < 1e-9);
        // q(x) = f int_{max(a*, 2|x|)}^{a} p'(s) / (pi sqrt(s^2/4 - x^2)) ds  (centred flat punches)
        for (const double& x : {0.0, 3.0, 5.7, -6.0}) {
            const double s0 = std::max({d(astar), 2 * std::abs(x), 10.0});
            const auto g = [&](double s) { return d(f) * e.dforce(s) / (M_PI * std::sqrt(s * s / 4 - x * x)); };
            const double q = test::integrate(g, s0, d(a), 1e-11);
            CHECK(rel_diff(d(m.traction(a, t, numeric(x))), q, 1e-6) < 1e-9);
            // stick zone |q| < f p, slip zone q = f p
            const double p = d(e.exact->pressure_at(a, numeric(x)));
            if (std::abs(x) < d(astar) / 2) CHECK(d(m.traction(a, t, numeric(x))) < d(f) * p);
            else CHECK(d(m.traction(a, t, numeric(x))) == doctest::Approx(d(f) * p).epsilon(1e-14));
        }
    }
    // a* -> a: the difference keeps its digits (converged as a difference)
    const numeric close = a - numeric(1, 1000000000000LL);
    const numeric q = m.traction(a, {close, f}, 0);
    Digits = 60;
    const numeric want = f * (e.exact->pressure_at(a, 0) - e.exact->pressure_at(close, 0));
    CHECK(abs(q - want).to_double() < 1e-17 * abs(want).to_double());
}

TEST_CASE("uz: the gap relation in the contact, the displacement integral J20 outside") {
    const numeric a = 2;
    test::Engine e("param A = 0.7\nparam R = 3\nparam b = 1.2\ngap = rounded(b, R)\n", {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    const double A = 0.7, R = 3, b = 1.2;
    for (const double& x : {0.3, 1.5, 1.99}) {
        const double z = x > b ? (x - b) * (x - b) / (2 * R) : 0;
        CHECK(d(m.uz(a, std::nullopt, numeric(x), 0)) == doctest::Approx(-z).epsilon(1e-15));
    }
    // J20: uz(a,x) - uz(a,0) = -(A/pi) int_0^{min(x,a)} p'(s) arccosh((2x - s)/s) ds   (x > 0)
    //                        = -(A/pi) int_0^a p'(s) arccosh((s - 2x)/s) ds           (x < 0)
    for (const double& x : {2.3, 4.0, 30.0, -0.5, -7.0}) {
        CAPTURE(x);
        const auto g = [&](double s) {
            const double arg = x > 0 ? (2 * x - s) / s : (s - 2 * x) / s;
            return e.dforce(s) * std::acosh(arg);
        };
        const double J20 = -A / M_PI * (test::integrate(g, b, d(a), 1e-12));  // p'(s) = 0 for s < b
        CHECK(rel_diff(d(m.uz(a, std::nullopt, numeric(x), 0)), J20) < 1e-10);
    }
}

TEST_CASE("uz of a flat punch (theory.md §1) and ux") {
    const numeric a = 2, P0 = 3;
    test::Engine e("param A = 0.7\nparam P0 = 3\nedges square square\ngap = flat(P0)\n", {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    for (const double& x : {-3.0, 2.5, 40.0}) {
        CAPTURE(x);
        const double want = -0.7 * 3 / M_PI * std::acosh(std::abs(2 * x - 2) / 2);
        CHECK(rel_diff(d(m.uz(a, std::nullopt, numeric(x), 1)), want) < 1e-15);
    }
    // ux = f (uz(a) - uz(a*)), with the same datum
    test::Engine h("param A = 0.7\nparam R = 3\ngap = hertz(R)\n", {{"a", a}}, 20);
    ExactMechanics mh(*h.exact);
    const Tangential t{numeric(1), numeric(3, 10)};
    const numeric x = 5, xref = 9;
    const numeric want = numeric(3, 10) * (mh.uz(a, std::nullopt, x, xref) - mh.uz(numeric(1), std::nullopt, x, xref));
    CHECK(abs(mh.ux(a, t, x, xref, 0) - want).to_double() < 1e-18 * abs(want).to_double());
}

TEST_CASE("displacements along a line equal the point-by-point values, zeros by symmetry included") {
    const numeric a = numeric(124, 10);
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    const std::vector<numeric> xs = {numeric(-50), numeric(-7), numeric(0), numeric(31, 5), numeric(9), numeric(50)};
    const Tangential t{numeric(116, 10), numeric(1, 2)};
    const std::vector<numeric> uz = m.uz_line(a, std::nullopt, xs, 50), ux = m.ux_line(a, t, xs, 50, 0);
    for (size_t k = 0; k < xs.size(); ++k) {
        CAPTURE(xs[k]);
        const numeric pu = m.uz(a, std::nullopt, xs[k], 50), px = m.ux(a, t, xs[k], 50, 0);
        CHECK(abs(uz[k] - pu).to_double() <= 1e-19 * abs(pu).to_double());
        CHECK(abs(ux[k] - px).to_double() <= 1e-19 * abs(px).to_double());
    }
    CHECK(uz[0].is_zero());  // -50 mirrors the datum at +50
    CHECK(ux[0].is_zero());
}

namespace {

// For the contact of length len: int p(len,t) ln|x - t| dt and F(x) = int_xL^x p dt by GSL's QAWS,
// with the edges' algebraic weights (and a log weight where x splits the contact), and the
// pressure from the closed forms (exact backend): independent of the engine's displacement routes.
struct FlamantIntegrals {
    test::Engine& e;
    double len;
    double xl() { return e.exact->frame_x0(test::Engine::q(len)).to_double(); }
    double weight_exponent(bool left) {
        return (left ? e.profile.left : e.profile.right) == punchline::Edge::square ? -0.5 : 0.5;
    }
    double p(double t) {
        try {
            return e.exact->pressure_at(test::Engine::q(len), test::Engine::q(t)).to_double();
        } catch (const GiNaC::pole_error&) {  // a Clenshaw-Curtis node on a square edge: its weight takes it
            return 0;
        }
    }
    // int_lo^hi p(t) g(t) dt, p's edge weights at the contact's ends; `log_end`: 1 for ln(t - lo), 2 for ln(hi - t)
    double integral(const std::function<double(double)>& g, double lo, double hi, int log_end = 0) {
        const double l = xl(), r = l + len;
        const double al = lo == l ? weight_exponent(true) : 0, be = hi == r ? weight_exponent(false) : 0;
        const double eps = 1e-12 * len;
        auto f = [&](double t) {
            t = std::min(std::max(t, lo + eps), hi - eps);  // the rule's end nodes: finite limits just inside
            return p(t) * g(t) / (std::pow(t - lo, al) * std::pow(hi - t, be));
        };
        return test::integrate_log_weighted(f, lo, hi, al, be, log_end == 1, log_end == 2, 1e-11);
    }
    double log_kernel(double x) {
        const double l = xl(), r = l + len;
        if (x <= l || x >= r) return integral([&](double t) { return std::log(std::abs(x - t)); }, l, r);
        return integral([](double) { return 1.0; }, l, x, 2) + integral([](double) { return 1.0; }, x, r, 1);
    }
    double force_left_of(double x) {
        const double l = xl(), r = l + len;
        if (x <= l) return 0;
        return integral([](double) { return 1.0; }, l, std::min(x, r));
    }
};

}  // namespace

TEST_CASE("surface displacements with the normal-tangential coupling equal Flamant's and Cerruti's") {
    // uz = -(A/pi) int p ln|x - t| dt + (beta A / 2) int q sign(x - t) dt,
    // ux = -(A/pi) int q ln|x - t| dt - (beta A / 2) int p sign(x - t) dt   (+ constants),
    // q = f (p(a) - p(a*)); beta A = (1 - 2 nu)(1 + nu)/E for a rigid punch in plane strain
    struct Case {
        std::string profile;
        double a, astar, beta;
    };
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\n";
    const double rigid_03 = 0.4 / 1.4;  // (1 - 2 nu) / (2 (1 - nu)), nu = 0.3
    const std::vector<Case> cases = {
        {test::shipped_profile("flat_rounded.prof"), 12.4, 10.8, rigid_03},
        {head + "gap = rounded(b, R)", 2.0, 1.5, rigid_03},
        {head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(2.5, C)", 2.0, 1.0, -0.2}};
    for (const Case& c : cases) {
        CAPTURE(c.profile);
        test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
        ExactMechanics m(*e.exact);
        const double A = e.exact->compliance().to_double(), f = 0.4, bA = c.beta * A;
        FlamantIntegrals on_a{e, c.a}, on_s{e, c.astar};
        const double x0 = on_a.xl(), xref = x0 + 2.5 * c.a;
        // both sides outside, inside the stick zone, in the slip zones
        const std::vector<double> xs = {x0 - 1.5 * c.a, x0 - 0.1 * c.a,  x0 + 0.03 * c.a,
                                        x0 + 0.4 * c.a, x0 + 0.97 * c.a, x0 + 1.2 * c.a};
        std::vector<numeric> qx;
        for (const double x : xs) qx.push_back(test::Engine::q(x));
        const Tangential t{test::Engine::q(c.astar), test::Engine::q(f)};
        const numeric beta = test::Engine::q(c.beta);
        const std::vector<numeric> uz = m.uz_line(test::Engine::q(c.a), t, qx, test::Engine::q(xref), beta);
        const std::vector<numeric> ux = m.ux_line(test::Engine::q(c.a), t, qx, test::Engine::q(xref), beta);
        const std::vector<numeric> ux_normal =
            m.ux_line(test::Engine::q(c.a), std::nullopt, qx, test::Engine::q(xref), beta);  // no tangential load
        const double La_ref = on_a.log_kernel(xref), Ls_ref = on_s.log_kernel(xref);
        const double Fa_ref = on_a.force_left_of(xref), Fs_ref = on_s.force_left_of(xref);
        double sz = 0, sx = 0;
        std::vector<std::array<double, 3>> want;
        for (const double x : xs) {
            const double dLa = on_a.log_kernel(x) - La_ref, dLs = on_s.log_kernel(x) - Ls_ref;
            const double dFa = on_a.force_left_of(x) - Fa_ref, dFs = on_s.force_left_of(x) - Fs_ref;
            want.push_back({-A / M_PI * dLa + bA * f * (dFa - dFs), -A / M_PI * f * (dLa - dLs) - bA * dFa, -bA * dFa});
            sz = std::max(sz, std::abs(want.back()[0]));
            sx = std::max(sx, std::abs(want.back()[1]));
        }
        for (size_t i = 0; i < xs.size(); ++i) {
            CAPTURE(xs[i]);
            CHECK(std::abs(uz[i].to_double() - want[i][0]) <= 1e-9 * sz);
            CHECK(std::abs(ux[i].to_double() - want[i][1]) <= 1e-9 * sx);
            CHECK(std::abs(ux_normal[i].to_double() - want[i][2]) <= 1e-9 * sx);
        }
    }
}

TEST_CASE("under a normal load alone, ux outside the contact is the classical (1 - 2 nu)(1 + nu) P / (2E) sign(x)") {
    // a rigid flat punch on nu = 0.3, E = 1000 (plane strain): ux(x) - ux(xref) = -beta A (F(x) - F(xref))
    const numeric E = 1000, nu = numeric(3, 10), a = 2;
    const numeric A = 2 * (1 - nu * nu) / E;
    std::ostringstream text;
    text << "param A = " << A << "\nparam P0 = 3\nedges square square\ngap = flat(P0)\n";
    test::Engine e(text.str(), {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    const numeric beta = (1 - 2 * nu) / (2 * (1 - nu));
    const std::vector<numeric> ux = m.ux_line(a, std::nullopt, {numeric(-5), numeric(7)}, numeric(50), beta);
    const double classical = ((1 - 2 * nu) * (1 + nu) * 3 / (2 * E)).to_double();  // |ux| each side
    CHECK(ux[0].to_double() == doctest::Approx(2 * classical).epsilon(1e-15));     // left: +, datum right: -
    CHECK(std::abs(ux[1].to_double()) < 1e-20);
}

TEST_CASE("the force left of a point just past a cut: continuous there, not a quadrature that fails") {
    // The force's quadrature cuts the contact at its centre and kinks and leaves out the nodes within
    // ~10^-(Digits-6) len of a cut. A point 1e-16 past one made a tiny last piece of which those nodes
    // were a sizeable share: it did not converge (flat_rounded_asym, ux under normal load with the
    // coupling at the double nearest its centre). Its tolerance is now relative to the whole force.
    const numeric a(62, 5);
    test::Engine e(test::shipped_profile("flat_rounded_asym.prof"), {{"a", a}}, 20);
    ExactMechanics m(*e.exact);
    const numeric x0 = e.exact->frame_x0(a), beta(3, 10);
    std::vector<numeric> cuts = {x0 + a / 2};
    for (const numeric& k : e.exact->pressure_kinks(a)) cuts.push_back(k);
    std::vector<numeric> xs;
    for (const numeric& c : cuts)
        for (const numeric& off : {numeric(0), numeric(1, 10).power(16), -numeric(1, 10).power(16)})
            xs.push_back(c + off);
    const std::vector<numeric> ux = m.ux_line(a, std::nullopt, xs, x0, beta);             // -beta A F(x): F(x0) = 0
    const double scale = std::abs(d(m.ux_line(a, std::nullopt, {x0 + a}, x0, beta)[0]));  // -beta A P
    for (size_t k = 0; k < xs.size(); k += 3) {
        CAPTURE(d(xs[k]));
        CHECK(std::abs(d(ux[k + 1] - ux[k])) <= 1e-15 * scale);  // p ~ P / a: 1e-16 moves F by ~1e-16 P / a
        CHECK(std::abs(d(ux[k + 2] - ux[k])) <= 1e-15 * scale);
    }
}
