// Compiled kernels against the exact back end (differential), and the run-time compile cache.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cfloat>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "punchline/compiled_backend.hpp"
#include "punchline/mechanics.hpp"
#include "../../src/codegen/kernel_generator.hpp"
#include "../../src/codegen/runtime/simd_double.hpp"
#include "../../src/codegen/runtime/gauss_legendre.hpp"
#include "../../src/codegen/runtime/growth_double.hpp"
#include "../../src/codegen/runtime/coulomb.hpp"
#include "../../src/codegen/runtime/panels_double.hpp"
#include "../../src/codegen/runtime/march.hpp"
#include "../../src/codegen/runtime/mechanics_double.hpp"
#include "support/compiled.hpp"
#include "support/engine.hpp"

using namespace GiNaC;
using punchline::CompiledBackend;
using punchline::FieldKind;
using cd = std::complex<double>;

namespace {

const auto& all = test::all_fields;
using Cache = test::KernelCache;

// every module exports the runtime's loops at its SIMD set (the back end falls back to
// libpunchline's baseline copies, silently, where one is missing)
void check_lane_entry_points(const punchline::KernelLibrary& lib) {
    for (const std::string& name : punchline::lane_entry_names()) {
        CAPTURE(name);
        CHECK(lib.symbol(name.c_str()) != nullptr);
    }
}

}  // namespace

TEST_CASE("compiled kernels equal the exact back end to 1e-12 of each field's scale") {
    Cache cache;
    struct Case {
        std::string profile;
        double a;
        std::vector<double> starts = {};  // punch-frame points where a rounding starts (tested next to them)
    };
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\n";
    const std::vector<Case> cases = {
        {head + "gap = hertz(R)", 2.0},
        {head + "gap = rounded(b, R)", 2.0},
        {head + "gap = hertz(R) - rounded(b, R)", 3.0},
        {head + "gap = power(1.5, C)", 2.0},
        {head + "gap = power(3, C) + mirror(rounded(b, R))/4", 2.0},
        {head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(2.5, C)", 2.0},
        {head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(3, C)", 2.0},
        {test::shipped_profile("flat_rounded.prof"), 12.4},
        // a 'solve' profile: its unknown solved in double; far out a product of its closed form
        // underflowed (1e-210 * 1e-105 before a 1e105) from 1e210 a on (a = 24: the force is also
        // checked at a / 2, which must be past the flat length 10)
        {test::shipped_profile("flat_rounded_asym.prof"), 24},
        // the extremes of where a rounding starts: b -> 0, b -> a (the contact just past it; the
        // fields come from the growth there, whose p'(s) kernel is printed in stable forms; for
        // flat_rounded p'(s) is the growth density from the master integrals' derivatives). Right
        // at the start the fields scale like a power of a - b: the growth integrals take p'(s)
        // at s = b + sigma from a kernel in sigma itself (a width s formed in double next to b
        // would carry ulp(a)/(a - b) of the fields: 2e-11 at a = c (1 + 1e-6))
        {head + "gap = rounded(1e-8, R)", 2.0},
        {head + "gap = rounded(b, R)", 1.2 * (1 + 1e-3), {1.2}},
        // (b exact in double: b's own rounding would move the start by ulp(b), which the fields
        // feel as ulp(b)/(a - b), as any program that takes b as a double would)
        {head + "param b2 = 1.25\ngap = rounded(b2, R)", 1.25 * (1 + 1e-6), {1.25}},
        {head + "param b2 = 1.25\ngap = rounded(b2, R)", 1.25 * (1 + 1e-9), {1.25}},
        // two roundings from different widths: the growth starts at the smaller one
        {head + "param b2 = 1.25\nparam b3 = 1.5\ngap = rounded(b2, R) + rounded(b3, 5)/2", 1.25 * (1 + 1e-6), {1.25}},
        {head + "param b2 = 1.25\nparam b3 = 1.5\ngap = rounded(b3, R)/2 + rounded(b2, 5)", 1.25 * (1 + 1e-9), {1.25}},
        {test::shipped_profile("flat_rounded.prof"), 10 * (1 + 1e-2), {-5, 5}},
        {test::shipped_profile("flat_rounded.prof"), 10 * (1 + 1e-4), {-5, 5}},
        {test::shipped_profile("flat_rounded.prof"), 10 * (1 + 1e-6), {-5, 5}},
        {test::shipped_profile("flat_rounded.prof"), 10 * (1 + 1e-9), {-5, 5}},
    };
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> u(0, 1);
    for (const Case& c : cases) {
        CAPTURE(c.profile);
        // both back ends see the same inputs: the double a, exactly (near an edge the pressure is
        // ill-conditioned in a itself, which is not what this test measures)
        test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
        CompiledBackend k(*e.derivation, e.values, all);
        const double x0 = e.exact->frame_x0(numeric(c.a)).to_double();
        // pressure: random points and the extremes (edges, where a rounding starts)
        std::vector<double> xs = {x0 + 0.5 * c.a};
        for (double d = 1e-2; d > 1e-11; d /= 10) {
            xs.push_back(x0 + d * c.a);
            xs.push_back(x0 + c.a * (1 - d));
        }
        for (const double b : c.starts)  // the edge's distance nearly closes as the growth runs back to its start
            for (const double d : {0.0, -1e-12, 1e-12, -1e-9, 1e-9, -1e-6, 1e-6})
                if (b + d * c.a > x0 && b + d * c.a < x0 + c.a) xs.push_back(b + d * c.a);
        for (int i = 0; i < 400; ++i) xs.push_back(x0 + c.a * u(rng));
        // potentials: random points below the surface, near it, and far away
        std::vector<cd> ws = {cd(x0 + 0.3 * c.a, -1e-6 * c.a), cd(x0 - 0.2 * c.a, -1e-3), cd(1e4 * c.a, -3e3 * c.a)};
        for (double d = 1e-3; d > 1e-10; d /= 10)  // around both contact edges, inside and outside
            for (const double edge : {x0, x0 + c.a})
                for (const cd off : {cd(d, -d), cd(-d, -d), cd(0, -d), cd(d, -1e-3 * d), cd(-d, -1e-3 * d)})
                    ws.push_back(edge + c.a * off);
        for (int i = 0; i < 150; ++i) ws.push_back(cd(x0 + c.a * (3 * u(rng) - 1), -c.a * 2 * u(rng) - 1e-3));
        for (int i = 0; i < 50; ++i)  // close below the surface, log-uniform depth
            ws.push_back(cd(x0 + c.a * (1.4 * u(rng) - 0.2), -c.a * std::pow(10.0, -9 * u(rng))));
        // far out, where the closed forms' products of powers of w under- or overflow (phi' at 1e300 a
        // is 1e-600: 0 in double; the check is then that the compiled value is 0 too)
        for (const double d : {1e10, 1e29, 1e31, 1e100, 1e160, 1e220, 1e300})
            for (const cd dir : {cd(1, -1e-9), cd(-0.6, -0.8), cd(0, -1)}) ws.push_back(x0 + c.a * d * dir);
        test::check_fields(e, k, c.a, xs, ws);
    }
}

TEST_CASE("a job asking for the force alone gets p'(s) for its short-growth route") {
    // run-time kernels hold only the fields a job asks for (and what their routes need): just
    // past a growth start the force comes from int p'(s) ds, not from its cancelling closed form
    Cache cache;
    const std::string text = "param A = 0.7\nparam R = 3\nparam b = 1.25\ngap = rounded(b, R)\n";
    const double a = 1.25 * (1 + 1e-9);
    test::Engine e(text, {{"a", test::Engine::q(a)}}, 20);
    const CompiledBackend k(*e.derivation, e.values, {FieldKind::force});
    CHECK(std::abs(k.force(a) - e.force(a)) <= 1e-12 * std::abs(e.force(a)));
}

TEST_CASE("the compile cache: miss, hit, invalidation by a changed profile or generator, a broken compiler") {
    Cache cache;
    const std::string prof = "param A = 0.7\nparam R = 3\ngap = hertz(R)\n";
    test::Engine e(prof, {{"a", numeric(2)}});
    const CompiledBackend first(*e.derivation, e.values, {FieldKind::force});
    CHECK_FALSE(first.library().from_cache());
    CHECK(std::filesystem::exists(first.library().path()));
    check_lane_entry_points(first.library());
    const CompiledBackend second(*e.derivation, e.values, {FieldKind::force});
    CHECK(second.library().from_cache());
    CHECK(second.library().path() == first.library().path());
    // parameter values are kernel inputs, not part of the key
    test::Engine e2(prof, {{"a", numeric(2)}, {"R", numeric(5)}});
    const CompiledBackend third(*e2.derivation, e2.values, {FieldKind::force});
    CHECK(third.library().from_cache());
    CHECK(third.force(2) == doctest::Approx(e2.force(2)).epsilon(1e-14));
    // a changed profile is a new library
    test::Engine e3("param A = 0.7\nparam R = 3\ngap = rounded(1, R)\n", {{"a", numeric(2)}});
    const CompiledBackend fourth(*e3.derivation, e3.values, {FieldKind::force});
    CHECK_FALSE(fourth.library().from_cache());
    CHECK(fourth.library().path() != first.library().path());
    // no temporaries are left in the cache: libraries and their sources
    for (const auto& f : std::filesystem::directory_iterator(cache.dir))
        CHECK((f.path().extension() == ".so" || f.path().extension() == ".cpp"));
    // the generator's bytes are part of the key: the same generator elsewhere is a hit, one with
    // a changed byte (a rebuilt generator whose version was not bumped) a new library
    const std::filesystem::path same = cache.dir / "generator-same", changed = cache.dir / "generator-changed";
    std::filesystem::copy_file(punchline::KernelLibrary::generator(), same);
    std::filesystem::copy_file(same, changed);
    std::ofstream(changed, std::ios::app) << '\n';
    setenv("PUNCHLINE_GENERATOR", same.c_str(), 1);
    const CompiledBackend fifth(*e.derivation, e.values, {FieldKind::force});
    CHECK(fifth.library().from_cache());
    setenv("PUNCHLINE_GENERATOR", changed.c_str(), 1);
    const CompiledBackend sixth(*e.derivation, e.values, {FieldKind::force});
    CHECK_FALSE(sixth.library().from_cache());
    CHECK(sixth.force(2) == first.force(2));
    unsetenv("PUNCHLINE_GENERATOR");
    // a broken compiler is reported with its output
    setenv("PUNCHLINE_CXX", "/bin/false", 1);
    test::Engine e4("param A = 0.7\nparam R = 3\ngap = rounded(1.5, R)\n", {{"a", numeric(2)}});
    CHECK_THROWS_WITH(CompiledBackend(*e4.derivation, e4.values, {FieldKind::force}),
                      doctest::Contains("compiling the generated kernels failed (/bin/false, exit status 1)"));
    unsetenv("PUNCHLINE_CXX");
}

TEST_CASE("generated code uses generator identifiers only") {
    Cache cache;
    // a parameter name that would be C++ if pasted: never appears in the source
    test::Engine e("param A = 0.7\nparam system = 3\ngap = hertz(system)\n", {{"a", numeric(2)}});
    const std::string src = punchline::generate_kernels(*e.derivation, {FieldKind::pressure});
    CHECK(src.find("system") == std::string::npos);
    CHECK(src.find("P1") != std::string::npos);
}

TEST_CASE("shipped profiles use the kernels built into the library; a changed profile does not") {
    Cache cache;
    setenv("PUNCHLINE_CXX", "/bin/false", 1);  // any run-time compile would fail
    const std::vector<std::pair<std::string, double>> shipped_profiles = {
        {"hertz_edge.prof", 2.0}, {"rounded.prof", 2.0},       {"rounded_wedge.prof", 3.0},     {"power.prof", 2.0},
        {"sympower.prof", 2.0},   {"flat_rounded.prof", 12.4}, {"flat_rounded_asym.prof", 12.4}};
    CHECK(punchline::builtin_kernel_profiles().size() == shipped_profiles.size());
    for (const auto& [name, a] : shipped_profiles) {
        CAPTURE(name);
        test::Engine e(test::shipped_profile(name), {{"a", test::Engine::q(a)}}, 20);
        const CompiledBackend k(*e.derivation, e.values, all);
        CHECK(k.library().builtin());
        check_lane_entry_points(k.library());
        const double x0 = e.exact->frame_x0(test::Engine::q(a)).to_double();
        const double scale = std::abs(e.pressure(x0 + 0.5 * a));
        for (const double t : {0.1, 0.5, 0.77})
            CHECK(std::abs(k.pressure_at(a, x0 + t * a) - e.pressure(x0 + t * a)) <= 1e-12 * scale);
        const cd w(x0 + 0.3 * a, -0.2 * a);
        CHECK(std::abs(k.potential_at(a, w) - e.phi(w)) <= 1e-12 * std::abs(e.phi(w)));
        CHECK(std::abs(k.force(a) - e.force(a)) <= 1e-12 * e.force(a));
    }
    CHECK((!std::filesystem::exists(cache.dir) || std::filesystem::is_empty(cache.dir)));  // nothing compiled
    // an edited profile text needs its own kernels (and here the compiler fails)
    test::Engine edited(test::shipped_profile("hertz_edge.prof") + "\n# edited\n", {{"a", numeric(2)}});
    CHECK_THROWS_WITH(CompiledBackend(*edited.derivation, edited.values, all), doctest::Contains("compiling"));
    // so does a shipped profile whose compliance a scene's material replaces (a 'let A' becomes a
    // parameter: the kernels' parameter list changes)
    punchline::Profile p = punchline::parse_profile(test::shipped_profile("flat_rounded.prof"), "flat_rounded.prof");
    p.set_compliance(numeric(1, 500));
    punchline::Derivation d(p, {});
    CHECK_THROWS_WITH(CompiledBackend(d, {{"a", numeric(12)}}, all), doctest::Contains("compiling"));
    unsetenv("PUNCHLINE_CXX");
}

TEST_CASE("compiled traction and tangential force as the stick zone closes, a* -> a: 1e-12 of their scale") {
    Cache cache;
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\n";
    struct Case {
        std::string profile;
        double a;
        bool growth = true;  // Q by the growth from a* to a: 1e-12 of Q itself; else of f P(a)
    };
    const std::vector<Case> cases = {
        {head + "gap = hertz(R)", 2.0},
        {head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(2.5, C)", 2.0},
        {test::shipped_profile("flat_rounded.prof"), 12.4},
        // a and a* right at the growth start (p(a*) = 0 once a* < c)
        {test::shipped_profile("flat_rounded.prof"), 10 * (1 + 1e-6)},
        // a flat punch of the profile's own: no growth route (it missed the flat's pressure, 7%)
        {head + "param P0 = 0.5\nedges square square\ngap = hertz(R) + flat(P0)", 2.0, false}};
    for (const auto& [profile, a, growth] : cases) {
        CAPTURE(profile);
        test::Engine e(profile, {{"a", test::Engine::q(a)}}, 20);
        punchline::ExactMechanics m(*e.exact);
        const CompiledBackend k(*e.derivation, e.values, {FieldKind::pressure, FieldKind::force});
        const double force = e.exact->force(test::Engine::q(a)).to_double();
        const double x0 = e.exact->frame_x0(test::Engine::q(a)).to_double();
        for (double gap = 1e-2; gap > 1e-11; gap /= 10) {
            const double astar = a * (1 - gap), f = 0.4;
            const double x0s = e.exact->frame_x0(test::Engine::q(astar)).to_double();
            CAPTURE(gap);
            // inside the stick zone, next to its edges, in the slip zone
            std::vector<double> xs = {x0s + 0.5 * astar,        x0s + 1e-3 * astar,
                                      x0s + astar * (1 - 1e-3), x0s + astar * (1 - 0.3 * gap),
                                      x0 + a * (1 - 0.5 * gap), x0s + 0.3 * gap * astar};
            std::vector<std::pair<double, double>> qs;
            double scale = 0;
            for (const double x : xs) {
                const double want =
                    m.traction(test::Engine::q(a), {test::Engine::q(astar), test::Engine::q(f)}, test::Engine::q(x))
                        .to_double();
                qs.emplace_back(k.traction_at(a, astar, f, x), want);
                scale = std::max(scale, std::abs(want));
            }
            for (size_t i = 0; i < qs.size(); ++i) {
                CAPTURE(xs[i]);
                CHECK(std::abs(qs[i].first - qs[i].second) <= 1e-12 * scale);
            }
            const double Q = m.tforce(test::Engine::q(a), {test::Engine::q(astar), test::Engine::q(f)}).to_double();
            CHECK(std::abs(k.tforce(a, astar, f) - Q) <= 1e-12 * (growth ? std::abs(Q) : f * force));
        }
    }
}

TEST_CASE("compiled stresses at the extremes: near the edges, deep, nu -> 1/2, plane stress, a* -> a") {
    Cache cache;
    const double a = 12.4;
    test::Engine e(test::shipped_profile("flat_rounded.prof"), {{"a", test::Engine::q(a)}}, 20);
    const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::dpotential});
    const std::vector<cd> points = {
        {0, -1}, {6.2 - 1e-6, -1e-6}, {-6.2 + 1e-9, -1e-9}, {6.2 + 1e-4, -1e-5}, {3, -0.01}, {0, -500}, {40, -3}};
    // just below the surface beside the contact, where |phi| is 1e6 times the stresses (its
    // imaginary part, the surface slope): Phibar + Phi must cancel before the small terms join.
    // (Not held with a* -> a: there phi(a) - phi(a*) cancels too, 1e-8 of these local values.)
    std::vector<cd> beside = points;
    for (const cd w : {cd(1e3, -1e-4), cd(-300, -1e-6), cd(20, -1e-7), cd(1e5, -1e-5)}) beside.push_back(w);
    struct Load {
        double nu;
        bool strain;
        double astar;
    };
    for (const auto& [nu, strain, astar] : {Load{0.5, true, 0}, Load{0.5, true, 10.8}, Load{0.5, true, a * (1 - 1e-9)},
                                            Load{0.4999, true, 10.8}, Load{0.3, false, 10.8}})
        test::check_stresses(e, k, a, astar, nu, strain, astar < a * (1 - 1e-6) ? beside : points);
}

TEST_CASE("compiled surface displacements equal the exact ones: uz and ux along lines") {
    Cache cache;
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\n";
    struct Case {
        std::string profile;
        double a, astar;
        bool every_datum = true;  // else the datum outside on the right only, and no points 1e-9 a from the edges
    };
    // square edges left, right, off the frame's origin, in a frame that follows the punch; smooth
    // edges with and without a growth route (a tilted Hertz profile moves in its frame)
    const std::vector<Case> cases = {
        {head + "gap = hertz(R)", 2.0, 1.2},
        {head + "gap = rounded(b, R)", 2.0, 1.5},
        {head + "gap = rounded(b, R)", 2.5, 2.0},  // the reported case: ~1e-10 off left of the square edge
        {head + "frame x0 = 0.7\ngap = rounded(b, R)", 2.5, 2.0},
        {head + "edges smooth square\ngap = mirror(rounded(b, R))", 2.5, 2.0},
        {head + "frame x0 = -a\nedges smooth square\ngap = mirror(rounded(b, R))", 2.5, 2.0},
        {head + "edges smooth smooth\ngap = hertz(R) + power(1, -a/(2*R))", 2.5, 2.0},
        {head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(2.5, C)", 2.0, 1.0},
        {test::shipped_profile("flat_rounded.prof"), 12.4, 10.8, false},  // (the exact lines take ~10 s here)
        {test::shipped_profile("flat_rounded.prof"), 12.4, 12.4 * (1 - 1e-6), false}};
    for (const Case& c : cases) {
        CAPTURE(c.profile);
        CAPTURE(c.a);
        CAPTURE(c.astar);
        test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
        punchline::ExactMechanics m(*e.exact);
        const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::gap});
        const double x0 = e.exact->frame_x0(test::Engine::q(c.a)).to_double();
        // outside on both sides (next to the edges and far), inside
        std::vector<double> xs = {x0 - 5 * c.a,   x0 - 0.3 * c.a,        x0 - 1e-6 * c.a, x0 + 0.2 * c.a,
                                  x0 + 0.7 * c.a, x0 + c.a * (1 + 1e-6), x0 + 1.4 * c.a,  x0 + 4 * c.a};
        if (c.every_datum) xs.insert(xs.end(), {x0 - 1e-9 * c.a, x0 + c.a * (1 + 1e-9)});
        // the datum outside on either side, at the left edge (exactly: 0.7 is not a double), inside
        std::vector<double> datums = {x0 + 3 * c.a};
        if (c.every_datum) datums.insert(datums.end(), {x0 - 2 * c.a, x0, x0 + 0.4 * c.a});
        std::vector<numeric> qx;
        for (const double x : xs) qx.push_back(test::Engine::q(x));
        for (const double x : datums)
            qx.push_back(x == x0 ? e.exact->frame_x0(test::Engine::q(c.a)) : test::Engine::q(x));
        // exact lines once, against the first datum; another datum is a difference of them
        const std::vector<numeric> uz0 = m.uz_line(test::Engine::q(c.a), std::nullopt, qx, qx[xs.size()]);
        const std::vector<numeric> ux0 = m.ux_line(
            test::Engine::q(c.a), punchline::Tangential{test::Engine::q(c.astar), numeric(1, 2)}, qx, qx[xs.size()], 0);
        for (size_t j = 0; j < datums.size(); ++j) {
            const double xref = datums[j];
            CAPTURE(xref);
            std::vector<double> uz, ux;
            for (size_t i = 0; i < xs.size(); ++i) {
                uz.push_back((uz0[i] - uz0[xs.size() + j]).to_double());
                ux.push_back((ux0[i] - ux0[xs.size() + j]).to_double());
            }
            const std::vector<double> kz = k.uz_line(c.a, 0, 0, 0, xs, xref);
            const std::vector<double> kx = k.ux_line(c.a, c.astar, 0.5, 0, xs, xref);
            double sz = 0, sx = 0;
            for (size_t i = 0; i < xs.size(); ++i) {
                sz = std::max(sz, std::abs(uz[i]));
                sx = std::max(sx, std::abs(ux[i]));
            }
            for (size_t i = 0; i < xs.size(); ++i) {
                CAPTURE(xs[i]);
                CHECK(std::abs(kz[i] - uz[i]) <= 1e-12 * sz);
                // ux = f (u(a) - u(a*)): as a* -> a a difference of nearly equal displacements, held
                // to 1e-12 of the normal displacement's scale (as the exact backend's convergence test)
                CHECK(std::abs(kx[i] - ux[i]) <= 1e-12 * std::max(sx, 0.5 * sz));
            }
        }
    }
}

TEST_CASE("compiled displacements with the normal-tangential coupling equal the exact ones") {
    Cache cache;
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\n";
    struct Case {
        std::string profile;
        double a, astar, beta;
    };
    const std::vector<Case> cases = {
        {head + "gap = rounded(b, R)", 2.5, 2.0, 0.4 / 1.4},
        {head + "edges smooth square\ngap = mirror(rounded(b, R))", 2.5, 2.0, -0.2},
        {head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(2.5, C)", 2.0, 1.0, 0.3},
        {test::shipped_profile("flat_rounded_asym.prof"), 12.4, 10.8, 0.4 / 1.4},
        // x log x at the square edge: the force left of a point graded there
        {test::shipped_profile("power.prof"), 2.0, 1.74, 0.3}};
    for (const Case& c : cases) {
        CAPTURE(c.profile);
        test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
        punchline::ExactMechanics m(*e.exact);
        const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::gap});
        const double x0 = e.exact->frame_x0(test::Engine::q(c.a)).to_double(), xref = x0 + 3 * c.a, f = 0.5;
        // outside, next to the edges, inside (the force left of a point), across the stick zone
        const std::vector<double> xs = {x0 - 2 * c.a,    x0 - 1e-6 * c.a,       x0 + 1e-6 * c.a, x0 + 0.3 * c.a,
                                        x0 + 0.55 * c.a, x0 + c.a * (1 - 1e-6), x0 + 1.5 * c.a};
        std::vector<numeric> qx;
        for (const double x : xs) qx.push_back(test::Engine::q(x));
        const punchline::Tangential t{test::Engine::q(c.astar), test::Engine::q(f)};
        const numeric beta = test::Engine::q(c.beta), a = test::Engine::q(c.a), ref = test::Engine::q(xref);
        const std::vector<numeric> uz = m.uz_line(a, t, qx, ref, beta), ux = m.ux_line(a, t, qx, ref, beta);
        const std::vector<numeric> ux0 = m.ux_line(a, std::nullopt, qx, ref, beta);
        const std::vector<double> kz = k.uz_line(c.a, c.astar, f, c.beta, xs, xref);
        const std::vector<double> kx = k.ux_line(c.a, c.astar, f, c.beta, xs, xref);
        const std::vector<double> kx0 = k.ux_line(c.a, 0, 0, c.beta, xs, xref);
        double sz = 0, sx = 0;
        for (size_t i = 0; i < xs.size(); ++i) {
            sz = std::max(sz, std::abs(uz[i].to_double()));
            sx = std::max({sx, std::abs(ux[i].to_double()), std::abs(ux0[i].to_double())});
        }
        for (size_t i = 0; i < xs.size(); ++i) {
            CAPTURE(xs[i]);
            CHECK(std::abs(kz[i] - uz[i].to_double()) <= 1e-12 * sz);
            CHECK(std::abs(kx[i] - ux[i].to_double()) <= 1e-12 * sx);
            CHECK(std::abs(kx0[i] - ux0[i].to_double()) <= 1e-12 * sx);
        }
    }
}

TEST_CASE("a dense line's displacements equal its points one at a time") {
    // a point's piece from the one before: between close points one 4-point panel (their nodes in
    // shared lines), for a point alone the graded panels from the edge. uz outside the contact: the
    // march of the potentials; ux with the coupling inside: the force left of each point
    Cache cache;
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\nparam C = 0.2\n";
    const std::vector<std::pair<std::string, double>> cases = {
        {head + "gap = rounded(b, R)", 2.5},
        {head + "frame x0 = -a/2\nedges smooth smooth\ngap = sympower(2.5, C)", 2.0},
        {test::shipped_profile("power.prof"), 2.0}};
    for (const auto& [profile, a] : cases) {
        CAPTURE(profile);
        test::Engine e(profile, {{"a", test::Engine::q(a)}}, 20);
        const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::gap});
        const double x0 = k.frame_x0(a), xref = x0 + 3 * a, beta = 0.3;
        std::vector<double> xs;  // a before the contact to a beyond it, the edges and kinks among the points
        for (int i = 0; i <= 3000; ++i) xs.push_back(x0 - a + 3 * a * (i + 0.5) / 3001.0);
        for (const bool tangential : {false, true}) {
            CAPTURE(tangential);
            auto line = [&](const std::vector<double>& x) {
                return tangential ? k.ux_line(a, 0, 0, beta, x, xref) : k.uz_line(a, 0, 0, beta, x, xref);
            };
            const std::vector<double> dense = line(xs);
            double scale = 0;
            for (const double v : dense) scale = std::max(scale, std::abs(v));
            double worst = 0;
            for (size_t i = 0; i < xs.size(); i += 7) worst = std::max(worst, std::abs(dense[i] - line({xs[i]})[0]));
            CHECK(worst <= 1e-13 * scale);
        }
    }
}

// The compiled fields as the runtime's marches read them, with every third node of a quadrature
// spoilt (NaN) where `spoil`: the closed forms a march asks at its nodes, which next to an edge may
// fail outright. The gap is 0 and the kinks none: both lines compared see the same.
struct SpoiltNodes {
    const CompiledBackend* b;
    bool spoil, left_sq, right_sq;
    double frame_x0(double a) const { return b->frame_x0(a); }
    void pressure_line(double a, const double* x, double* out, size_t n) const { b->pressure_line(a, x, out, n); }
    void pressure_nodes(double a, const double* x, double* out, size_t n) const {
        b->pressure_line(a, x, out, n, true);
        for (size_t j = 0; spoil && j < n; j += 3) out[j] = NAN;
    }
    double force(double a) const { return b->force(a); }
    std::pair<double, double> edge_factors(double a) const { return b->edge_factors(a); }
    void potentials(double a, const cd* w, cd* phi, size_t n) const { b->potentials_line(a, w, phi, nullptr, n); }
    void potential_nodes(double a, const cd* w, cd* phi, size_t n) const {
        b->potentials_line(a, w, phi, nullptr, n, true);
        for (size_t j = 0; spoil && j < n; j += 3) phi[j] = cd(NAN, NAN);
    }
    void gap_line(double, const double*, double* out, size_t n) const { std::fill(out, out + n, 0.0); }
    std::vector<double> pressure_kinks(double) const { return {}; }
    double compliance() const { return 1.0; }
    bool left_square() const { return left_sq; }
    bool right_square() const { return right_sq; }
};

TEST_CASE("a march's node where the closed form fails takes the full routes") {
    Cache cache;
    const std::string head = "param A = 0.7\nparam R = 3\nparam b = 1.2\n";
    struct Case {
        std::string profile;
        double a;
        bool left_square, right_square;
    };
    const std::vector<Case> cases = {{head + "gap = rounded(b, R)", 2.5, true, false},
                                     {test::shipped_profile("flat_rounded.prof"), 12.4, false, false}};
    for (const Case& c : cases) {
        CAPTURE(c.profile);
        test::Engine e(c.profile, {{"a", test::Engine::q(c.a)}}, 20);
        const CompiledBackend k(*e.derivation, e.values, {FieldKind::potential, FieldKind::gap});
        const double x0 = k.frame_x0(c.a);
        std::vector<double> xs;  // a before the contact to a beyond it
        for (int i = 0; i <= 600; ++i) xs.push_back(x0 - c.a + 3 * c.a * (i + 0.5) / 601.0);
        for (const bool force : {false, true}) {
            CAPTURE(force);
            auto line = [&](bool spoil) {
                SpoiltNodes F{&k, spoil, c.left_square, c.right_square};
                std::vector<double> out(xs.size());
                if (force) punchline_runtime::cumulative_force(F, c.a, xs.data(), xs.size(), out.data());
                else punchline_runtime::displacement_line(F, c.a, xs.data(), xs.size(), out.data());
                return out;
            };
            const std::vector<double> plain = line(false), spoilt = line(true);
            double scale = 0, worst = 0;
            for (size_t i = 0; i < xs.size(); ++i) {
                scale = std::max(scale, std::abs(plain[i]));
                const double d = std::abs(spoilt[i] - plain[i]);
                worst = std::isnan(d) ? HUGE_VAL : std::max(worst, d);  // a NaN fails the check
            }
            CHECK(scale > 0);
            CHECK(worst <= 1e-14 * scale);
        }
    }
}

TEST_CASE("a 'solve' profile on the compiled backend: the unknown solved in double, p'(s) through it") {
    Cache cache;
    setenv("PUNCHLINE_CXX", "/bin/false", 1);  // shipped: built in
    test::Engine e(test::shipped_profile("flat_rounded_asym.prof"), {{"a", test::Engine::q(12.4)}}, 20);
    const CompiledBackend k(*e.derivation, e.values, all);
    CHECK(k.library().builtin());
    unsetenv("PUNCHLINE_CXX");
    for (const double a : {10.5, 12.4}) {
        CAPTURE(a);
        CHECK(std::abs(k.force(a) - e.force(a)) <= 1e-12 * e.force(a));
        CHECK(std::abs(k.dforce(a) - e.dforce(a)) <= 1e-12 * e.dforce(a));
        const auto ke = k.edge_factors(a);
        const auto ee = e.edges(a);
        CHECK(std::abs(ke.first - ee.first) <= 1e-12 * (std::abs(ee.first) + std::abs(ee.second) + 1));
    }
    const double a = 12.4, x0 = e.exact->frame_x0(test::Engine::q(a)).to_double();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    // Near its edges the closed forms hold 1e-12 of the scale, but where an edge is depends on the
    // unknown, known in double to a few ulps: at distance d from a smooth edge p ~ sqrt(d), so a
    // point's pressure is only defined to |dp/dx| delta_x0 = p/(2 d) * 8 eps (|x0| + a) (at 1e-10 a
    // that is 3e-11 of the scale: the conditioning of the point, for any double evaluation)
    std::vector<double> ts = {1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 0.5, 1 - 1e-3, 1 - 1e-4, 1 - 1e-6, 1 - 1e-8, 1 - 1e-10};
    for (int i = 0; i < 30; ++i) ts.push_back(1e-3 + (1 - 2e-3) * u(rng));
    double scale = 0;
    std::vector<std::pair<double, double>> ps;
    for (const double t : ts) {
        const double want = e.pressure(x0 + t * a);
        ps.emplace_back(k.pressure_at(a, x0 + t * a), want);
        scale = std::max(scale, std::abs(want));
    }
    for (size_t i = 0; i < ts.size(); ++i) {
        CAPTURE(ts[i]);
        const double d = std::min(ts[i], 1 - ts[i]) * a;
        const double conditioning = ps[i].second / (2 * d) * 8 * DBL_EPSILON * (std::abs(x0) + a);
        CHECK(std::abs(ps[i].first - ps[i].second) <= 1e-12 * scale + conditioning);
    }
    std::vector<cd> ws = {cd(x0 + 0.4 * a, -0.3), cd(x0 - 2, -1), cd(x0 + a + 0.5, -0.01), cd(300, -200)};
    for (const cd& w : ws) {
        CAPTURE(w);
        CHECK(std::abs(k.potential_at(a, w) - e.phi(w)) <= 1e-12 * std::abs(e.phi(w)));
        CHECK(std::abs(k.dpotential_at(a, w) - e.dphi(w)) <= 1e-12 * std::abs(e.dphi(w)));
    }
    // near the smooth edges (where the closed forms cancel, hence the exact fallback within 1e-2 a)
    // inside and outside, from 1e-11 a to 2e-2 a, against the scale of each field near the edges
    std::vector<cd> near;
    for (const double d : {1e-11, 1e-9, 1e-6, 1e-3, 5e-3, 9e-3, 1.1e-2, 2e-2})
        for (const double edge : {x0, x0 + a})
            for (const cd dir : {cd(1, -1), cd(-1, -1), cd(0, -1), cd(1, -1e-3)})
                near.push_back(edge + d * a * dir / std::abs(dir));
    std::vector<cd> phi, dphi;
    double sp = 0, sd = 0;
    for (const cd& w : near) {
        phi.push_back(e.phi(w));
        dphi.push_back(e.dphi(w));
        sp = std::max(sp, std::abs(phi.back()));
        sd = std::max(sd, std::abs(dphi.back()));
    }
    for (size_t i = 0; i < near.size(); ++i) {
        CAPTURE(near[i]);
        CHECK(std::abs(k.potential_at(a, near[i]) - phi[i]) <= 1e-12 * sp);
        CHECK(std::abs(k.dpotential_at(a, near[i]) - dphi[i]) <= 1e-12 * sd);
    }
}

TEST_CASE("a 'solve' profile just past its growth start: the exact fallback within 5%, closed forms beyond") {
    // flat_rounded_asym: the contact grows from the flat c = 10, where the solve interval (c, a)
    // opens. Just past it the closed forms cancel like ((a - c)/a)^-2 in double (at a = c + 1e-4 the
    // force was off by 1e-6, at c + 2.5% c the pressure near an edge by 1.2e-12); within 5% of c the
    // compiled backend takes the exact backend's values.
    test::Engine e(test::shipped_profile("flat_rounded_asym.prof"), {}, 20);
    const CompiledBackend k(*e.derivation, e.values, all);
    auto& x = *e.exact;
    const auto q = test::Engine::q;
    for (const double a : {10 * (1 + 1e-9), 10 * (1 + 1e-6), 10 * (1 + 1e-3), 10 * (1 + 2.5e-2), 10 * (1 + 4.9e-2),
                           10 * (1 + 5.5e-2), 10 * (1 + 0.1)}) {
        CAPTURE(a);
        const double P = x.force(q(a)).to_double();
        CHECK(std::abs(k.force(a) - P) <= 1e-12 * P);
        const double dP = x.dforce(q(a)).to_double();
        CHECK(std::abs(k.dforce(a) - dP) <= 1e-12 * dP);
        const auto ke = k.edge_factors(a);
        const auto ee = x.edge_factors(q(a));
        const double kscale = P / std::sqrt(a);  // both edges smooth: K = 0 to rounding
        CHECK(std::abs(ke.first - ee.first.to_double()) <= 1e-12 * kscale);
        CHECK(std::abs(ke.second - ee.second.to_double()) <= 1e-12 * kscale);
        const double x0 = x.frame_x0(q(a)).to_double();
        std::vector<double> ts = {1e-3, 0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.98, 1 - 1e-3};
        std::vector<std::pair<double, double>> ps;
        double scale = 0;
        for (const double t : ts) {
            const double xp = x0 + t * a, want = x.pressure_at(q(a), q(xp)).to_double();
            ps.emplace_back(k.pressure_at(a, xp), want);
            scale = std::max(scale, std::abs(want));
        }
        for (size_t i = 0; i < ts.size(); ++i) {
            CAPTURE(ts[i]);
            CHECK(std::abs(ps[i].first - ps[i].second) <= 1e-12 * scale);
        }
        for (const cd w :
             {cd(x0 + 0.4 * a, -0.3), cd(x0 - 0.5, -0.01), cd(x0 + a + 0.5, -0.01), cd(x0 + 0.5 * a, -20.0)}) {
            CAPTURE(w);
            const numeric ww = q(w.real()) + I * q(w.imag());
            const numeric p = x.potential_at(q(a), ww), dp = x.dpotential_at(q(a), ww);
            const cd pe(real(p).to_double(), imag(p).to_double()), dpe(real(dp).to_double(), imag(dp).to_double());
            CHECK(std::abs(k.potential_at(a, w) - pe) <= 1e-12 * std::abs(pe));
            CHECK(std::abs(k.dpotential_at(a, w) - dpe) <= 1e-12 * std::abs(dpe));
        }
    }
}
