// The complex lanes of runtime/simd_double.hpp (vcplx and its functions) against std::complex,
// lane by lane: compiled for the library's baseline lanes (test_lanes) and, as test_lanes_NAME,
// for each SIMD set of the built-in modules and the run-time kernels (run by support/run_if_cpu.py:
// skipped on a processor without the set).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cfloat>
#include <random>
#include <vector>

#include "../../src/codegen/runtime/simd_double.hpp"

using cd = std::complex<double>;

#ifdef PUNCHLINE_SIMD
namespace {

// f in every lane against g lane by lane, over points spread in size and angle, near the unit
// circle and on the axes with both signs of zero: the largest error relative to |g|
template <class F, class G>
double lane_error(F f, G g) {
    using punchline_runtime::lanes;
    using punchline_runtime::vcplx;
    using punchline_runtime::vreal;
    std::mt19937_64 gen(11);
    std::uniform_real_distribution<double> decade(-12, 12), angle(-3.14159265358979, 3.14159265358979), u(-1, 1);
    std::vector<cd> z;
    for (int i = 0; i < 40000; ++i) z.push_back(std::polar(std::pow(10.0, decade(gen)), angle(gen)));
    for (int i = 0; i < 20000; ++i) z.push_back(std::polar(1 + 1e-9 * u(gen), angle(gen)));  // |z| = 1
    for (int i = 0; i < 20000; ++i) z.push_back({1 + 1e-6 * u(gen), 1e-9 * u(gen)});         // near z = 1
    for (const double x : {-3.0, -1.5, -0.5, 0.0, 0.25, 0.999, 1.001, 2.0, 7.0})
        for (const double y : {0.0, -0.0}) z.push_back({x, y}), z.push_back({y, x});
    while (z.size() % lanes) z.push_back(0.5);
    double worst = 0;
    for (size_t i = 0; i < z.size(); i += lanes) {
        alignas(64) double re[lanes], im[lanes];
        for (long k = 0; k < lanes; ++k) re[k] = z[i + k].real(), im[k] = z[i + k].imag();
        const vcplx v = f(vcplx(vreal::load_aligned(re), vreal::load_aligned(im)));
        v.re.store_aligned(re), v.im.store_aligned(im);
        for (long k = 0; k < lanes; ++k) {
            const cd want = g(z[i + k]), got(re[k], im[k]);
            const double err = std::abs(got - want) / std::max(std::abs(want), 1e-300);
            if (want.imag() == 0 || want.real() == 0) {  // on a cut, or its image: the sign of zero too
                CHECK(std::signbit(got.imag()) == std::signbit(want.imag()));
                CHECK(std::signbit(got.real()) == std::signbit(want.real()));
            }
            worst = std::max(worst, err);
        }
    }
    return worst;
}

}  // namespace

TEST_CASE("the complex lanes' functions agree with std::complex's, on both sides of every cut") {
    namespace vm = punchline_runtime::vm;
    using punchline_runtime::vcplx;
    CHECK(lane_error([](const vcplx& z) { return vm::sqrt_c(z); }, [](cd z) { return std::sqrt(z); }) <=
          4 * DBL_EPSILON);
    CHECK(lane_error([](const vcplx& z) { return vm::atanh(z); }, [](cd z) { return std::atanh(z); }) <=
          8 * DBL_EPSILON);
    CHECK(lane_error([](const vcplx& z) { return vm::atan(z); }, [](cd z) { return std::atan(z); }) <= 8 * DBL_EPSILON);
    // each operation with a cplx, a double and a vcplx operand (Smith's quotients: a few ulps)
    const cd c(0.3, -1.7);
    CHECK(lane_error([&](const vcplx& z) { return c / z; }, [&](cd z) { return c / z; }) <= 8 * DBL_EPSILON);
    CHECK(lane_error([&](const vcplx& z) { return z / c; }, [&](cd z) { return z / c; }) <= 8 * DBL_EPSILON);
    CHECK(lane_error([&](const vcplx& z) { return 2.0 / z; }, [&](cd z) { return 2.0 / z; }) <= 8 * DBL_EPSILON);
    CHECK(lane_error([&](const vcplx& z) { return z / 3.0; }, [&](cd z) { return z / 3.0; }) <= DBL_EPSILON);
    CHECK(lane_error([&](const vcplx& z) { return z * c; }, [&](cd z) { return z * c; }) <= 4 * DBL_EPSILON);
    CHECK(lane_error([&](const vcplx& z) { return 1.0 - z; }, [&](cd z) { return 1.0 - z; }) <= DBL_EPSILON);
    CHECK(lane_error([&](const vcplx& z) { return -z + 0.5; }, [&](cd z) { return -z + 0.5; }) <= DBL_EPSILON);
}
#else
TEST_CASE("without xsimd, vcplx is std::complex<double>") { CHECK(std::is_same_v<punchline_runtime::vcplx, cd>); }
#endif
