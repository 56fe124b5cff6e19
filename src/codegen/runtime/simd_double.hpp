// SIMD lanes for the real block kernels: `vreal` is xsimd's batch of doubles for the instruction
// set the code is compiled for (8 lanes with AVX-512, 4 with AVX2, 2 with SSE2), or a plain
// double where xsimd is not available or PUNCHLINE_NO_SIMD is defined. The block kernels are
// written once against the functions below (namespace punchline_runtime::vm), which take either
// a double or a vreal, so the same printed code serves every lane count and the scalar case.
// Why xsimd: header-only (exported headers stay self-contained where it is installed, and fall
// back to scalar code where not), Debian-packaged, and its elementary functions (from Boost.SIMD,
// fdlibm's algorithms) keep within an ulp or two of glibc's; the differential tests hold the block
// kernels to the point kernels and both to the exact backend.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_SIMD
#define PUNCHLINE_RUNTIME_SIMD

#include <cfloat>
#include <cmath>
#include <complex>

#if !defined(PUNCHLINE_NO_SIMD) && defined(__has_include)
#if __has_include(<xsimd/xsimd.hpp>)
#include <xsimd/xsimd.hpp>
#define PUNCHLINE_SIMD 1
#endif
#endif

// glibc's vector math library (libmvec: x86-64, glibc 2.35 or later, linked through libm.so's
// AS_NEEDED, so no flag is needed) for the functions where it is faster than xsimd, measured per
// SIMD set on this project's machines (docs/benchmark.md), within 3.5 ulps of the true value as
// measured (glibc states at most 4):
// - AVX2 lanes: log, log1p, exp, sin, cos, sinh and cosh about 2x, acos 1.6x, atan2 1.3x; atanh
//   from log1p below;
// - AVX-512 lanes: sin 1.7x, cos 1.6x, log1p 1.5x, atanh 1.5x, cosh 1.35x, acos 1.2x; xsimd's log
//   (1.1x), exp (1.3x), sinh, atan2 (1.2x), atan and asin are the faster there.
// PUNCHLINE_NO_LIBMVEC keeps xsimd everywhere.
#if defined(PUNCHLINE_SIMD) && defined(__x86_64__) && defined(__AVX2__) && defined(__GLIBC__) && \
    (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35)) && !defined(PUNCHLINE_NO_LIBMVEC)
#define PUNCHLINE_LIBMVEC 1
#include <immintrin.h>
#ifdef __AVX512F__
#define PUNCHLINE_VM_MVEC_LIST(X) X(acos) X(log1p) X(sin) X(cos) X(cosh) X(atanh)
#define PUNCHLINE_VM_MVEC_XSIMD_LIST(X) X(log) X(exp) X(sinh)  // the candidates xsimd won (and atan2)
#define PUNCHLINE_VM_MVEC_NAME(f) _ZGVeN8v_##f
#define PUNCHLINE_VM_MVEC_REGISTER __m512d
#else
#define PUNCHLINE_VM_MVEC_LIST(X) X(acos) X(log) X(log1p) X(exp) X(sin) X(cos) X(sinh) X(cosh)
#define PUNCHLINE_VM_MVEC_XSIMD_LIST(X)
#define PUNCHLINE_VM_MVEC_ATAN2 _ZGVdN4vv_atan2
#define PUNCHLINE_VM_ATANH_FROM_LOG1P 1
#define PUNCHLINE_VM_MVEC_NAME(f) _ZGVdN4v_##f
#define PUNCHLINE_VM_MVEC_REGISTER __m256d
#endif
#define PUNCHLINE_VM_MVEC_DECLARE(f) PUNCHLINE_VM_MVEC_REGISTER PUNCHLINE_VM_MVEC_NAME(f)(PUNCHLINE_VM_MVEC_REGISTER);
extern "C" {
PUNCHLINE_VM_MVEC_LIST(PUNCHLINE_VM_MVEC_DECLARE)
#ifdef PUNCHLINE_VM_MVEC_ATAN2
PUNCHLINE_VM_MVEC_REGISTER PUNCHLINE_VM_MVEC_ATAN2(PUNCHLINE_VM_MVEC_REGISTER, PUNCHLINE_VM_MVEC_REGISTER);
#endif
}
#undef PUNCHLINE_VM_MVEC_DECLARE
#else
// the functions libmvec has where it is used (here: all from xsimd, and atan2)
#define PUNCHLINE_VM_MVEC_LIST(X) X(acos) X(log) X(log1p) X(exp) X(sin) X(cos) X(sinh) X(cosh) X(atanh)
#endif

namespace punchline_runtime {

#ifdef PUNCHLINE_SIMD
using vreal = xsimd::batch<double>;
constexpr long lanes = long(vreal::size);
#else
using vreal = double;
constexpr long lanes = 1;
#endif

namespace vm {

// Elementary functions of a double (glibc) or of every lane (xsimd). The scalar forms are the
// point kernels' own, so a vreal of one lane computes exactly what they do.
// X-macro lists, kept as written
// clang-format off
#define PUNCHLINE_VM_UNARY(f)                          \
    inline double f(double x) { return std::f(x); }
#define PUNCHLINE_VM_LIST(X) X(sqrt) X(abs) X(acos) X(asin) X(atan) X(atanh) X(log) X(exp) X(sin) X(cos) \
    X(tan) X(sinh) X(cosh) X(tanh) X(asinh) X(acosh) X(tgamma)
PUNCHLINE_VM_LIST(PUNCHLINE_VM_UNARY)
// clang-format on
inline double pow(double b, double e) { return std::pow(b, e); }
inline bool any(bool m) { return m; }
// no lane set, in the mask type of vreal's comparisons: a loop ors its tests into it and asks
// any() once after (a test per step costs a mask move and a branch each)
inline auto none() { return vreal(0.0) != vreal(0.0); }
inline double where(bool m, double v) { return m ? v : 0.0; }
inline double lane(double v, long) { return v; }

inline double log1p(double x) { return std::log1p(x); }
inline double atan2(double y, double x) { return std::atan2(y, x); }

#ifdef PUNCHLINE_SIMD
// clang-format off
#define PUNCHLINE_VM_BATCH(f) \
    inline vreal f(const vreal& x) { return xsimd::f(x); }
#define PUNCHLINE_VM_XSIMD_LIST(X) X(sqrt) X(abs) X(asin) X(atan) X(tan) X(tanh) X(asinh) X(acosh) X(tgamma)
PUNCHLINE_VM_XSIMD_LIST(PUNCHLINE_VM_BATCH)
// clang-format on
#ifdef PUNCHLINE_LIBMVEC
#define PUNCHLINE_VM_MVEC(f) \
    inline vreal f(const vreal& x) { return vreal(PUNCHLINE_VM_MVEC_NAME(f)(x)); }
PUNCHLINE_VM_MVEC_LIST(PUNCHLINE_VM_MVEC)
#undef PUNCHLINE_VM_MVEC
PUNCHLINE_VM_MVEC_XSIMD_LIST(PUNCHLINE_VM_BATCH)
#else
PUNCHLINE_VM_MVEC_LIST(PUNCHLINE_VM_BATCH)
#endif
#ifdef PUNCHLINE_VM_MVEC_ATAN2
inline vreal atan2(const vreal& y, const vreal& x) { return vreal(PUNCHLINE_VM_MVEC_ATAN2(y, x)); }
#else
inline vreal atan2(const vreal& y, const vreal& x) { return xsimd::atan2(y, x); }
#endif
#ifdef PUNCHLINE_VM_ATANH_FROM_LOG1P
// glibc's own atanh formulas on the faster log1p: 1/2 log1p(2t + 2t^2/(1 - t)) for t = |x| < 1/2,
// else 1/2 log1p(2t/(1 - t)); the sign of x, zero's too
inline vreal atanh(const vreal& x) {
    const vreal t = xsimd::abs(x), d = 1.0 - t;
    const vreal u = xsimd::select(t < 0.5, 2.0 * t + 2.0 * t * t / d, 2.0 * t / d);
    return xsimd::copysign(0.5 * log1p(u), x);
}
#endif
#undef PUNCHLINE_VM_BATCH
#undef PUNCHLINE_VM_XSIMD_LIST
inline vreal pow(const vreal& b, const vreal& e) { return xsimd::pow(b, e); }
inline vreal pow(const vreal& b, double e) { return xsimd::pow(b, vreal(e)); }
inline vreal pow(double b, const vreal& e) { return xsimd::pow(vreal(b), e); }
inline bool any(const vreal::batch_bool_type& m) { return xsimd::any(m); }
inline vreal where(const vreal::batch_bool_type& m, const vreal& v) { return xsimd::select(m, v, vreal(0.0)); }
inline vreal where(bool m, const vreal& v) { return m ? v : vreal(0.0); }
inline double lane(const vreal& v, long k) {
    alignas(64) double d[lanes];
    v.store_aligned(d);
    return d[k];
}
// f applied lane by lane: functions with no vector form (2F1, the Cauchy integral's rare branch)
template <class F>
vreal lanewise(const vreal& x, F f) {
    alignas(64) double d[lanes];
    x.store_aligned(d);
    for (long k = 0; k < lanes; ++k) d[k] = f(d[k]);
    return vreal::load_aligned(d);
}
template <class F>
vreal lanewise(const vreal& x, const vreal& y, F f) {
    alignas(64) double d[lanes], e[lanes];
    x.store_aligned(d);
    y.store_aligned(e);
    for (long k = 0; k < lanes; ++k) d[k] = f(d[k], e[k]);
    return vreal::load_aligned(d);
}
#endif
#undef PUNCHLINE_VM_MVEC_LIST
#undef PUNCHLINE_VM_MVEC_XSIMD_LIST
#undef PUNCHLINE_VM_MVEC_NAME
#undef PUNCHLINE_VM_MVEC_ATAN2
#undef PUNCHLINE_VM_MVEC_REGISTER
#undef PUNCHLINE_VM_ATANH_FROM_LOG1P
#undef PUNCHLINE_VM_UNARY
#undef PUNCHLINE_VM_LIST

template <class F>
double lanewise(double x, F f) {
    return f(x);
}
template <class F>
double lanewise(double x, double y, F f) {
    return f(x, y);
}

// Points i .. i + lanes - 1 of x[0 .. n-1]; past the end, copies of x[i] (a point the block has).
inline vreal load(const double* x, long i, long n) {
#ifdef PUNCHLINE_SIMD
    if (i + lanes <= n) return vreal::load_unaligned(x + i);
    alignas(64) double d[lanes];
    for (long k = 0; k < lanes; ++k) d[k] = x[i + k < n ? i + k : i];
    return vreal::load_aligned(d);
#else
    (void)n;
    return x[i];
#endif
}

inline void store(double* out, long i, long n, const vreal& v) {
#ifdef PUNCHLINE_SIMD
    if (i + lanes <= n) return v.store_unaligned(out + i);
    alignas(64) double d[lanes];
    v.store_aligned(d);
    for (long k = 0; i + k < n; ++k) out[i + k] = d[k];
#else
    (void)n;
    out[i] = v;
#endif
}

}  // namespace vm

// ---- Complex lanes, for the potentials' block kernels ----------------------------------------
// `vcplx` holds `lanes` complex numbers as two vreals (or is std::complex<double> without SIMD).
// Its arithmetic is GCC's for std::complex<double> under -fcx-fortran-rules (the kernels' flag),
// operation by operation: a real operand touches only the parts it meets (so signs of zero, which
// pick the side of a branch cut, come out as in the point kernels), products are the textbook
// formula and quotients Smith's. The functions in vm take a cplx (the point kernels' own code) or
// a vcplx; those without a vector form below run lane by lane.

using cplx = std::complex<double>;

// The principal square root, as std::sqrt(cplx) (the same branch: the cut on the negative axis
// with the sign of a zero imaginary part), without glibc's general-purpose hypot: |z| from
// x^2 + y^2 where that cannot overflow or underflow. |x| + |z| has no cancellation, so both parts
// keep a few ulps.
inline cplx sqrt_c(cplx z) {
    const double x = z.real(), y = z.imag(), ax = std::abs(x), ay = std::abs(y);
    const double big = std::max(ax, ay);
    if (!(big < 1e150) || big < 1e-150 || std::isnan(x) || std::isnan(y)) return std::sqrt(z);
    const double t = std::sqrt(0.5 * (ax + std::sqrt(x * x + y * y)));
    if (x >= 0) return {t, y / (2 * t)};
    return {ay / (2 * t), std::copysign(t, y)};
}

#ifdef PUNCHLINE_SIMD
struct vcplx {
    vreal re, im;
    vcplx() : re(0.0), im(0.0) {}
    vcplx(const vreal& r, const vreal& i) : re(r), im(i) {}
    vcplx(double r) : re(r), im(0.0) {}            // NOLINT: a real constant, as std::complex's
    vcplx(cplx z) : re(z.real()), im(z.imag()) {}  // NOLINT: every lane the same number
};
using vmask = vreal::batch_bool_type;

namespace vm {
// -x with the sign of zero flipped too (xsimd 8's AVX-512 negation is 0 - x, which keeps +0)
inline vreal neg(const vreal& x) { return xsimd::bitwise_xor(x, vreal(-0.0)); }
}  // namespace vm

inline vcplx operator-(const vcplx& z) { return {vm::neg(z.re), vm::neg(z.im)}; }
inline vcplx operator+(const vcplx& z, const vcplx& w) { return {z.re + w.re, z.im + w.im}; }
inline vcplx operator-(const vcplx& z, const vcplx& w) { return {z.re - w.re, z.im - w.im}; }
inline vcplx operator*(const vcplx& z, const vcplx& w) {
    return {z.re * w.re - z.im * w.im, z.re * w.im + z.im * w.re};
}
// Smith's quotient, in the order of GCC's inline expansion (range reduction, no NaN recovery)
inline vcplx operator/(const vcplx& z, const vcplx& w) {
    const vmask tall = xsimd::abs(w.re) < xsimd::abs(w.im);
    const vreal ratio = xsimd::select(tall, w.re, w.im) / xsimd::select(tall, w.im, w.re);
    const vreal den = xsimd::select(tall, w.re * ratio + w.im, w.im * ratio + w.re);
    const vreal re = xsimd::select(tall, z.re * ratio + z.im, z.im * ratio + z.re);
    const vreal im = xsimd::select(tall, z.im * ratio - z.re, z.im - z.re * ratio);
    return {re / den, im / den};
}
inline vcplx operator+(const vcplx& z, double d) { return {z.re + d, z.im}; }
inline vcplx operator+(double d, const vcplx& z) { return {d + z.re, z.im}; }
inline vcplx operator-(const vcplx& z, double d) { return {z.re - d, z.im}; }
inline vcplx operator-(double d, const vcplx& z) { return {vm::neg(z.re) + d, vm::neg(z.im)}; }
inline vcplx operator*(const vcplx& z, double d) { return {z.re * d, z.im * d}; }
inline vcplx operator*(double d, const vcplx& z) { return {z.re * d, z.im * d}; }
inline vcplx operator/(const vcplx& z, double d) { return {z.re / d, z.im / d}; }
inline vcplx operator/(double d, const vcplx& w) { return vcplx(d) / w; }
// a cplx operand: as std::complex's own operators, every lane the same number
inline vcplx operator+(const vcplx& z, cplx w) { return z + vcplx(w); }
inline vcplx operator+(cplx w, const vcplx& z) { return vcplx(w) + z; }
inline vcplx operator-(const vcplx& z, cplx w) { return z - vcplx(w); }
inline vcplx operator-(cplx w, const vcplx& z) { return vcplx(w) - z; }
inline vcplx operator*(const vcplx& z, cplx w) { return z * vcplx(w); }
inline vcplx operator*(cplx w, const vcplx& z) { return vcplx(w) * z; }
inline vcplx operator/(const vcplx& z, cplx w) { return z / vcplx(w); }
inline vcplx operator/(cplx w, const vcplx& z) { return vcplx(w) / z; }
inline vcplx& operator+=(vcplx& z, const vcplx& w) { return z = z + w; }
inline vcplx& operator-=(vcplx& z, const vcplx& w) { return z = z - w; }
inline vcplx& operator*=(vcplx& z, const vcplx& w) { return z = z * w; }
#else
using vcplx = cplx;
#endif

namespace vm {

inline double re(cplx z) { return z.real(); }
inline double im(cplx z) { return z.imag(); }
inline cplx sqrt_c(cplx z) { return punchline_runtime::sqrt_c(z); }
inline cplx abs_c(cplx z) { return cplx(std::abs(z)); }
inline cplx gamma_c(double x) { return cplx(std::tgamma(x)); }
inline cplx pow(cplx b, cplx e) { return std::pow(b, e); }
// X-macro lists, kept as written
// clang-format off
#define PUNCHLINE_VM_COMPLEX(f) \
    inline cplx f(cplx z) { return std::f(z); }
#define PUNCHLINE_VM_COMPLEX_LIST(X) X(acos) X(asin) X(atan) X(atanh) X(log) X(exp) X(sin) X(cos) X(tan) X(sinh) \
    X(cosh) X(tanh) X(asinh) X(acosh)
PUNCHLINE_VM_COMPLEX_LIST(PUNCHLINE_VM_COMPLEX)
// clang-format on
#undef PUNCHLINE_VM_COMPLEX
inline cplx where(bool m, cplx v) { return m ? v : cplx(0.0); }
template <class F>
cplx lanewise_c(cplx z, F f) {
    return f(z);
}

inline vcplx load_c(const double* re, const double* im, long i, long n) {
#ifdef PUNCHLINE_SIMD
    return {load(re, i, n), load(im, i, n)};
#else
    (void)n;
    return {re[i], im[i]};
#endif
}

// out[stride k], out[stride k + 1]: the real and imaginary parts of point k
inline void store_c(double* out, long i, long n, const vcplx& v, long stride = 2) {
#ifdef PUNCHLINE_SIMD
    alignas(64) double r[lanes], m[lanes];
    v.re.store_aligned(r);
    v.im.store_aligned(m);
    for (long k = 0; k < lanes && i + k < n; ++k) out[stride * (i + k)] = r[k], out[stride * (i + k) + 1] = m[k];
#else
    (void)n;
    out[stride * i] = v.real(), out[stride * i + 1] = v.imag();
#endif
}

#ifdef PUNCHLINE_SIMD
inline vreal re(const vcplx& z) { return z.re; }
inline vreal im(const vcplx& z) { return z.im; }
inline vcplx select(const vmask& m, const vcplx& a, const vcplx& b) {
    return {xsimd::select(m, a.re, b.re), xsimd::select(m, a.im, b.im)};
}
inline vcplx where(const vmask& m, const vcplx& v) { return select(m, v, vcplx()); }
inline vcplx where(bool m, const vcplx& v) { return m ? v : vcplx(); }
inline bool all(const vmask& m) { return xsimd::all(m); }

// f applied lane by lane (functions with no vector form, and the rare ranges of those with one)
template <class F>
vcplx lanewise_c(const vcplx& z, F f) {
    alignas(64) double r[lanes], m[lanes];
    z.re.store_aligned(r);
    z.im.store_aligned(m);
    for (long k = 0; k < lanes; ++k) {
        const cplx v = f(cplx(r[k], m[k]));
        r[k] = v.real(), m[k] = v.imag();
    }
    return {vreal::load_aligned(r), vreal::load_aligned(m)};
}
template <class F>
vcplx lanewise_c(const vcplx& a, const vcplx& b, F f) {
    alignas(64) double ar[lanes], ai[lanes], br[lanes], bi[lanes];
    a.re.store_aligned(ar), a.im.store_aligned(ai), b.re.store_aligned(br), b.im.store_aligned(bi);
    for (long k = 0; k < lanes; ++k) {
        const cplx v = f(cplx(ar[k], ai[k]), cplx(br[k], bi[k]));
        ar[k] = v.real(), ai[k] = v.imag();
    }
    return {vreal::load_aligned(ar), vreal::load_aligned(ai)};
}

inline vcplx sqrt_c(const vcplx& z) {
    const vreal x = z.re, y = z.im, ax = xsimd::abs(x), ay = xsimd::abs(y), big = xsimd::max(ax, ay);
    if (xsimd::any((big >= 1e150) | (big < 1e-150) | xsimd::isnan(x) | xsimd::isnan(y)))
        return lanewise_c(z, [](cplx v) { return punchline_runtime::sqrt_c(v); });
    const vreal t = xsimd::sqrt(0.5 * (ax + xsimd::sqrt(x * x + y * y)));
    const vmask right = x >= 0.0;
    return {xsimd::select(right, t, ay / (2.0 * t)), xsimd::select(right, y / (2.0 * t), xsimd::copysign(t, y))};
}

// a^2 and its rounding error, exactly (|a| < 1e150)
inline vreal square_error(const vreal& a, const vreal& p) {
#if defined(__AVX512F__)
    return vreal(_mm512_fmadd_pd(a, a, vm::neg(p)));  // (xsimd 8's AVX-512 fma is not fused)
#elif defined(__FMA__)
    return xsimd::fma(a, a, vm::neg(p));
#else
    const vreal c = 134217729.0 * a, hi = c - (c - a), lo = a - hi;  // Veltkamp's split
    return ((hi * hi - p) + 2.0 * hi * lo) + lo * lo;
#endif
}

// x^2 + y^2 - 1 without the cancellation near the unit circle (as glibc's __x2y2m1)
inline vreal x2y2m1(const vreal& x, const vreal& y) {
    const vreal px = x * x, py = y * y, ex = square_error(x, px), ey = square_error(y, py);
    const vreal s = px - 1.0, sb = s - px, e1 = (px - (s - sb)) + (-1.0 - sb);
    const vreal t = s + py, tb = t - s, e2 = (s - (t - tb)) + (py - tb);
    return t + (((e1 + e2) + ex) + ey);
}

// atanh, in glibc's catanh formulas: Re = log(num/den)/4 or log1p(4x/den)/4, Im = atan2(2y,
// 1 - x^2 - y^2)/2 (the cut beyond +-1 on the real axis, its side the sign of a zero y). The
// ranges glibc takes apart (|z| near 2^53 and beyond, z = +-1 + tiny i, NaN) go lane by lane.
inline vcplx atanh(const vcplx& z) {
    const vreal x = z.re, y = z.im, ax = xsimd::abs(x), ay = xsimd::abs(y);
    const double huge = 16 / DBL_EPSILON;
    if (xsimd::any((ax >= huge) | (ay >= huge) | ((ax == 1.0) & (ay < DBL_EPSILON)) | xsimd::isnan(x) |
                   xsimd::isnan(y)))
        return lanewise_c(z, [](cplx v) { return std::atanh(v); });
    const vreal i2 = xsimd::select(ay < DBL_EPSILON, vreal(0.0), y * y);
    const vreal up = 1.0 + x, down = 1.0 - x, num = i2 + up * up, den = i2 + down * down, f = num / den;
    const vmask small = f < 0.5;
    vreal r(0.0);
    if (xsimd::any(small)) r = 0.25 * vm::log(f);
    if (!xsimd::all(small)) r = xsimd::select(small, r, 0.25 * vm::log1p(4.0 * x / den));
    r = xsimd::copysign(r, x);  // Re atanh z has the sign of Re z, zero's too (xsimd's log1p(-0) is +0)
    const vreal big = xsimd::max(ax, ay);
    vreal d = xsimd::select(xsimd::min(ax, ay) < 0.5 * DBL_EPSILON, (1.0 - big) * (1.0 + big), -x2y2m1(ax, ay));
    d = xsimd::select(d == 0.0, vreal(0.0), d);
    return {r, 0.5 * vm::atan2(2.0 * y, d)};
}

// atan z = -i atanh(i z) (C's own definition of catan, its cuts on the imaginary axis)
inline vcplx atan(const vcplx& z) {
    const vcplx w = atanh(vcplx(neg(z.im), z.re));
    return {w.im, neg(w.re)};
}

// X-macro lists, kept as written
// clang-format off
#define PUNCHLINE_VM_COMPLEX_LANEWISE(f) \
    inline vcplx f(const vcplx& z) { return lanewise_c(z, [](cplx v) { return std::f(v); }); }
PUNCHLINE_VM_COMPLEX_LANEWISE(acos) PUNCHLINE_VM_COMPLEX_LANEWISE(asin) PUNCHLINE_VM_COMPLEX_LANEWISE(log)
PUNCHLINE_VM_COMPLEX_LANEWISE(exp) PUNCHLINE_VM_COMPLEX_LANEWISE(sin) PUNCHLINE_VM_COMPLEX_LANEWISE(cos)
PUNCHLINE_VM_COMPLEX_LANEWISE(tan) PUNCHLINE_VM_COMPLEX_LANEWISE(sinh) PUNCHLINE_VM_COMPLEX_LANEWISE(cosh)
PUNCHLINE_VM_COMPLEX_LANEWISE(tanh) PUNCHLINE_VM_COMPLEX_LANEWISE(asinh) PUNCHLINE_VM_COMPLEX_LANEWISE(acosh)
#undef PUNCHLINE_VM_COMPLEX_LANEWISE
    // clang-format on
    inline vcplx abs_c(const vcplx& z) {
    return lanewise_c(z, [](cplx v) { return cplx(std::abs(v)); });
}
inline vcplx gamma_c(const vreal& x) {
    return {lanewise(x, [](double v) { return std::tgamma(v); }), vreal(0.0)};
}
inline vcplx pow(const vcplx& b, const vcplx& e) {
    return lanewise_c(b, e, [](cplx u, cplx v) { return std::pow(u, v); });
}
#endif
#undef PUNCHLINE_VM_COMPLEX_LIST

}  // namespace vm

// The loops around the block kernels, in lanes: local = x - x0 at n points and whether any point
// is outside (lo, hi) or NaN; whether any of n values is NaN; Coulomb's law on two pressure lines;
// a Chebyshev series at n points.
// Each kernel module also exports them (kernel_generator.hpp's lane_entry_points), compiled at its
// SIMD set: a library built for the baseline runs them at the kernels' width.
inline bool shift_outside(const double* x, double x0, double lo, double hi, double* local, long n) {
    auto outside = vm::none();
    for (long j = 0; j < n; j += lanes) {
        const vreal v = vm::load(x, j, n);
        vm::store(local, j, n, v - x0);
        outside = outside | (v <= lo) | (v >= hi) | (v != v);
    }
    return vm::any(outside);
}

inline bool any_nan(const double* v, long n) {
    auto nan = vm::none();
    for (long j = 0; j < n; j += lanes) {
        const vreal u = vm::load(v, j, n);
        nan = nan | (u != u);
    }
    return vm::any(nan);
}

// Coulomb's law on two lines of pressures: f (p - ps) at n points (ps null: f p), and whether any
// p or ps is infinite (a square edge, where the law takes the signs of the singularities instead).
inline bool coulomb_difference(const double* p, const double* ps, double f, double* out, long n) {
    auto infinite = vm::none();
    for (long j = 0; j < n; j += lanes) {
        const vreal pa = vm::load(p, j, n), pb = ps ? vm::load(ps, j, n) : vreal(0.0);
        vm::store(out, j, n, f * (pa - pb));
        infinite = infinite | (vm::abs(pa) == HUGE_VAL) | (vm::abs(pb) == HUGE_VAL);
    }
    return vm::any(infinite);
}

// sum_k c[k] T_k(t) at t = (x - mid) twice / 2 for n points x (the panels of panels_double.hpp),
// four SIMD vectors at a time: Clenshaw's recurrence is a chain of dependent operations, four of
// them interleaved (in named registers: arrays would live in memory) run at the units' throughput,
// not at their latency.
inline void chebyshev_series(const double* c, long terms, double mid, double twice, const double* x, double* out,
                             long n) {
    auto step = [](const vreal& t2, vreal& b1, vreal& b2, double ck) {
        const vreal b0 = t2 * b1 - b2 + ck;
        b2 = b1, b1 = b0;
    };
    auto t = [&](long i) { return (vm::load(x, std::min(i, n - 1), n) - mid) * twice; };  // none past x[n-1]
    for (long j = 0; j < n; j += 4 * lanes) {
        const vreal t0 = t(j), t1 = t(j + lanes), t2 = t(j + 2 * lanes), t3 = t(j + 3 * lanes);
        vreal a0(0.0), b0(0.0), a1(0.0), b1(0.0), a2(0.0), b2(0.0), a3(0.0), b3(0.0);
        for (long k = terms - 1; k >= 1; --k) {
            step(t0, a0, b0, c[k]), step(t1, a1, b1, c[k]);
            step(t2, a2, b2, c[k]), step(t3, a3, b3, c[k]);
        }
        const vreal v[4] = {0.5 * t0 * a0 - b0 + c[0], 0.5 * t1 * a1 - b1 + c[0], 0.5 * t2 * a2 - b2 + c[0],
                            0.5 * t3 * a3 - b3 + c[0]};
        for (long g = 0; g < 4 && j + g * lanes < n; ++g) vm::store(out, j + g * lanes, n, v[g]);
    }
}

// The loops above as a caller takes them: by default this code's own, or a kernel module's
// (compiled at the kernels' SIMD set).
struct LaneLoops {
    bool (*shift_outside)(const double*, double, double, double, double*, long) = punchline_runtime::shift_outside;
    bool (*any_nan)(const double*, long) = punchline_runtime::any_nan;
    bool (*coulomb_difference)(const double*, const double*, double, double*,
                               long) = punchline_runtime::coulomb_difference;
    void (*chebyshev_series)(const double*, long, double, double, const double*, double*,
                             long) = punchline_runtime::chebyshev_series;
};

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_SIMD
