// What the tests of the compiled backend share: a kernel cache of their own, the fields a full
// library holds, and the differential check of the fields against the exact backend.
#pragma once

#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "punchline/compiled_backend.hpp"
#include "punchline/derivation.hpp"
#include "punchline/mechanics.hpp"
#include "support/engine.hpp"

namespace test {

// every field a compiled backend evaluates
inline const std::vector<punchline::FieldKind> all_fields = {
    punchline::FieldKind::force,     punchline::FieldKind::dforce,     punchline::FieldKind::pressure,
    punchline::FieldKind::potential, punchline::FieldKind::dpotential, punchline::FieldKind::edge_left,
    punchline::FieldKind::edge_right};

// A fresh run-time kernel cache for one test case (PUNCHLINE_CACHE), removed after it: a test
// compiles its kernels itself, never takes them from an earlier run.
struct KernelCache {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("punchline-test-cache-" + std::to_string(::getpid()));
    KernelCache() {
        std::filesystem::remove_all(dir);
        setenv("PUNCHLINE_CACHE", dir.c_str(), 1);
    }
    ~KernelCache() { std::filesystem::remove_all(dir); }
};

// The compiled fields against the exact ones at contact length a: the pressure at the punch-frame
// points xs, phi and phi' at the points ws, within 1e-12 of each field's scale (the largest exact
// value; in the far field, beyond 100 a, of the value itself, or of its rounding where that is
// below the smallest normal double); force, p'(s) and the edge factors at
// a/2 and a, within 1e-12 of their values at a.
inline void check_fields(Engine& e, const punchline::CompiledBackend& k, double a, const std::vector<double>& xs,
                         const std::vector<std::complex<double>>& ws) {
    using cd = std::complex<double>;
    const double x0 = e.exact->frame_x0(Engine::q(a)).to_double();
    std::vector<std::pair<double, double>> ps;
    double scale = 0;
    for (const double x : xs) {
        ps.emplace_back(k.pressure_at(a, x), e.pressure(x));
        scale = std::max(scale, std::abs(ps.back().second));
    }
    for (size_t i = 0; i < ps.size(); ++i) {
        CAPTURE(xs[i] - x0);
        // down to 1e-11 a from either edge (near a smooth edge the closed form's 1/sqrt terms
        // cancel; there the backend superposes the flat punches of the contact's growth instead)
        CHECK(std::abs(ps[i].first - ps[i].second) <= 1e-12 * scale);
    }
    for (const bool derivative : {false, true}) {
        CAPTURE(derivative);
        std::vector<std::pair<cd, cd>> vs;
        double s = 0;
        for (const cd& w : ws) {
            vs.emplace_back(derivative ? k.dpotential_at(a, w) : k.potential_at(a, w),
                            derivative ? e.dphi(w) : e.phi(w));
            s = std::max(s, std::abs(vs.back().second));
        }
        for (size_t i = 0; i < vs.size(); ++i) {
            CAPTURE(ws[i]);
            const double ref = std::abs(ws[i]) > 100 * a ? std::abs(vs[i].second) : s;
            // (a value below the smallest normal double, phi' some 1e160 a out, is held to its rounding)
            const double tiny = 4 * std::numeric_limits<double>::denorm_min();
            CHECK(std::abs(vs[i].first - vs[i].second) <= 1e-12 * ref + tiny);
        }
    }
    for (const double len : {0.5 * a, a}) {
        CAPTURE(len);
        CHECK(std::abs(k.force(len) - e.force(len)) <= 1e-12 * std::abs(e.force(a)));
        CHECK(std::abs(k.dforce(len) - e.dforce(len)) <= 1e-12 * std::abs(e.dforce(a)) + 1e-300);
        const auto ke = k.edge_factors(len);
        const auto ee = e.edges(len);
        const double ref = std::abs(ee.first) + std::abs(ee.second) + 1;
        CHECK(std::abs(ke.first - ee.first) <= 1e-12 * ref);
        CHECK(std::abs(ke.second - ee.second) <= 1e-12 * ref);
    }
}

// The compiled stresses against the exact ones at the points x + i z (punch frame), after a
// tangential load to stick length astar with friction 1/2 (astar = 0: normal load only): each
// component within 1e-12 of the stresses' scale (beyond 100 from the origin, of the local values).
inline void check_stresses(Engine& e, const punchline::CompiledBackend& k, double a, double astar, double nu,
                           bool strain, const std::vector<std::complex<double>>& points) {
    punchline::ExactMechanics m(*e.exact);
    const auto t = astar > 0 ? std::optional<punchline::Tangential>({Engine::q(astar), GiNaC::numeric(1, 2)})
                             : std::optional<punchline::Tangential>();
    std::vector<std::pair<std::array<double, 4>, std::array<double, 4>>> vs;
    double scale = 0;
    for (const std::complex<double>& w : points) {
        const punchline::StressState st =
            m.stress(Engine::q(a), t, Engine::q(w.real()), Engine::q(w.imag()), Engine::q(nu),
                     strain ? punchline::Plane::strain : punchline::Plane::stress);
        const std::array<double, 4> want = {st.sigma_x.to_double(), st.sigma_z.to_double(), st.tau_xz.to_double(),
                                            st.von_mises.to_double()};
        vs.emplace_back(k.stress_at(a, astar, astar > 0 ? 0.5 : 0, w.real(), w.imag(), nu, strain), want);
        for (const double v : want) scale = std::max(scale, std::abs(v));
    }
    for (size_t i = 0; i < vs.size(); ++i) {
        CAPTURE(points[i]);
        CAPTURE(nu);
        CAPTURE(astar);
        const bool far = std::abs(points[i]) > 100;
        for (int c = 0; c < 4; ++c) {
            const double ref = far ? std::abs(vs[i].second[c]) + std::abs(vs[i].second[3]) : scale;
            CHECK(std::abs(vs[i].first[c] - vs[i].second[c]) <= 1e-12 * ref);
        }
    }
}

}  // namespace test
