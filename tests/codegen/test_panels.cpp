// The tables of panels of long lines (runtime/panels_double.hpp): their series against known
// antiderivatives, their refusal where an integrand is not smooth on a panel, and the compiled
// back end's long lines (which take them) against the same points marched a short line at a time,
// and the marches far out.
#include <doctest/doctest.h>

#include <cfloat>
#include <cmath>
#include <functional>
#include <random>

#include "../../src/codegen/runtime/simd_double.hpp"
#include "../../src/codegen/runtime/panels_double.hpp"
#include "../../src/codegen/runtime/march.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/mechanics.hpp"
#include "support/engine.hpp"

namespace rt = punchline_runtime;
using punchline::CompiledBackend;
using punchline::FieldKind;

namespace {

// the integrand g(x) at m points, as a march's integrand takes them
template <class G>
auto line_of(G g) {
    return [g](const double* x, double* v, size_t m) {
        for (size_t j = 0; j < m; ++j) v[j] = g(x[j]);
    };
}

// the worst difference of the table from `want` at n random points of [lo, hi], all held
template <class W>
double worst_error(const rt::AntiderivativeTable& table, double lo, double hi, const W& want, size_t n = 20000) {
    std::mt19937_64 gen(3);
    std::uniform_real_distribution<double> u(lo, hi);
    std::vector<double> x(n), v(n);
    std::vector<char> held(n);
    for (double& t : x) t = u(gen);
    table.evaluate(x.data(), n, v.data(), held.data(), {});
    double worst = 0;
    for (size_t i = 0; i < n; ++i) {
        REQUIRE(held[i]);
        worst = std::max(worst, std::abs(v[i] - want(x[i])));
    }
    return worst;
}

}  // namespace

TEST_CASE("a chain of panels is the antiderivative to rounding, halving or doubling towards a singular point") {
    const double hole = 1e-5;
    SUBCASE("cos between two singular points: sin") {
        std::vector<rt::AntiderivativePanel> panels;
        const std::vector<double> ends = rt::halving_ends(0.1, 3.0, hole);
        const rt::ChainEnd end =
            rt::chain_panels(line_of([](double x) { return std::cos(x); }), ends, true, 2.0, panels);
        CHECK(std::abs(end.value - (2.0 + std::sin(3.0) - std::sin(0.1))) <= 8 * DBL_EPSILON * 3);
        const rt::AntiderivativeTable t(panels);
        CHECK(worst_error(t, 0.1, 3.0, [](double x) { return 2.0 + std::sin(x) - std::sin(0.1); }) <=
              8 * DBL_EPSILON * 3);
    }
    SUBCASE("1/sqrt(x) outwards from 0: 2 sqrt(x), anchored at either end") {
        for (const double dir : {1.0, -1.0}) {
            CAPTURE(dir);
            std::vector<rt::AntiderivativePanel> panels;
            const std::vector<double> ends = rt::doubling_ends(dir * hole, dir, 10.0, hole);
            auto F = [dir](double x) { return dir * 2 * std::sqrt(dir * x); };  // the antiderivative
            const double near = dir * hole, far = dir > 0 ? ends.back() : ends.front();
            const rt::ChainEnd end = rt::chain_panels(line_of([dir](double x) { return 1 / std::sqrt(dir * x); }), ends,
                                                      dir > 0, F(near), panels);
            CHECK(end.meets(F(far)));
            const rt::AntiderivativeTable t(panels);
            CHECK(worst_error(t, std::min(near, dir * 10), std::max(near, dir * 10), F) <=
                  8 * DBL_EPSILON * 2 * std::sqrt(10));
        }
    }
    SUBCASE("a value at the far end that is off is not met") {
        std::vector<rt::AntiderivativePanel> panels;
        const rt::ChainEnd end = rt::chain_panels(line_of([](double x) { return std::exp(x); }),
                                                  rt::halving_ends(0.0, 1.0, hole), true, 1.0, panels);
        CHECK(end.meets(std::exp(1.0)));
        CHECK_FALSE(end.meets(std::exp(1.0) * (1 + 1e-12)));
    }
}

TEST_CASE("a chain refuses an integrand that is not smooth on its panels, and the table holds only its panels") {
    // a kink (|x - 0.3|) or a pole 1e-3 off the axis at 0.6, where the chain does not expect one: the
    // panels' tails do not fall below 32 ulps after three halvings, and nothing is appended
    auto kink = line_of([](double x) { return std::abs(x - 0.3); });
    auto pole = line_of([](double x) { return 1 / ((x - 0.6) * (x - 0.6) + 1e-6); });
    for (const bool with_kink : {true, false}) {
        CAPTURE(with_kink);
        std::vector<rt::AntiderivativePanel> panels;
        const std::vector<double> ends = rt::halving_ends(0.0, 1.0, 1e-5);
        const rt::ChainEnd end = with_kink ? rt::chain_panels(kink, ends, true, 0.0, panels)
                                           : rt::chain_panels(pole, ends, true, 0.0, panels);
        CHECK(std::isnan(end.value));
        CHECK_FALSE(end.meets(0.0));
        CHECK(panels.empty());
    }
    // points outside every panel (the holes, beyond the ends, NaN) are not held; a line out of
    // order is summed as one in order
    std::vector<rt::AntiderivativePanel> panels;
    rt::chain_panels(line_of([](double x) { return 3 * x * x; }), rt::halving_ends(0.0, 1.0, 1e-3), true, 0.0, panels);
    rt::chain_panels(line_of([](double x) { return 3 * x * x; }), rt::halving_ends(2.0, 3.0, 1e-3), true, 8.0, panels);
    const rt::AntiderivativeTable t(panels);
    const std::vector<double> x = {2.5, -0.1, 0.5, 1.5, NAN, 0.25, 3.5, 2.9, 0.9999, 2.0, 1.0};
    std::vector<double> v(x.size());
    std::vector<char> held(x.size());
    t.evaluate(x.data(), x.size(), v.data(), held.data(), {});
    for (size_t i = 0; i < x.size(); ++i) {
        CAPTURE(x[i]);
        const bool inside = (x[i] >= 0 && x[i] <= 1) || (x[i] >= 2 && x[i] <= 3);
        CHECK(bool(held[i]) == inside);
        if (inside) CHECK(std::abs(v[i] - x[i] * x[i] * x[i]) <= 8 * DBL_EPSILON * 27);
    }
}

TEST_CASE("a long line (a table of panels) equals its points marched a short line at a time") {
    // the force left of each point (ux under normal load with the coupling), uz outside the contact
    // and ux under tangential load (the march outside a* in the slip zones): lines of 20001 points
    // over a before the contact to a beyond it, with points within the tables' holes (next to the
    // edges, the kinks, the centre), in order and shuffled
    struct Case {
        std::string profile;
        double a;
    };
    const std::vector<Case> cases = {{test::shipped_profile("rounded.prof"), 2.5},
                                     {test::shipped_profile("sympower.prof"), 2.0},
                                     {test::shipped_profile("power.prof"), 2.0},
                                     {test::shipped_profile("flat_rounded.prof"), 12.4},
                                     {test::shipped_profile("flat_rounded_asym.prof"), 12.4}};
    for (const auto& [profile, a] : cases) {
        CAPTURE(profile);
        test::Engine e(profile, {{"a", test::Engine::q(a)}}, 20);
        const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::gap});
        const double x0 = k.frame_x0(a), astar = 0.87 * a, beta = 0.3, f = 0.4, xref = x0 + a / 3;
        std::vector<double> xs;
        for (int i = 0; i <= 20000; ++i) xs.push_back(x0 - a + 3 * a * i / 20000.0);
        std::vector<double> special = {0.0, a, a / 2};  // local positions the holes are about
        for (const GiNaC::numeric& b : e.exact->pressure_kinks(test::Engine::q(a)))
            special.push_back(b.to_double() - x0);
        const double xs0 = k.frame_x0(astar);
        special.push_back(xs0 - x0), special.push_back(xs0 + astar - x0);
        for (const double s : special)
            for (const double d : {-3e-5, -1e-6, -1e-9, 1e-9, 1e-6, 3e-5}) xs.push_back(x0 + s + d * a);
        std::sort(xs.begin(), xs.end());
        std::vector<double> shuffled = xs;
        std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(11));
        auto short_lines = [](const std::vector<double>& x, const auto& line) {  // below table_points each
            std::vector<double> out;
            for (size_t i = 0; i < x.size(); i += 2000) {
                const std::vector<double> part(x.begin() + long(i), x.begin() + long(std::min(x.size(), i + 2000)));
                const std::vector<double> v = line(part);
                out.insert(out.end(), v.begin(), v.end());
            }
            return out;
        };
        const std::vector<std::pair<const char*, std::function<std::vector<double>(const std::vector<double>&)>>>
            lines = {
                {"ux, normal load", [&](const std::vector<double>& x) { return k.ux_line(a, 0, 0, beta, x, xref); }},
                {"uz, normal load", [&](const std::vector<double>& x) { return k.uz_line(a, 0, 0, beta, x, xref); }},
                {"ux, tangential load",
                 [&](const std::vector<double>& x) { return k.ux_line(a, astar, f, beta, x, xref); }},
                {"uz, tangential load",
                 [&](const std::vector<double>& x) { return k.uz_line(a, astar, f, beta, x, xref); }}};
        for (const auto& [name, line] : lines) {
            CAPTURE(name);
            const std::vector<double> table = line(xs), marched = short_lines(xs, line), again = line(shuffled);
            double scale = 0;
            for (const double v : marched) scale = std::max(scale, std::abs(v));
            // both are within ~2e-14 of the scale of the exact values (the potentials' closed forms
            // in double), the table's panels within 32 ulps of its series: they agree to 5e-14
            double worst = 0, worst_shuffled = 0;
            size_t at_worst = 0;
            for (size_t i = 0; i < xs.size(); ++i)
                if (std::abs(table[i] - marched[i]) > worst) worst = std::abs(table[i] - marched[i]), at_worst = i;
            for (size_t i = 0; i < xs.size(); ++i) {
                const size_t j = size_t(std::lower_bound(xs.begin(), xs.end(), shuffled[i]) - xs.begin());
                worst_shuffled = std::max(worst_shuffled, std::abs(again[i] - table[j]));
            }
            CHECK(worst <= 5e-14 * scale);
            CHECK(worst_shuffled <= 1e-15 * scale);
            if (name[4] != 'n') continue;
            // under normal load, against the exact back end at 20 digits: every 2000th point and the worst
            std::vector<size_t> at = {at_worst};
            for (size_t i = 0; i < xs.size(); i += 2000) at.push_back(i);
            std::vector<GiNaC::numeric> qx;
            for (const size_t i : at) qx.push_back(test::Engine::q(xs[i]));
            punchline::ExactMechanics m(*e.exact);
            const GiNaC::numeric qa = test::Engine::q(a), qref = test::Engine::q(xref), qb = test::Engine::q(beta);
            const std::vector<GiNaC::numeric> exact =
                name[1] == 'z' ? m.uz_line(qa, std::nullopt, qx, qref, qb) : m.ux_line(qa, std::nullopt, qx, qref, qb);
            double off = 0;
            for (size_t k = 0; k < at.size(); ++k) off = std::max(off, std::abs(table[at[k]] - exact[k].to_double()));
            CHECK(off <= 1e-12 * scale);
        }
    }
}

TEST_CASE("uz far from the contact, to 1e300 a on either side: the march and the exact back end agree") {
    // a piece spanning decades: the march's panels were floored at 1e-15 of the piece, its square
    // edge's K / sqrt(d) was taken off (and added back) all the way out, the asymmetric profile's
    // potential underflowed from 1e210 a on, and the exact tanh-sinh did not converge over 300 decades
    struct Case {
        const char* name;
        double a;
    };
    for (const Case c :
         {Case{"rounded.prof", 2.5}, Case{"flat_rounded.prof", 12.4}, Case{"flat_rounded_asym.prof", 12.4}}) {
        CAPTURE(c.name);
        test::Engine e(test::shipped_profile(c.name), {{"a", test::Engine::q(c.a)}}, 20);
        const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::gap, FieldKind::force});
        const double x0 = k.frame_x0(c.a), xref = x0 + c.a / 3;
        std::vector<double> xs;
        for (const double d : {1e3, 1e10, 1e50, 1e300}) xs.push_back(x0 - d * c.a), xs.push_back(x0 + c.a + d * c.a);
        punchline::ExactMechanics m(*e.exact);
        std::vector<GiNaC::numeric> qx;
        for (const double x : xs) qx.push_back(test::Engine::q(x));
        const std::vector<GiNaC::numeric> exact =
            m.uz_line(test::Engine::q(c.a), std::nullopt, qx, test::Engine::q(xref));
        const std::vector<double> line = k.uz_line(c.a, 0, 0, 0, xs, xref);  // pieces from point to point
        for (size_t i = 0; i < xs.size(); ++i) {
            CAPTURE(xs[i]);
            const double want = exact[i].to_double(), one = k.uz_line(c.a, 0, 0, 0, {xs[i]}, xref)[0];
            CHECK(std::abs(one - want) <= 1e-12 * std::abs(want));  // alone: one piece from the edge
            CHECK(std::abs(line[i] - want) <= 1e-12 * std::abs(want));
        }
    }
}
