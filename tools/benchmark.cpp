// Benchmark (not a test): nanoseconds per point of the compiled backend next to what a user would
// otherwise write, side by side in one run, as medians of 5 runs (the machines are shared):
// the closed form of flat_rounded.prof typed by hand in scalar C++ (theory.md §5, Ciavarella et al.),
// the exported C++ header, and when python3 has NumPy the exported module and the same formula by
// hand in NumPy (a subprocess with its own timing). Also the exact backend, the accuracy routes,
// the set-up per (profile, a) and the growth of the cost with the number of points.
//   punchline-benchmark [--json] [PROFILES_DIR] [POINTS]
// --json: one object {"machine", "date", "rows": [{"name", "ns_per_point", "points", "cores",
// "max_rel_error"?}]} on stdout; otherwise a table.
#include <cln/cln.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "benchmark_support.hpp"
#include "punchline/codegen.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/grid.hpp"
#include "punchline/mechanics.hpp"
#include "runtime/simd_double.hpp"
#include "runtime/panels_double.hpp"
#include "runtime/march.hpp"

using namespace punchline;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

namespace {

// the paper's punch (theory.md §8): flat length c = 10, R = 80, E = 1000, nu = 0.4999, plane strain
const double c_flat = 10, R_edge = 80, E_mod = 1000, nu_p = 0.4999, A_comp = 2 * (1 - nu_p * nu_p) / E_mod;
const double a_len = 12.4, astar_len = 10.8, friction = 0.5;

// What a user types from theory.md §5: the symmetric flat punch with rounded edges in the style of
// Ciavarella, Hills and Monno (1998), centred frame, x = l sin(phi).
double hand_pressure(double a, double x) {
    const double l = a / 2, h = c_flat / 2;
    if (std::abs(x) >= l) return 0;
    const double phi0 = std::asin(h / l), phi = std::asin(x / l), pi = 3.14159265358979323846;
    return l / (pi * A_comp * R_edge) *
           ((pi - 2 * phi0) * std::cos(phi) +
            std::sin(phi) * std::log(std::abs(std::sin(phi + phi0) / std::sin(phi - phi0))) +
            std::sin(phi0) * std::log(std::abs(std::tan((phi + phi0) / 2) * std::tan((phi - phi0) / 2))));
}

struct Row {
    std::string name;
    double ns = 0;
    long points = 0;
    unsigned cores = 1;
    double max_rel_error = -1;  // < 0: not measured
};

std::string capture(const std::string& command) {
    std::string out;
    if (FILE* p = ::popen(command.c_str(), "r")) {
        char buf[4096];
        for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
        if (::pclose(p) != 0) return "";
    }
    return out;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// The exported C++ header of flat_rounded.prof built with -O2 and timed by its own driver: its
// array form with the run-time kernels' SIMD flags, the same without SIMD (PUNCHLINE_NO_SIMD), and
// a loop over its one-point form; its stresses on the benchmark's grid. Medians of five runs.
std::vector<Row> export_cpp_rows(const std::string& punchline, const std::string& profile, const fs::path& tmp,
                                 long n) {
    const fs::path header = tmp / "flat_rounded.hpp", driver = tmp / "driver.cpp";
    if (capture(quoted(punchline) + " export " + quoted(profile) + " --to cpp --field pressure --field potential " +
                "--field dpotential --namespace fr -o " + quoted(header.string()) + " --force && echo ok")
            .empty())
        return {};
    std::ofstream(driver)
        << "#include <algorithm>\n#include <chrono>\n#include <cmath>\n#include <cstdio>\n"
           "#include <vector>\n"
           "#include \"flat_rounded.hpp\"\n"
           "template <class F> double median_ns(F f, long n) {\n"
           "    std::vector<double> t;\n"
           "    for (int r = 0; r < 5; ++r) {\n"
           "        const auto t0 = std::chrono::steady_clock::now();\n"
           "        f();\n"
           "        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());\n"
           "    }\n"
           "    std::sort(t.begin(), t.end());\n    return t[2] / double(n) * 1e9;\n}\n"
           "int main() {\n    const long n = "
        << n
        << ";\n"
           "    const double* P = fr::default_parameters.data();\n"
           "    std::vector<double> x(n), p(n);\n"
           "    for (long i = 0; i < n; ++i) x[i] = -6.2 + 1e-6 + (12.4 - 2e-6) * double(i) / double(n - 1);\n"
           "    const double line = median_ns([&] { fr::pressure(P, 12.4, x.data(), p.data(), n); }, n);\n"
           "    const double point = median_ns([&] {\n"
           "        for (long i = 0; i < n; ++i) p[i] = fr::pressure(P, 12.4, x[i]);\n    }, n);\n"
           "    const long side = std::max(2L, long(std::sqrt(double(n)))), ng = side * side;\n"
           "    std::vector<double> gx(ng), gz(ng), st(4 * ng);\n"
           "    for (long i = 0; i < ng; ++i)\n"
           "        gx[i] = -10 + 20.0 * double(i % side) / double(side - 1),\n"
           "        gz[i] = -8 + 7.99 * double(i / side) / double(side - 1);\n"
           "    const double stress = median_ns([&] {\n"
           "        fr::stress(P, 12.4, 10.8, 0.5, gx.data(), gz.data(), ng, 0.4999, true,\n"
           "                   st.data());\n"
           "    }, ng);\n"
           "    std::printf(\"%.6g %.6g %.6g %ld\\n\", line, point, stress, ng);\n}\n";
    const std::string cxx = std::getenv("CXX") ? std::getenv("CXX") : "c++";
    std::string simd;
    for (const std::string& f : punchline::simd_flags()) simd += " " + f;
    std::vector<Row> rows;
    for (const auto& [tag, flags] :
         {std::pair<std::string, std::string>{"", simd}, {"-nosimd", " -DPUNCHLINE_NO_SIMD"}}) {
        const fs::path exe = tmp / ("driver" + tag);
        if (capture(cxx + " -std=c++17 -O2" + flags + " -I " + quoted(tmp.string()) + " " + quoted(driver.string()) +
                    " -o " + quoted(exe.string()) + " && echo ok")
                .empty())
            return rows;
        std::istringstream r(capture(quoted(exe.string())));
        double line = 0, point = 0, stress = 0;
        long ng = 0;
        if (!(r >> line >> point >> stress >> ng)) return rows;
        rows.push_back({"pressure/export-cpp" + tag + "/1", line, n, 1});
        if (tag.empty()) rows.push_back({"pressure/export-cpp-point/1", point, n, 1});
        rows.push_back({"stress/export-cpp" + tag + "/1", stress, ng, 1});
    }
    return rows;
}

// The exported NumPy module and the hand-written NumPy formula, in one python3 subprocess.
std::vector<Row> numpy_rows(const std::string& punchline, const std::string& profile, const fs::path& tmp, long n) {
    if (capture("/usr/bin/python3 -c 'import numpy, scipy' 2>/dev/null && echo ok").empty()) return {};
    const fs::path module = tmp / "flat_rounded_export.py", script = tmp / "peers.py";
    if (capture(quoted(punchline) + " export " + quoted(profile) + " --to python --field pressure -o " +
                quoted(module.string()) + " --force && echo ok")
            .empty())
        return {};
    std::ofstream(script) << R"(import sys, time
import numpy as np
sys.path.insert(0, sys.argv[1])
import flat_rounded_export as fr
n = int(sys.argv[2])
x = np.linspace(-6.2 + 1e-6, 6.2 - 1e-6, n)
c, R, E, nu, a = 10.0, 80.0, 1000.0, 0.4999, 12.4
A = 2 * (1 - nu**2) / E

def hand(a, x):  # theory.md §5, typed by hand: no loops
    l, h = a / 2, c / 2
    phi0, phi = np.arcsin(h / l), np.arcsin(x / l)
    return l / (np.pi * A * R) * ((np.pi - 2 * phi0) * np.cos(phi)
        + np.sin(phi) * np.log(np.abs(np.sin(phi + phi0) / np.sin(phi - phi0)))
        + np.sin(phi0) * np.log(np.abs(np.tan((phi + phi0) / 2) * np.tan((phi - phi0) / 2))))

def median(f, runs=5):
    t = []
    for _ in range(runs):
        t0 = time.perf_counter(); f(); t.append(time.perf_counter() - t0)
    return sorted(t)[runs // 2]

ph = hand(a, x)
pe = np.asarray(fr.pressure(a, x, fr.DEFAULT_PARAMETERS))
scale = np.max(np.abs(ph))
print("hand-numpy", median(lambda: hand(a, x)) / n * 1e9, 0)
print("export-numpy", median(lambda: fr.pressure(a, x, fr.DEFAULT_PARAMETERS), 3) / n * 1e9,
      np.max(np.abs(pe - ph)) / scale)
)";
    std::istringstream r(
        capture("/usr/bin/python3 " + quoted(script.string()) + " " + quoted(tmp.string()) + " " + std::to_string(n)));
    std::vector<Row> rows;
    std::string tag;
    double ns, err;
    while (r >> tag >> ns >> err) {
        Row row{"pressure/" + tag + "/1", ns, n, 1};
        if (tag == "export-numpy") row.max_rel_error = err;
        rows.push_back(row);
    }
    return rows;
}

// the processor and the SIMD set the kernels run in (the figures depend on both)
}  // namespace

int benchmark(bool json, const std::string& dir, long n);

namespace {
// A mode's run: an exception is its message and exit status 2.
int guarded(const std::function<int()>& run) {
    try {
        return run();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "punchline-benchmark: %s\n", e.what());
        return 2;
    }
}
}  // namespace

int main(int argc, char** argv) {
    bool json = false, sweep = false;
    std::string trade;
    std::vector<std::string> pos;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "-h" || arg == "--help") {
            std::printf(
                "usage: punchline-benchmark [--json] [PROFILES_DIR [POINTS]]\n"
                "  nanoseconds per point of the compiled backend next to hand-written C++ and NumPy\n"
                "  (PROFILES_DIR: default 'profiles'; POINTS: default 1000000, at least 1000)\n"
                "       punchline-benchmark --trade DIR [--json] [PROFILES_DIR]\n"
                "  the speed-accuracy trade of every backend and setting on three profiles: time per point\n"
                "  and error against 80 digits, a table (or JSON) and the figure DIR/trade.png\n"
                "       punchline-benchmark --sweep [--json] [PROFILES_DIR] [POINTS]\n"
                "  points per second of a parameter study of the paper's scene (default 10000 points) on 1 core,\n"
                "  all cores and 2 MPI ranks (each schedule), and whether their CSVs are the same bytes\n");
            return 0;
        }
        if (arg == "--json") json = true;
        else if (arg == "--trade" && i + 1 < argc) trade = argv[++i];
        else if (arg == "--sweep") sweep = true;
        else pos.push_back(arg);
    }
    if (sweep) {
        long points = 10000;
        if (!pos.empty() && pos.back().find_first_not_of("0123456789") == std::string::npos)
            points = std::stol(pos.back()), pos.pop_back();
        if (pos.size() > 1 || points < 4 || points > 10000000) {
            std::fprintf(stderr, "punchline-benchmark: --sweep [PROFILES_DIR] [POINTS: 4 to 1e7] (try --help)\n");
            return 2;
        }
        return guarded([&] { return bench::sweep_benchmark(pos.empty() ? "profiles" : pos[0], points, json); });
    }
    if (!trade.empty()) {
        if (pos.size() > 1) {
            std::fprintf(stderr, "punchline-benchmark: --trade takes one PROFILES_DIR (try --help)\n");
            return 2;
        }
        return guarded([&] { return bench::trade(pos.empty() ? "profiles" : pos[0], trade, json); });
    }
    long n = 1000000;
    if (pos.size() > 2 || (!pos.empty() && pos[0].rfind('-', 0) == 0)) {
        std::fprintf(stderr, "punchline-benchmark: unknown arguments (try --help)\n");
        return 2;
    }
    if (pos.size() > 1) {
        char* end = nullptr;
        n = std::strtol(pos[1].c_str(), &end, 10);
        if (*end != '\0' || n < 1000 || n > 100000000) {
            std::fprintf(stderr, "punchline-benchmark: POINTS must be an integer from 1000 to 1e8, not '%s'\n",
                         pos[1].c_str());
            return 2;
        }
    }
    return guarded([&] { return benchmark(json, pos.empty() ? "profiles" : pos[0], n); });
}

int benchmark(bool json, const std::string& dir, long n) {
    const std::string profile = dir + "/flat_rounded.prof";
    const std::string punchline = (fs::canonical("/proc/self/exe").parent_path() / "punchline").string();
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    std::vector<Row> rows;

    const Profile p = load_profile(profile);
    const ValueMap values = {{"a", GiNaC::numeric(62, 5)}};
    Derivation d(p, values);
    CompiledBackend cb(d, values, {FieldKind::pressure, FieldKind::potential, FieldKind::dpotential});
    ExactBackend e(d, values, 17);
    ExactMechanics m(e);

    // pressure on a line inside the contact, one core and all
    std::vector<double> x(static_cast<size_t>(n)), out(x.size());
    for (long i = 0; i < n; ++i) x[size_t(i)] = -6.2 + 1e-6 + (12.4 - 2e-6) * double(i) / double(n - 1);
    auto pressure = [&](unsigned threads, long count) {
        parallel_ranges(
            count, [&](Eigen::Index b, Eigen::Index en) { cb.pressure_line(a_len, &x[b], &out[b], size_t(en - b)); },
            threads);
    };
    // against the exact backend at 200 points: error relative to the field's scale
    const long ne = 200;
    std::vector<double> xe, pe;
    for (long i = 0; i < ne; ++i) xe.push_back(-6.2 + 12.4 * double(i + 1) / double(ne + 2));
    const double tpe = bench::median_seconds(
        [&] {
            pe.clear();
            for (const double xv : xe)
                pe.push_back(e.pressure_at(GiNaC::numeric(62, 5), bench::exact_double(xv)).to_double());
        },
        3);
    const double pscale = *std::max_element(pe.begin(), pe.end());
    auto max_error = [&](const std::function<double(double)>& f) {
        double err = 0;
        for (size_t i = 0; i < xe.size(); ++i) err = std::max(err, std::abs(f(xe[i]) - pe[i]) / pscale);
        return err;
    };
    const double err_compiled = max_error([&](double xv) { return cb.pressure_at(a_len, xv); });
    const double err_hand = max_error([&](double xv) { return hand_pressure(a_len, xv); });
    rows.push_back(
        {"pressure/compiled/1", bench::median_seconds([&] { pressure(1, n); }) / double(n) * 1e9, n, 1, err_compiled});
    rows.push_back({"pressure/compiled/all", bench::median_seconds([&] { pressure(cores, n); }) / double(n) * 1e9, n,
                    cores, err_compiled});
    rows.push_back({"pressure/exact/1", tpe / ne * 1e9, ne, 1});
    rows.push_back({"pressure/hand-cpp/1",
                    bench::median_seconds([&] {
                        for (long i = 0; i < n; ++i) out[size_t(i)] = hand_pressure(a_len, x[size_t(i)]);
                    }) / double(n) *
                        1e9,
                    n, 1, err_hand});
    // traction (a* = 10.8, f = 0.5)
    rows.push_back({"traction/compiled/1",
                    bench::median_seconds([&] {
                        parallel_ranges(
                            n,
                            [&](Eigen::Index b, Eigen::Index en) {
                                cb.traction_line(a_len, astar_len, friction, &x[b], &out[b], size_t(en - b));
                            },
                            1);
                    }) / double(n) *
                        1e9,
                    n, 1});
    // surface displacements (runtime/mechanics_double.hpp): inside the contact the gap relation, or
    // with the coupling (Dundurs' beta = 0.3) the force left of each point by quadrature; outside,
    // the march from the edges (1e3 to 1e5 points over 3 a: the cost per point and its growth)
    {
        const CompiledBackend cu(d, values, {FieldKind::potential, FieldKind::gap});
        const std::vector<double> inside(x.begin(), x.end());
        auto per_point = [&](const std::vector<double>& xs, double af, double f, double beta, bool tangential) {
            std::vector<double> u(xs.size());
            return bench::median_seconds(
                       [&] {
                           if (tangential) cu.ux_line(a_len, af, f, beta, xs.data(), xs.size(), 0.0, u.data());
                           else cu.uz_line(a_len, af, f, beta, xs.data(), xs.size(), 0.0, u.data());
                       },
                       3) /
                   double(xs.size()) * 1e9;
        };
        rows.push_back({"uz/compiled/1", per_point(inside, 0, 0, 0, false), n, 1});
        // ux with the coupling: points over the contact (stick and slip zones), and 1e3 points within
        // 1e-3 a of its left edge (where every node of the force and of the march near a* takes a
        // growth route)
        for (const long k : {1000L, 100000L, n}) {
            std::vector<double> spread;
            for (long i = 0; i < k; ++i) spread.push_back(inside[size_t(i * (long(inside.size()) - 1) / (k - 1))]);
            rows.push_back({"ux-coupled-" + std::to_string(k) + "/compiled/1",
                            per_point(spread, astar_len, friction, 0.3, true), k, 1});
        }
        // ux under normal load with the coupling: the force left of each point alone. A line of
        // table_points or more takes a table of panels (runtime/panels_double.hpp): its set-up, the
        // smallest such line's cost less its points at the longest line's cost a point
        double at_longest = 0, smallest = 0;
        for (const long k : {long(punchline_runtime::table_points), 100000L, n}) {
            std::vector<double> spread;
            for (long i = 0; i < k; ++i) spread.push_back(inside[size_t(i * (long(inside.size()) - 1) / (k - 1))]);
            const double t = per_point(spread, 0, 0, 0.3, true);
            rows.push_back({"ux-normal-" + std::to_string(k) + "/compiled/1", t, k, 1});
            if (k == long(punchline_runtime::table_points)) smallest = t * double(k);
            at_longest = t;
        }
        rows.push_back(
            {"force-table-setup/compiled/1", smallest - at_longest * double(punchline_runtime::table_points), 1, 1});
        const std::vector<double> few(inside.begin(), inside.begin() + std::min<long>(n, 1000));
        rows.push_back(
            {"ux-coupled-near-edge/compiled/1", per_point(few, astar_len, friction, 0.3, true), long(few.size()), 1});
        for (const long k : {1000L, 10000L, 100000L}) {
            std::vector<double> out_x;
            for (long i = 0; i < k; ++i) out_x.push_back(6.2 + 1e-3 + 3 * a_len * double(i) / double(k));
            rows.push_back({"uz-outside-" + std::to_string(k) + "/compiled/1", per_point(out_x, 0, 0, 0, false), k, 1});
        }
    }
    // set-up per (profile, a): a block of two points at 2000 contact lengths
    {
        const long na = 2000;
        double two[2] = {-0.1, 0.1}, o2[2];
        const double t = bench::median_seconds([&] {
            for (long i = 0; i < na; ++i) cb.pressure_line(10.5 + 1.9 * double(i) / na, two, o2, 2);
        });
        rows.push_back({"pressure-setup/compiled/1", t / na * 1e9, na, 1});
    }
    // the cost as the line grows: 1e4 .. 10 n points
    for (long k = 10000; k <= 10 * n; k *= 10) {
        std::vector<double> xs(static_cast<size_t>(k)), o(static_cast<size_t>(k));
        for (long i = 0; i < k; ++i) xs[size_t(i)] = -6.2 + 1e-6 + (12.4 - 2e-6) * double(i) / double(k - 1);
        rows.push_back(
            {"pressure-scaling/compiled/1",
             bench::median_seconds([&] { cb.pressure_line(a_len, xs.data(), o.data(), size_t(k)); }) / double(k) * 1e9,
             k, 1});
    }

    // stress on the grid x in [-10, 10], z in [-8, -0.01] (a* = 10.8, f = 0.5, plane strain)
    const long side = std::max(2L, static_cast<long>(std::sqrt(double(n)))), ng = side * side;
    const size_t ngs = static_cast<size_t>(ng);
    std::vector<double> gx(ngs), gz(ngs), st(4 * ngs);
    for (long i = 0; i < ng; ++i)
        gx[size_t(i)] = -10 + 20.0 * double(i % side) / double(side - 1),
        gz[size_t(i)] = -8 + 7.99 * double(i / side) / double(side - 1);
    auto stress = [&](unsigned threads) {
        parallel_ranges(
            ng,
            [&](Eigen::Index b, Eigen::Index en) {
                cb.stress_line(a_len, astar_len, friction, &gx[b], &gz[b], size_t(en - b), nu_p, true, &st[4 * b]);
            },
            threads);
    };
    const long ns = 40;
    std::vector<double> vm_exact;
    const double tse = bench::median_seconds(
        [&] {
            vm_exact.clear();
            for (long i = 0; i < ns; ++i)
                vm_exact.push_back(
                    m.stress(GiNaC::numeric(62, 5), Tangential{GiNaC::numeric(54, 5), GiNaC::numeric(1, 2)},
                             GiNaC::numeric(i - 20, 2), GiNaC::numeric(-3), GiNaC::numeric(4999, 10000), Plane::strain)
                        .von_mises.to_double());
        },
        3);
    double vm_err = 0, vm_scale = *std::max_element(vm_exact.begin(), vm_exact.end());
    for (long i = 0; i < ns; ++i)
        vm_err = std::max(vm_err,
                          std::abs(cb.stress_at(a_len, astar_len, friction, 0.5 * double(i - 20), -3, nu_p, true)[3] -
                                   vm_exact[size_t(i)]) /
                              vm_scale);
    rows.push_back(
        {"stress/compiled/1", bench::median_seconds([&] { stress(1); }, 3) / double(ng) * 1e9, ng, 1, vm_err});
    rows.push_back({"stress/compiled/all", bench::median_seconds([&] { stress(cores); }, 3) / double(ng) * 1e9, ng,
                    cores, vm_err});
    rows.push_back({"stress/exact/1", tse / ns * 1e9, ns, 1});
    // the cost as the grid grows: 1e4 .. 10 ng points (the same grid, repeated)
    for (long k = 10000; k <= 10 * ng; k *= 10) {
        std::vector<double> xs(static_cast<size_t>(k)), zs(xs.size()), o(4 * xs.size());
        for (long i = 0; i < k; ++i) xs[size_t(i)] = gx[size_t(i % ng)], zs[size_t(i)] = gz[size_t(i % ng)];
        rows.push_back({"stress-scaling/compiled/1",
                        bench::median_seconds(
                            [&] {
                                cb.stress_line(a_len, astar_len, friction, xs.data(), zs.data(), size_t(k), nu_p, true,
                                               o.data());
                            },
                            3) /
                            double(k) * 1e9,
                        k, 1});
    }
    {
        std::vector<std::complex<double>> w(ngs), phi(ngs), dphi(ngs);
        for (long i = 0; i < ng; ++i) w[size_t(i)] = {gx[size_t(i)], gz[size_t(i)]};
        auto potentials = [&](bool value, bool derivative) {
            return bench::median_seconds(
                       [&] {
                           cb.potentials_line(a_len, w.data(), value ? phi.data() : nullptr,
                                              derivative ? dphi.data() : nullptr, ngs);
                       },
                       3) /
                   double(ng) * 1e9;
        };
        rows.push_back({"potential/compiled/1", potentials(true, false), ng, 1});
        rows.push_back({"dpotential/compiled/1", potentials(false, true), ng, 1});
        rows.push_back({"potentials/compiled/1", potentials(true, true), ng, 1});
    }

    // the accuracy routes, one core: near an edge the growth superposition replaces the closed
    // form; a 'solve' profile just past its growth start takes the exact backend's values
    const long nn = std::max(1000L, n / 100);
    std::vector<double> xn(static_cast<size_t>(nn)), on(static_cast<size_t>(nn));
    auto line_row = [&](const char* name, const CompiledBackend& k, double a, double lo, double hi, long count) {
        for (long i = 0; i < count; ++i) xn[size_t(i)] = lo + (hi - lo) * double(i) / double(count - 1);
        rows.push_back({name,
                        bench::median_seconds([&] { k.pressure_line(a, xn.data(), on.data(), size_t(count)); }, 3) /
                            double(count) * 1e9,
                        count, 1});
    };
    line_row("pressure-near-edge/compiled/1", cb, a_len, -6.2 + 1e-9, -6.2 + 1e-3 * a_len, nn);
    const double a_short = 10 * (1 + 1e-6);  // right at the growth start: every point by growth
    line_row("pressure-growth-start/compiled/1", cb, a_short, -0.5 * a_short * (1 - 1e-3), 0.5 * a_short * (1 - 1e-3),
             nn);
    const Profile pa = load_profile(dir + "/flat_rounded_asym.prof");
    Derivation da(pa, {});
    CompiledBackend ca(da, {}, {FieldKind::pressure});
    // inside both contacts: (-6.47, 5.93) at a = 12.4, (-5.12, 5.08) at a = 10.2 (2% past the start)
    line_row("pressure-asym/compiled/1", ca, 12.4, -6.4, 5.6, nn);
    line_row("pressure-asym-near-start/compiled/1", ca, 10.2, -5.0, 5.0, 50);

    // the peers a user would pick, in subprocesses
    const fs::path tmp = fs::temp_directory_path() / ("punchline-benchmark-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    for (const Row& r : export_cpp_rows(punchline, profile, tmp, n)) rows.push_back(r);
    for (const Row& r : numpy_rows(punchline, profile, tmp, n)) rows.push_back(r);
    fs::remove_all(tmp);

    char date[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
    if (json) {
        nlohmann::json j = {{"profile", "flat_rounded.prof"},
                            {"a", a_len},
                            {"machine", bench::machine()},
                            {"date", date},
                            {"cores", cores},
                            {"rows", nlohmann::json::array()}};
        for (const Row& r : rows) {
            nlohmann::json o = {{"name", r.name}, {"ns_per_point", r.ns}, {"points", r.points}, {"cores", r.cores}};
            if (r.max_rel_error >= 0) o["max_rel_error"] = r.max_rel_error;
            j["rows"].push_back(o);
        }
        std::printf("%s\n", j.dump(1).c_str());
        return 0;
    }
    std::printf("flat_rounded.prof, a = 12.4 (a* = 10.8, f = 0.5), %s, %u cores, %s, medians\n",
                bench::machine().c_str(), cores, date);
    std::printf("%-38s %12s %10s %6s %14s\n", "", "ns/point", "points", "cores", "max rel error");
    for (const Row& r : rows) {
        std::printf("%-38s %12.4g %10ld %6u", r.name.c_str(), r.ns, r.points, r.cores);
        if (r.max_rel_error >= 0) std::printf(" %14.2e", r.max_rel_error);
        std::printf("\n");
    }
    return 0;
}
