// Benchmark (not a test): evaluations per second of the compiled kernels for the pressure on a
// 1e6-point line and the stress on a 1e6-point grid, on one core and on all cores, next to the
// exact back end on a small sample. Medians of 3 runs, measured side by side in one process.
//   punchline-benchmark PROFILES_DIR [points]
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "punchline/compiled_backend.hpp"
#include "punchline/grid.hpp"
#include "punchline/mechanics.hpp"

using namespace punchline;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
double median_seconds(F&& f) {
    std::vector<double> t;
    for (int r = 0; r < 3; ++r) {
        const auto t0 = Clock::now();
        f();
        t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[1];
}

}  // namespace

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : "profiles";
    const long n = argc > 2 ? std::stol(argv[2]) : 1000000;
    const Profile p = load_profile(dir + "/flat_rounded.prof");
    const ValueMap values = {{"a", GiNaC::numeric(62, 5)}};
    Derivation d(p, values);
    CompiledBackend c(d, values, {FieldKind::pressure, FieldKind::potential, FieldKind::dpotential});
    ExactBackend e(d, values, 17);
    ExactMechanics m(e);
    const double a = 12.4, astar = 10.8, f = 0.5, nu = 0.4999;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());

    Eigen::ArrayXd x = Eigen::ArrayXd::LinSpaced(n, -6.2 + 1e-6, 6.2 - 1e-6), out(n);
    const long side = static_cast<long>(std::sqrt(double(n)));
    Eigen::ArrayXd gx = Eigen::ArrayXd::LinSpaced(side, -10, 10), gz = Eigen::ArrayXd::LinSpaced(side, -8, -0.01);
    Eigen::ArrayXd vm(side * side);

    auto pressure = [&](unsigned threads) {
        parallel_for(n, [&](Eigen::Index i) { out(i) = c.pressure_at(a, x(i)); }, threads);
    };
    auto stress = [&](unsigned threads) {
        parallel_for(side * side, [&](Eigen::Index i) {
            vm(i) = c.stress_at(a, astar, f, gx(i % side), gz(i / side), nu, true)[3];
        }, threads);
    };
    const long ne = 200, ns = 40;
    const double tp1 = median_seconds([&] { pressure(1); }), tpn = median_seconds([&] { pressure(cores); });
    const double ts1 = median_seconds([&] { stress(1); }), tsn = median_seconds([&] { stress(cores); });
    const double tpe = median_seconds([&] {
        for (long i = 0; i < ne; ++i) e.pressure_at(GiNaC::numeric(62, 5), GiNaC::numeric(i + 1, ne + 2) * 12 - 6);
    });
    const double tse = median_seconds([&] {
        for (long i = 0; i < ns; ++i)
            m.stress(GiNaC::numeric(62, 5), Tangential{GiNaC::numeric(54, 5), GiNaC::numeric(1, 2)},
                     GiNaC::numeric(i - 20, 2), GiNaC::numeric(-3), GiNaC::numeric(4999, 10000), Plane::strain);
    });
    std::printf("flat_rounded.prof, a = 12.4 (stress with a* = 10.8, f = 0.5), %u cores, medians of 3 runs\n", cores);
    std::printf("%-34s %14s %14s\n", "", "evals/s", "vs exact");
    std::printf("%-34s %14.3g %14s\n", "pressure, exact (17 digits)", ne / tpe, "1");
    std::printf("%-34s %14.3g %14.3g\n", "pressure, compiled, 1 core", n / tp1, (n / tp1) / (ne / tpe));
    std::printf("%-34s %14.3g %14.3g\n", "pressure, compiled, all cores", n / tpn, (n / tpn) / (ne / tpe));
    std::printf("%-34s %14.3g %14s\n", "stress, exact (17 digits)", ns / tse, "1");
    std::printf("%-34s %14.3g %14.3g\n", "stress, compiled, 1 core", side * side / ts1, (side * side / ts1) / (ns / tse));
    std::printf("%-34s %14.3g %14.3g\n", "stress, compiled, all cores", side * side / tsn, (side * side / tsn) / (ns / tse));
    std::printf("all cores / 1 core: pressure %.2f, stress %.2f\n", tp1 / tpn, ts1 / tsn);

    // The accuracy routes' cost, one core: near an edge the growth superposition replaces the
    // closed form; a 'solve' profile just past its growth start takes the exact backend's values.
    const long nn = std::max(1000L, n / 100);
    Eigen::ArrayXd xn = Eigen::ArrayXd::LinSpaced(nn, -6.2 + 1e-9, -6.2 + 1e-3 * a), on(nn);
    const double tg = median_seconds([&] { parallel_for(nn, [&](Eigen::Index i) { on(i) = c.pressure_at(a, xn(i)); }, 1); });
    // right at the growth start (a = c (1 + 1e-6)): every point by growth, p'(c + sigma)
    const double a_short = 10 * (1 + 1e-6);
    Eigen::ArrayXd xs = Eigen::ArrayXd::LinSpaced(nn, -0.5 * a_short * (1 - 1e-3), 0.5 * a_short * (1 - 1e-3)), os(nn);
    const double tsg = median_seconds([&] { parallel_for(nn, [&](Eigen::Index i) { os(i) = c.pressure_at(a_short, xs(i)); }, 1); });
    const Profile pa = load_profile(dir + "/flat_rounded_asym.prof");
    Derivation da(pa, {});
    CompiledBackend ca(da, {}, {FieldKind::pressure});
    ExactBackend ea(da, {}, 17);
    const double a_far = 12.4, a_near = 10.2;  // 2% past where the contact starts growing (c = 10)
    // inside both contacts: (-6.47, 5.93) at a = 12.4, (-5.12, 5.08) at a = 10.2
    Eigen::ArrayXd xa = Eigen::ArrayXd::LinSpaced(nn, -6.4, 5.6), oa(nn);
    const double tcf = median_seconds([&] { parallel_for(nn, [&](Eigen::Index i) { oa(i) = ca.pressure_at(a_far, xa(i)); }, 1); });
    const long nf = 50;
    const double tcn = median_seconds([&] {
        for (long i = 0; i < nf; ++i) ca.pressure_at(a_near, -5.0 + 10.0 * (i + 1) / (nf + 1));
    });
    const double tea = median_seconds([&] {
        for (long i = 0; i < nf; ++i)
            ea.pressure_at(GiNaC::numeric(62, 5), GiNaC::numeric(-32, 5) + GiNaC::numeric(12 * (i + 1), nf + 1));
    });
    std::printf("\naccuracy routes, 1 core\n%-52s %14s\n", "", "evals/s");
    std::printf("%-52s %14.3g\n", "flat_rounded pressure, closed form (above)", n / tp1);
    std::printf("%-52s %14.3g\n", "flat_rounded pressure within 1e-3 a of an edge (growth)", nn / tg);
    std::printf("%-52s %14.3g\n", "flat_rounded pressure at a = c (1 + 1e-6) (growth)", nn / tsg);
    std::printf("%-52s %14.3g\n", "flat_rounded_asym pressure, a = 12.4, compiled", nn / tcf);
    std::printf("%-52s %14.3g\n", "flat_rounded_asym pressure, a = 10.2 (exact fallback)", nf / tcn);
    std::printf("%-52s %14.3g\n", "flat_rounded_asym pressure, a = 12.4, exact backend", nf / tea);
    return 0;
}
