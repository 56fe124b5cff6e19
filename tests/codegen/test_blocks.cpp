// Block kernels (real arithmetic, the set-up once per block) against the point kernels (complex
// arithmetic, everything per point): two printings of the same closed forms, which agree to a few
// ulps of each field's scale; and the runtime's complex square root against std::sqrt.
#include <doctest/doctest.h>

#include <cfloat>
#include <random>

#include "../../src/codegen/runtime/simd_double.hpp"
#include "../../src/codegen/runtime/cauchy_double.hpp"
#include "../../src/codegen/expression_printer.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/special.hpp"
#include "support/engine.hpp"

using punchline::CompiledBackend;
using punchline::FieldKind;
using cd = std::complex<double>;

TEST_CASE("sqrt_c is the principal square root, with std::sqrt's branch cut") {
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> decade(-140, 140), angle(-3.14159265358979, 3.14159265358979);
    double worst = 0;
    for (int i = 0; i < 200000; ++i) {
        const cd z = std::polar(std::pow(10.0, decade(g)), angle(g));
        const cd r = punchline_runtime::sqrt_c(z), want = std::sqrt(z);
        worst = std::max(worst, std::abs(r - want) / std::abs(want));
    }
    CHECK(worst <= 4 * DBL_EPSILON);
    for (const double x : {-4.0, -1e-3, -1e140, 0.0, 2.0}) {  // the cut: the sign of the zero imaginary part
        for (const double y : {0.0, -0.0}) {
            const cd r = punchline_runtime::sqrt_c({x, y}), want = std::sqrt(cd(x, y));
            CHECK(r.real() == doctest::Approx(want.real()).epsilon(1e-15));
            CHECK(r.imag() == doctest::Approx(want.imag()).epsilon(1e-15));
            CHECK(std::signbit(r.imag()) == std::signbit(want.imag()));
        }
    }
    CHECK(punchline_runtime::sqrt_c({1e300, 1e300}) == std::sqrt(cd(1e300, 1e300)));  // beyond x^2 + y^2's range
}

namespace {

// Every shipped profile with its built-in kernels (compiled with the library's flags: SSE2 lanes
// on x86-64), and three of them, a comment added, with run-time kernels (this processor's widest
// lanes, runtime/simd_double.hpp): 2F1 lane by lane (power), pieces (flat_rounded), square edges.
struct Case {
    const char* name;
    bool run_time;
};
const Case block_cases[] = {
    {"hertz_edge.prof", false},  {"rounded.prof", false},      {"rounded_wedge.prof", false},     {"power.prof", false},
    {"sympower.prof", false},    {"flat_rounded.prof", false}, {"flat_rounded_asym.prof", false}, {"power.prof", true},
    {"flat_rounded.prof", true}, {"hertz_edge.prof", true}};

}  // namespace

TEST_CASE("block kernels equal the point kernels of every shipped profile") {
    for (const auto& [name, run_time] : block_cases) {
        const std::string profile = name;
        CAPTURE(profile);
        CAPTURE(run_time);
        test::Engine e(test::shipped_profile(name) + (run_time ? "\n# run-time kernels\n" : ""));
        CompiledBackend c(*e.derivation, {}, {FieldKind::pressure, FieldKind::potential, FieldKind::dpotential});
        const double a = name == std::string("flat_rounded_asym.prof") ? 12.4
                         : name == std::string("flat_rounded.prof")    ? 12.4
                                                                       : 2.5;
        const double x0 = c.frame_x0(a);
        // inside the contact, away from the edges (where both take other routes)
        std::vector<double> x;
        for (int i = 1; i < 400; ++i) x.push_back(x0 + a * (0.01 + 0.98 * i / 400.0));
        std::vector<double> block(x.size());
        c.pressure_line(a, x.data(), block.data(), x.size());
        double scale = 0, worst = 0;
        for (size_t i = 0; i < x.size(); ++i) scale = std::max(scale, std::abs(c.pressure_at(a, x[i])));
        for (size_t i = 0; i < x.size(); ++i)
            worst = std::max(worst, std::abs(block[i] - c.pressure_at(a, x[i])) / scale);
        CHECK(worst <= 64 * DBL_EPSILON);
        // potentials below the surface, near and far; on the surface outside the contact (both
        // signs of a zero imaginary part: the sides of the cuts); above it; beyond 3a (the far
        // series, lane by lane) in blocks of their own and mixed into blocks of near points
        std::vector<cd> w, pb(0), dpb(0);
        for (int i = 0; i < 200; ++i) w.push_back({x0 - a + 3 * a * i / 200.0, -a * (0.001 + 0.5 * (i % 7) / 7.0)});
        for (int i = 0; i < 64; ++i) {
            const double off = a * (1e-3 + 0.6 * i / 64.0);
            w.push_back({x0 - off, i % 2 ? 0.0 : -0.0});
            w.push_back({x0 + a + off, i % 2 ? -0.0 : 0.0});
            w.push_back({x0 + a * i / 64.0, a * (0.01 + i / 64.0)});
        }
        for (int i = 0; i < 24; ++i) w.push_back(std::polar(a * (3.5 + i), -0.1 - 0.12 * i) + x0 + 0.5 * a);
        for (int i = 0; i < 24; ++i) w.push_back(i % 3 ? cd(x0 + 0.3 * a, -0.2 * a) : cd(x0 + 0.5 * a, -4.0 * a));
        // each potential by its own block kernel, and both by the one that shares their parts
        std::vector<cd> pf(w.size()), dpf(w.size());
        pb.resize(w.size()), dpb.resize(w.size());
        c.potential_line(a, w.data(), pb.data(), w.size(), false);
        c.potential_line(a, w.data(), dpb.data(), w.size(), true);
        c.potentials_line(a, w.data(), pf.data(), dpf.data(), w.size());
        double ps = 0, dps = 0, pw = 0, dpw = 0;
        for (size_t i = 0; i < w.size(); ++i) {
            ps = std::max(ps, std::abs(c.potential_at(a, w[i])));
            dps = std::max(dps, std::abs(c.dpotential_at(a, w[i])));
        }
        for (size_t i = 0; i < w.size(); ++i) {
            const cd p = c.potential_at(a, w[i]), dp = c.dpotential_at(a, w[i]);
            pw = std::max({pw, std::abs(pb[i] - p) / ps, std::abs(pf[i] - p) / ps});
            dpw = std::max({dpw, std::abs(dpb[i] - dp) / dps, std::abs(dpf[i] - dp) / dps});
        }
        CHECK(pw <= 64 * DBL_EPSILON);
        CHECK(dpw <= 64 * DBL_EPSILON);
    }
}

namespace {

// how often `call` occurs in the printed code, and how many arguments each occurrence has
std::vector<int> calls(const punchline::codegen::PrintedSum& s, const std::string& call) {
    std::string code = s.setup + s.statements;
    for (const auto& [g, v] : s.terms) code += g + ";" + v + ";";
    std::vector<int> out;
    for (size_t at = code.find(call); at != std::string::npos; at = code.find(call, at + 1)) {
        int depth = 1, args = 1;
        for (size_t i = at + call.size(); i < code.size() && depth > 0; ++i) {
            depth += code[i] == '(' ? 1 : code[i] == ')' ? -1 : 0;
            args += depth == 1 && code[i] == ',';
        }
        out.push_back(args);
    }
    return out;
}

}  // namespace

TEST_CASE("a real block takes one square root for a ratio and its reciprocal, and hands it to the principal values") {
    using namespace GiNaC;
    namespace codegen = punchline::codegen;
    // both orientations of each ratio come first in GiNaC's order for one of the two orders in
    // which the symbols are made
    for (const bool x_first : {true, false}) {
        CAPTURE(x_first);
        const symbol s1("s1"), s2("s2"), b("b");
        const symbol &x = x_first ? s1 : s2, &a = x_first ? s2 : s1;
        const std::map<ex, std::string, ex_is_less> names = {{x, "X_"}, {a, "A_"}, {b, "B_"}};
        // a piece's pressure at x and its mirror's at a - x, each with its factor sqrt((a - t)/t)
        const ex q = lst{-b, 1};
        const ex p = sqrt((a - x) / x) * punchline::cauchy_pv(q, b, a, x) +
                     sqrt(x / (a - x)) * punchline::cauchy_pv(q, b, a, a - x);
        const punchline::GatedSum sum = {{1, p}};
        const codegen::PrintedSum real = codegen::print_gated_sum(sum, names, codegen::real_cpp_dialect(), {"X_"});
        CHECK(calls(real, "vm::sqrt(").size() == 1);
        CHECK(calls(real, "rt_cauchy_pv_at(") == std::vector<int>{3, 3});
        // complex arithmetic keeps both roots (sqrt(1/z) is not 1/sqrt(z) on the cut), and the
        // principal values take their own
        const codegen::PrintedSum complex = codegen::print_gated_sum(sum, names, codegen::cpp_dialect(), {"X_"});
        CHECK(calls(complex, "sqrt_c(").size() == 2);
        CHECK(calls(complex, "rt_cauchy_pv_at(") == std::vector<int>{2, 2});
        // a piece from b = 0 needs no root, and is given none
        const ex hertz = sqrt((a - x) / x) * punchline::cauchy_pv(lst{0, 1}, 0, a, x);
        const codegen::PrintedSum h =
            codegen::print_gated_sum({{1, hertz}}, names, codegen::real_cpp_dialect(), {"X_"});
        CHECK(calls(h, "rt_cauchy_pv_at(") == std::vector<int>{2});
    }
}
